// Every camera family through the one CameraModel interface: Jacobians against finite
// differences, project∘unproject over the whole image, closed forms between the families, and
// points beyond 90° from the axis for the wide ones.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "camera/camera_model.hpp"
#include "common/numeric_jacobian.hpp"
#include "core/feature_ray.hpp"

namespace dsvio {
namespace {

struct Case {
  std::string name;
  CameraIntrinsics K;
};

CameraIntrinsics base(int w, int h, double f, ProjectionModel proj, DistortionModel dist) {
  CameraIntrinsics K;
  K.width = w, K.height = h;
  K.fx = f, K.fy = 1.002 * f, K.cx = 0.5 * w - 1.3, K.cy = 0.5 * h + 0.7;
  K.projection = proj;
  K.distortion = dist;
  return K;
}

std::vector<Case> cases() {
  std::vector<Case> c;
  CameraIntrinsics K = base(752, 480, 458.0, ProjectionModel::kPinhole, DistortionModel::kRadtan);
  K.coeffs = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};  // EuRoC cam0
  c.push_back({"pinhole_radtan", K});
  K = base(512, 512, 190.97, ProjectionModel::kPinhole, DistortionModel::kEquidistant);
  K.coeffs = {0.0034823894, 0.0007150348, -0.0020532361, 0.0002029367};  // TUM-VI cam0
  c.push_back({"pinhole_equidistant", K});
  K = base(640, 480, 280.0, ProjectionModel::kPinhole, DistortionModel::kFov);
  K.coeffs = {0.92, 0, 0, 0};
  c.push_back({"pinhole_fov", K});
  c.push_back(
      {"pinhole_none", base(640, 480, 400.0, ProjectionModel::kPinhole, DistortionModel::kNone)});
  K = base(512, 512, 230.0, ProjectionModel::kOmni, DistortionModel::kRadtan);
  K.xi = 0.95;
  K.coeffs = {-0.05, 0.01, 2e-4, -1e-4};
  c.push_back({"omni_radtan", K});
  K = base(512, 512, 230.0, ProjectionModel::kOmni, DistortionModel::kNone);
  K.xi = 1.1;
  c.push_back({"omni_none", K});
  K = base(512, 512, 158.3, ProjectionModel::kDoubleSphere, DistortionModel::kNone);
  K.xi = -0.17, K.alpha = 0.59;  // TUM-VI, Usenko et al.
  c.push_back({"ds", K});
  K = base(512, 512, 157.9, ProjectionModel::kEucm, DistortionModel::kNone);
  K.alpha = 0.58, K.beta = 1.1;
  c.push_back({"eucm", K});
  return c;
}

bool wide(const CameraModel& cam) { return cam.maxAngleFromAxis() > 0.5 * M_PI + 1e-9; }

// Unit bearings at angle theta from the axis, around it.
std::vector<Eigen::Vector3d> ring(double theta) {
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < 7; ++k) {
    const double phi = 0.3 + k * 2.0 * M_PI / 7.0;
    out.emplace_back(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                     std::cos(theta));
  }
  return out;
}

class CameraFamilies : public ::testing::TestWithParam<Case> {};

TEST_P(CameraFamilies, ProjectJacobianMatchesFiniteDifferences) {
  const CameraModel cam(GetParam().K);
  std::vector<double> angles = {0.05, 0.4, 0.8, 1.1};
  if (wide(cam)) {
    for (double deg : {89.5, 90.0, 91.0, 95.0}) {
      if (deg * M_PI / 180.0 < cam.maxAngleFromAxis() - 0.05) angles.push_back(deg * M_PI / 180.0);
    }
  }
  int checked = 0;
  for (double th : angles) {
    for (const Eigen::Vector3d& b : ring(th)) {
      const Eigen::Vector3d p = 2.3 * b;
      Eigen::Matrix<double, 2, 3> J;
      const auto uv = cam.project(p, &J);
      ASSERT_TRUE(uv.has_value()) << "theta " << th;
      const auto J_num = test::numericJacobian<2, 3>(
          [&](const Eigen::Vector3d& x) -> Eigen::Vector2d { return *cam.project(x); }, p);
      EXPECT_MATRIX_NEAR(J, J_num, 1e-5 * J.norm());
      ++checked;
    }
  }
  EXPECT_GE(checked, 28);
}

