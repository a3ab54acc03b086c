#include "camera/camera_model.hpp"

#include <gtest/gtest.h>

#include "common/numeric_jacobian.hpp"

namespace dsvio {
namespace {

CameraIntrinsics eurocCam0() {  // EuRoC cam0, pinhole + radtan
  CameraIntrinsics K;
  K.width = 752;
  K.height = 480;
  K.fx = 458.654, K.fy = 457.296, K.cx = 367.215, K.cy = 248.375;
  K.distortion = DistortionModel::kRadtan;
  K.coeffs = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  return K;
}

CameraIntrinsics fisheye() {  // TUM-VI-like equidistant camera
  CameraIntrinsics K;
  K.width = 512;
  K.height = 512;
  K.fx = 190.97, K.fy = 190.97, K.cx = 254.93, K.cy = 256.90;
  K.distortion = DistortionModel::kEquidistant;
  K.coeffs = {0.0034823894, 0.0007150348, -0.0020532361, 0.0002029367};
  return K;
}

class CameraModelTest : public ::testing::TestWithParam<CameraIntrinsics> {};

TEST_P(CameraModelTest, ProjectJacobianMatchesFiniteDifferences) {
  const CameraModel cam(GetParam());
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.3, -0.2, 2.0), Eigen::Vector3d(-0.8, 0.5, 1.5),
                                   Eigen::Vector3d(0.0, 0.0, 3.0), Eigen::Vector3d(1e-12, 0, 1)}) {
    Eigen::Matrix<double, 2, 3> J;
    ASSERT_TRUE(cam.project(p, &J).has_value());
    const auto J_num = test::numericJacobian<2, 3>(
        [&](const Eigen::Vector3d& x) -> Eigen::Vector2d { return *cam.project(x); }, p);
    EXPECT_MATRIX_NEAR(J, J_num, 1e-4 * J.norm());
  }
}

TEST_P(CameraModelTest, DistortionJacobianMatchesFiniteDifferences) {
  const CameraModel cam(GetParam());
  for (const Eigen::Vector2d& xy :
       {Eigen::Vector2d(0.4, -0.3), Eigen::Vector2d(-0.6, 0.35), Eigen::Vector2d(0.05, 0.0)}) {
    Eigen::Matrix2d J;
    cam.normalizedToPixel(xy, &J);
    const auto J_num = test::numericJacobian<2, 2>(
        [&](const Eigen::Vector2d& x) -> Eigen::Vector2d { return cam.normalizedToPixel(x); }, xy);
    EXPECT_MATRIX_NEAR(J, J_num, 1e-4 * J.norm());
  }
}

TEST_P(CameraModelTest, UnprojectInvertsProjectOverTheImage) {
  const CameraModel cam(GetParam());
  const auto& K = cam.intrinsics();
  for (int v = 0; v < K.height; v += 37) {
    for (int u = 0; u < K.width; u += 41) {
      const Eigen::Vector2d uv(u, v);
      // A z=1 plane cannot hold rays at 90° or more: the fisheye corners are out of scope.
      const double theta_d = std::hypot((u - K.cx) / K.fx, (v - K.cy) / K.fy);
      if (K.distortion == DistortionModel::kEquidistant && theta_d > 1.3) continue;
      const auto bearing = cam.unproject(uv);
      ASSERT_TRUE(bearing.has_value()) << uv.transpose();
      EXPECT_NEAR(bearing->norm(), 1.0, 1e-12);
      const auto back = cam.project(2.5 * *bearing);
      ASSERT_TRUE(back.has_value());
      EXPECT_LT((*back - uv).norm(), 1e-6) << uv.transpose();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, CameraModelTest, ::testing::Values(eurocCam0(), fisheye()),
                         [](const auto& p) { return toString(p.param.distortion); });

TEST(CameraModel, RadtanMatchesOpenCvClosedForm) {
  // Hand-evaluated Brown-Conrady model at one point (OpenCV's projectPoints formula).
  const CameraModel cam(eurocCam0());
  const double x = 0.2, y = -0.1, r2 = x * x + y * y;
  const auto& c = eurocCam0().coeffs;
  const double radial = 1 + c[0] * r2 + c[1] * r2 * r2;
  const double xd = x * radial + 2 * c[2] * x * y + c[3] * (r2 + 2 * x * x);
  const double yd = y * radial + c[2] * (r2 + 2 * y * y) + 2 * c[3] * x * y;
  const Eigen::Vector2d uv = cam.normalizedToPixel({x, y});
  EXPECT_NEAR(uv.x(), 458.654 * xd + 367.215, 1e-9);
  EXPECT_NEAR(uv.y(), 457.296 * yd + 248.375, 1e-9);
}

TEST(CameraModel, EquidistantMatchesThetaPolynomial) {
  const CameraModel cam(fisheye());
  const Eigen::Vector3d p(0.5, 0.2, 0.7);
  const double r = std::hypot(p.x() / p.z(), p.y() / p.z()), th = std::atan(r);
  const auto& k = fisheye().coeffs;
  const double thd = th * (1 + k[0] * th * th + k[1] * std::pow(th, 4) + k[2] * std::pow(th, 6) +
                           k[3] * std::pow(th, 8));
  const Eigen::Vector2d uv = *cam.project(p);
  EXPECT_NEAR(uv.x(), 190.97 * thd / r * p.x() / p.z() + 254.93, 1e-9);
  EXPECT_NEAR(uv.y(), 190.97 * thd / r * p.y() / p.z() + 256.90, 1e-9);
}

TEST(CameraModel, PointsBehindTheCameraDoNotProject) {
  const CameraModel cam(eurocCam0());
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0.1, 0.1, -1.0)).has_value());
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0.1, 0.1, 0.0)).has_value());
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0.1, 0.1, std::nan(""))).has_value());
}

TEST(CameraModel, ValidationNamesTheProblem) {
  CameraIntrinsics K = eurocCam0();
  EXPECT_TRUE(validate(K, "cam0.yaml").isOk());
  K.fx = -1;
  EXPECT_NE(validate(K, "cam0.yaml").message().find("cam0.yaml: focal"), std::string::npos);
  K = eurocCam0();
  K.width = 0;
  EXPECT_FALSE(validate(K, "cam0.yaml").isOk());
  K = eurocCam0();
  K.coeffs[1] = std::nan("");
  EXPECT_FALSE(validate(K, "cam0.yaml").isOk());
}

TEST(CameraModel, DistortionNames) {
  EXPECT_EQ(parseDistortionModel("radial-tangential"), DistortionModel::kRadtan);
  EXPECT_EQ(parseDistortionModel("radtan"), DistortionModel::kRadtan);
  EXPECT_EQ(parseDistortionModel("equidistant"), DistortionModel::kEquidistant);
  EXPECT_FALSE(parseDistortionModel("omni").has_value());
  EXPECT_EQ(parseDistortionModel("fov"), DistortionModel::kFov);
  EXPECT_EQ(toString(DistortionModel::kEquidistant), "equidistant");
}

}  // namespace
}  // namespace dsvio