TEST_P(CameraFamilies, NormalizedToPixelJacobianMatchesFiniteDifferences) {
  const CameraModel cam(GetParam().K);
  for (const Eigen::Vector2d& xy :
       {Eigen::Vector2d(0.4, -0.3), Eigen::Vector2d(-0.6, 0.35), Eigen::Vector2d(0.05, 0.0)}) {
    Eigen::Matrix2d J;
    cam.normalizedToPixel(xy, &J);
    const auto J_num = test::numericJacobian<2, 2>(
        [&](const Eigen::Vector2d& x) -> Eigen::Vector2d { return cam.normalizedToPixel(x); }, xy);
    EXPECT_MATRIX_NEAR(J, J_num, 1e-5 * J.norm());
  }
}

TEST_P(CameraFamilies, UnprojectInvertsProjectOverTheWholeImage) {
  const CameraModel cam(GetParam().K);
  const auto& K = cam.intrinsics();
  int beyond_90 = 0, total = 0;
  for (int v = 0; v < K.height; v += 7) {
    for (int u = 0; u < K.width; u += 7) {
      const Eigen::Vector2d uv(u, v);
      const auto b = cam.unproject(uv);
      if (!b) {
        // Only a wide model's corners may lie outside the image of its field of view.
        EXPECT_TRUE(wide(cam)) << uv.transpose();
        continue;
      }
      ++total;
      EXPECT_NEAR(b->norm(), 1.0, 1e-12);
      EXPECT_TRUE(cam.inFieldOfView(*b));
      const auto back = cam.project(3.1 * *b);
      ASSERT_TRUE(back.has_value()) << uv.transpose();
      EXPECT_LT((*back - uv).norm(), 1e-6) << uv.transpose();
      if (b->z() < 0.0) ++beyond_90;
      // The normalized plane holds the bearings in front, up to the model's cut-off.
      const auto xy = cam.pixelToNormalized(uv);
      if (b->z() >= CameraModel::kMinPlaneZ + 1e-9) {
        ASSERT_TRUE(xy.has_value()) << uv.transpose();
        EXPECT_LT((cam.normalizedToPixel(*xy) - uv).norm(), 1e-6) << uv.transpose();
      } else if (b->z() < 0.0) {
        EXPECT_FALSE(xy.has_value());
      }
    }
  }
  EXPECT_GT(total, K.width * K.height / 49 / 2);
  // The TUM-VI-like fisheye, ds and eucm rigs see beyond 90° in their corners.
  if (K.width == 512 && K.projection != ProjectionModel::kOmni) EXPECT_GT(beyond_90, 0);
}

TEST_P(CameraFamilies, BearingsRoundTripInsideTheFieldOfView) {
  const CameraModel cam(GetParam().K);
  for (double th = 0.0; th < std::min(cam.maxAngleFromAxis() - 0.02, 1.75); th += 0.05) {
    for (const Eigen::Vector3d& b : ring(th)) {
      ASSERT_TRUE(cam.inFieldOfView(b));
      const auto uv = cam.project(b);
      ASSERT_TRUE(uv.has_value()) << th;
      if (!cam.inImage(*uv)) continue;  // radtan is one to one only over the image
      const auto back = cam.unproject(*uv);
      ASSERT_TRUE(back.has_value()) << th;
      EXPECT_LT((*back - b).norm(), 1e-9) << th;
    }
  }
}

TEST_P(CameraFamilies, PixelToRayKeepsThePlaneAndReachesTheRim) {
  const CameraModel cam(GetParam().K);
  for (double th = 0.0; th < std::min(cam.maxAngleFromAxis() - 0.02, 1.75); th += 0.05) {
    for (const Eigen::Vector3d& b : ring(th)) {
      const auto uv = cam.project(b);
      if (!uv || !cam.inImage(*uv)) continue;
      const auto ray = cam.pixelToRay(*uv);
      ASSERT_TRUE(ray.has_value()) << th;
      // The seam's ray (core/feature_ray.hpp): a pinhole lens's (x, y, 1) within 60°, unit
      // bearings beyond and for the wide lenses (the axis itself is both).
      const CameraIntrinsics& K = GetParam().K;
      const bool pinhole_lens = K.projection == ProjectionModel::kPinhole &&
                                K.distortion != DistortionModel::kEquidistant;
      const bool plane = pinhole_lens && b.z() >= 0.5 + 1e-9;
      if (th > 0.0) EXPECT_EQ(isPlaneRay(*ray), plane) << th;
      if (!plane) EXPECT_NEAR(ray->norm(), 1.0, 1e-12) << th;
      EXPECT_LT((ray->normalized() - b).norm(), 1e-9) << th;
      const auto back = cam.project(*ray);
      ASSERT_TRUE(back.has_value()) << th;
      EXPECT_LT((*back - *uv).norm(), 1e-6) << th;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, CameraFamilies, ::testing::ValuesIn(cases()),
                         [](const auto& p) { return p.param.name; });

CameraModel withFamily(CameraIntrinsics K, ProjectionModel proj, double xi, double alpha,
                       double beta) {
  K.projection = proj;
  K.xi = xi, K.alpha = alpha, K.beta = beta;
  return CameraModel(K);
}

void expectSameProjection(const CameraModel& a, const CameraModel& b, double max_theta) {
  for (double th = 0.0; th < max_theta; th += 0.1) {
    for (const Eigen::Vector3d& bearing : ring(th)) {
      const Eigen::Vector3d p = 1.7 * bearing;
      Eigen::Matrix<double, 2, 3> Ja, Jb;
      const auto ua = a.project(p, &Ja), ub = b.project(p, &Jb);
      ASSERT_TRUE(ua && ub) << th;
      EXPECT_LT((*ua - *ub).norm(), 1e-9) << th;
      EXPECT_MATRIX_NEAR(Ja, Jb, 1e-9 * Ja.norm());
      const auto ba = a.unproject(*ua), bb = b.unproject(*ua);
      ASSERT_TRUE(ba && bb);
      EXPECT_LT((*ba - *bb).norm(), 1e-9);
    }
  }
}

TEST(CameraFamiliesClosedForm, ZeroParametersArePinhole) {
  const CameraIntrinsics K =
      base(640, 480, 400.0, ProjectionModel::kPinhole, DistortionModel::kNone);
  const CameraModel pinhole(K);
  expectSameProjection(pinhole, withFamily(K, ProjectionModel::kDoubleSphere, 0, 0, 1), 1.4);
  expectSameProjection(pinhole, withFamily(K, ProjectionModel::kEucm, 0, 0, 1), 1.4);
  expectSameProjection(pinhole, withFamily(K, ProjectionModel::kEucm, 0, 0, 2.5), 1.4);
  expectSameProjection(pinhole, withFamily(K, ProjectionModel::kOmni, 0, 0, 1), 1.4);
  CameraIntrinsics R = K;
  R.distortion = DistortionModel::kRadtan;
  R.coeffs = {-0.2, 0.05, 1e-4, -2e-4};
  expectSameProjection(CameraModel(R), withFamily(R, ProjectionModel::kOmni, 0, 0, 1), 0.9);
}

TEST(CameraFamiliesClosedForm, DoubleSphereWithoutAlphaIsOmni) {
  const CameraIntrinsics K = base(512, 512, 250.0, ProjectionModel::kOmni, DistortionModel::kNone);
  for (double xi : {0.3, 0.8}) {
    expectSameProjection(withFamily(K, ProjectionModel::kOmni, xi, 0, 1),
                         withFamily(K, ProjectionModel::kDoubleSphere, xi, 0, 1), 1.5);
  }
}

TEST(CameraFamiliesClosedForm, EucmWithUnitBetaIsOmni) {
  // alpha rho + (1 - alpha) z = (1 - alpha)(z + xi rho) with xi = alpha / (1 - alpha).
  CameraIntrinsics K = base(512, 512, 250.0, ProjectionModel::kEucm, DistortionModel::kNone);
  for (double alpha : {0.3, 0.45}) {
    CameraIntrinsics O = K;
    O.fx = K.fx / (1.0 - alpha), O.fy = K.fy / (1.0 - alpha);
    expectSameProjection(withFamily(O, ProjectionModel::kOmni, alpha / (1.0 - alpha), 0, 1),
                         withFamily(K, ProjectionModel::kEucm, 0, alpha, 1.0), 1.5);
  }
}

TEST(CameraFamiliesClosedForm, OmniOfUnitXiIsStereographic) {
  // xi = 1: m = tan(theta / 2), the stereographic projection.
  CameraIntrinsics K = base(512, 512, 200.0, ProjectionModel::kOmni, DistortionModel::kNone);
  K.xi = 1.0;
  const CameraModel cam(K);
  for (double th : {0.3, 1.2, 1.7, 2.2}) {
    const Eigen::Vector3d b(std::sin(th), 0.0, std::cos(th));
    EXPECT_NEAR(cam.project(b)->x(), K.cx + K.fx * std::tan(0.5 * th), 1e-9) << th;
  }
}

TEST(CameraFamiliesClosedForm, FovMatchesDevernayFaugeras) {
  CameraIntrinsics K = base(640, 480, 280.0, ProjectionModel::kPinhole, DistortionModel::kFov);
  K.coeffs = {0.92, 0, 0, 0};
  const CameraModel cam(K);
  const double x = 0.6, y = -0.2, r = std::hypot(x, y), w = 0.92;
  const double rd = std::atan(2.0 * r * std::tan(0.5 * w)) / w;
  const Eigen::Vector2d uv = cam.normalizedToPixel({x, y});
  EXPECT_NEAR(uv.x(), K.cx + K.fx * rd / r * x, 1e-9);
  EXPECT_NEAR(uv.y(), K.cy + K.fy * rd / r * y, 1e-9);
}

TEST(CameraFamiliesWide, FisheyeIsContinuousAcrossNinetyDegrees) {
  CameraIntrinsics K =
      base(512, 512, 190.97, ProjectionModel::kPinhole, DistortionModel::kEquidistant);
  K.coeffs = {0.0034823894, 0.0007150348, -0.0020532361, 0.0002029367};
  const CameraModel cam(K);
  EXPECT_GT(cam.maxAngleFromAxis(), 100.0 * M_PI / 180.0);
  for (const Eigen::Vector3d& dir : ring(0.5 * M_PI)) {
    const auto front = cam.project(dir + Eigen::Vector3d(0, 0, 1e-7));
    const auto back = cam.project(dir - Eigen::Vector3d(0, 0, 1e-7));
    ASSERT_TRUE(front && back);
    EXPECT_LT((*front - *back).norm(), 1e-4);
    // 95°: back to the same bearing, behind the image plane.
    const Eigen::Vector3d b95 =
        Eigen::AngleAxisd(5.0 * M_PI / 180.0, dir.cross(Eigen::Vector3d::UnitZ()).normalized())
            .inverse() *
        dir;
    const auto uv = cam.project(b95);
    ASSERT_TRUE(uv.has_value());
    EXPECT_LT((*cam.unproject(*uv) - b95.normalized()).norm(), 1e-9);
  }
}

TEST(CameraFamiliesWide, PointsOutsideTheFieldOfViewDoNotProject) {
  for (const Case& c : cases()) {
    const CameraModel cam(c.K);
    const double beyond = std::min(cam.maxAngleFromAxis() + 0.05, M_PI);
    if (beyond >= M_PI) continue;
    for (const Eigen::Vector3d& b : ring(beyond)) {
      EXPECT_FALSE(cam.inFieldOfView(b)) << c.name;
      EXPECT_FALSE(cam.project(b).has_value()) << c.name;
    }
  }
}

TEST(CameraFamiliesValidation, NamesTheProblem) {
  CameraIntrinsics K =
      base(512, 512, 158.3, ProjectionModel::kDoubleSphere, DistortionModel::kNone);
  K.xi = -0.17, K.alpha = 0.59;
  EXPECT_TRUE(validate(K, "c.yaml").isOk());
  K.alpha = 1.5;
  EXPECT_NE(validate(K, "c.yaml").message().find("ds alpha"), std::string::npos);
  K.alpha = 0.59;
  K.distortion = DistortionModel::kRadtan;
  EXPECT_NE(validate(K, "c.yaml").message().find("takes distortion none"), std::string::npos);
  K.projection = ProjectionModel::kOmni;
  K.xi = 0.9;
  EXPECT_TRUE(validate(K, "c.yaml").isOk());
  K.distortion = DistortionModel::kEquidistant;
  EXPECT_NE(validate(K, "c.yaml").message().find("radtan or none"), std::string::npos);
  K.projection = ProjectionModel::kEucm;
  K.distortion = DistortionModel::kNone;
  K.beta = 0.0;
  EXPECT_NE(validate(K, "c.yaml").message().find("eucm beta"), std::string::npos);
}

TEST(CameraFamiliesNames, KalibrSpellings) {
  EXPECT_EQ(parseProjectionModel("ds"), ProjectionModel::kDoubleSphere);
  EXPECT_EQ(parseProjectionModel("eucm"), ProjectionModel::kEucm);
  EXPECT_EQ(parseProjectionModel("omni"), ProjectionModel::kOmni);
  EXPECT_FALSE(parseProjectionModel("kb4").has_value());
  EXPECT_EQ(parseDistortionModel("fov"), DistortionModel::kFov);
  EXPECT_EQ(intrinsicsCount(ProjectionModel::kOmni), 5);
  EXPECT_EQ(intrinsicsCount(ProjectionModel::kDoubleSphere), 6);
  CameraIntrinsics K;
  K.projection = ProjectionModel::kEucm;
  const double v[6] = {0.6, 1.1, 150, 151, 250, 251};
  setKalibrIntrinsics(K, v);
  int n = 0;
  const auto back = kalibrIntrinsics(K, &n);
  ASSERT_EQ(n, 6);
  for (int i = 0; i < n; ++i) EXPECT_EQ(back[i], v[i]);
}

}  // namespace
}  // namespace dsvio
