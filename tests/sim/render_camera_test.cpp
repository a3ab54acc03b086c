// Rendering agrees with the camera model: flat disc markers at known 3D positions appear where
// CameraModel::project puts their centres (intensity centroid, sub-pixel), the same markers in the
// left and right images satisfy the calibrated epipolar geometry, and the AVX2 and portable code
// paths give identical images.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "camera/camera_model.hpp"
#include "core/rotation.hpp"
#include "sim/renderer.hpp"
#include "sim/simulate.hpp"

namespace dsvio::sim {
namespace {

// Body pose used by the tests: EuRoC mounting (x up, z forward) looking along +x of G.
Pose lookingAlongX(const Eigen::Vector3d& p_IinG) {
  Eigen::Matrix3d R_ItoG;
  R_ItoG.col(0) = Eigen::Vector3d::UnitZ();   // I x (up) -> G z
  R_ItoG.col(1) = -Eigen::Vector3d::UnitY();  // I y (right) -> G -y
  R_ItoG.col(2) = Eigen::Vector3d::UnitX();   // I z (forward) -> G x
  Pose pose;
  pose.q_ItoG = Eigen::Quaterniond(R_ItoG);
  pose.p_IinG = p_IinG;
  return pose;
}

Scene flatRoom() {
  Scene scene;
  scene.room.min_inG = Eigen::Vector3d(-6, -6, -4);
  scene.room.max_inG = Eigen::Vector3d(6, 6, 4);
  scene.textured = false;
  scene.flat_albedo = 0.2f;
  return scene;
}

struct Centroid {
  bool found = false;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
};

// Intensity centroid above the local background in a window around `guess`.
Centroid centroidNear(const std::vector<float>& img, int width, int height,
                      const Eigen::Vector2d& guess, int half_window) {
  const int cx = static_cast<int>(std::lround(guess.x())),
            cy = static_cast<int>(std::lround(guess.y()));
  if (cx - half_window < 0 || cy - half_window < 0 || cx + half_window >= width ||
      cy + half_window >= height) {
    return {};
  }
  // Background: the window border (flat surfaces, no marker there).
  double bg = 0.0;
  int n_bg = 0;
  for (int y = cy - half_window; y <= cy + half_window; ++y) {
    for (int x = cx - half_window; x <= cx + half_window; ++x) {
      if (std::abs(x - cx) == half_window || std::abs(y - cy) == half_window) {
        bg = std::max(bg, static_cast<double>(img[static_cast<size_t>(y) * width + x]));
        ++n_bg;
      }
    }
  }
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (int y = cy - half_window; y <= cy + half_window; ++y) {
    for (int x = cx - half_window; x <= cx + half_window; ++x) {
      const double w = std::max(0.0, img[static_cast<size_t>(y) * width + x] - bg);
      sw += w;
      sx += w * x;
      sy += w * y;
    }
  }
  if (n_bg == 0 || sw <= 0.0) return {};
  return {true, Eigen::Vector2d(sx / sw, sy / sw)};
}

struct MarkerSetup {
  StereoRigCalibration rig = eurocDefaultRig();
  Pose pose = lookingAlongX(Eigen::Vector3d(0.3, -0.2, 0.1));
  std::vector<Eigen::Vector3d> centres_inG;
  Scene scene = flatRoom();
};

// Discs of 3 cm radius at 2.5–4 m in front of cam0, spread over the image (corners included,
// where the radtan distortion is strongest), each facing cam0.
MarkerSetup makeMarkers(const StereoRigCalibration* rig = nullptr,
                        const std::vector<double>& us = {90.37, 250.81, 376.12, 500.55, 640.93},
                        const std::vector<double>& vs = {60.44, 240.18, 420.71}) {
  MarkerSetup s;
  if (rig) s.rig = *rig;
  const CameraModel cam0(s.rig.cam0);
  const Eigen::Isometry3d T_ItoG = Eigen::Translation3d(s.pose.p_IinG) * s.pose.q_ItoG;
  const Eigen::Isometry3d T_C0toG = T_ItoG * s.rig.T_C0toI;
  int k = 0;
  for (double v : vs) {  // off the pixel grid: a sub-pixel test
    for (double u : us) {
      const Eigen::Vector3d ray = *cam0.unproject(Eigen::Vector2d(u, v));
      const double depth = 2.5 + 0.1 * (k++ % 16);
      // Depth along the axis for the pinhole rig; along the ray for wide ones (beyond 90°).
      const Eigen::Vector3d p_inC0 = rig ? Eigen::Vector3d(ray * depth) : ray * (depth / ray.z());
      DiscMarker m;
      m.centre_inG = T_C0toG * p_inC0;
      m.normal_inG = -(T_C0toG.linear() * ray);
      m.radius_m = 0.03;
      m.albedo = 1.0f;
      s.scene.markers.push_back(m);
      s.centres_inG.push_back(m.centre_inG);
    }
  }
  return s;
}

void expectCentroidsAtProjection(const MarkerSetup& s, int min_markers) {
  const RenderScene rs = compileScene(s.scene);
  const Eigen::Isometry3d T_ItoG = Eigen::Translation3d(s.pose.p_IinG) * s.pose.q_ItoG;
  for (int c = 0; c < 2; ++c) {
    const CameraIntrinsics& K = c == 0 ? s.rig.cam0 : s.rig.cam1;
    const Eigen::Isometry3d& T_CtoI = c == 0 ? s.rig.T_C0toI : s.rig.T_C1toI;
    auto renderer = CameraRenderer::create(K, T_CtoI);
    ASSERT_TRUE(renderer.isOk()) << renderer.message();
    const std::vector<float> img = renderer->render(rs, s.pose);
    const CameraModel cam(K);
    double max_err = 0.0;
    int measured = 0;
    for (const Eigen::Vector3d& p_G : s.centres_inG) {
      const Eigen::Vector3d p_C = (T_ItoG * T_CtoI).inverse() * p_G;
      const auto uv = cam.project(p_C);
      ASSERT_TRUE(uv.has_value());
      const Centroid cen = centroidNear(img, K.width, K.height, *uv, 9);
      if (!cen.found) continue;  // near the border of cam1
      max_err = std::max(max_err, (cen.uv - *uv).norm());
      ++measured;
    }
    EXPECT_GE(measured, min_markers) << "camera " << c;
    EXPECT_LT(max_err, 0.3) << "camera " << c << ": centroid vs CameraModel::project [px]";
    std::printf("camera %d: %d markers, max centroid error %.4f px\n", c, measured, max_err);
  }
}

TEST(RenderCamera, MarkerCentroidsMatchCameraProjection) {
  expectCentroidsAtProjection(makeMarkers(), 12);
}

// 512x512 TUM-VI-like wide cameras on the EuRoC mounting: markers over the whole image, the
// corners more than 90° off the axis.
TEST(RenderCamera, MarkerCentroidsMatchProjectionThroughWideRigs) {
  StereoRigCalibration rig = eurocDefaultRig();
  for (CameraIntrinsics* K : {&rig.cam0, &rig.cam1}) {
    *K = CameraIntrinsics{};
    K->width = K->height = 512;
    K->cx = 254.93, K->cy = 256.90;
  }
  rig.cam1.cx = 252.6;
  std::vector<StereoRigCalibration> rigs;
  for (CameraIntrinsics* K : {&rig.cam0, &rig.cam1}) {
    K->fx = K->fy = 190.97;
    K->distortion = DistortionModel::kEquidistant;
    K->coeffs = {0.0034823894, 0.0007150348, -0.0020532361, 0.0002029367};
  }
  rigs.push_back(rig);
  for (CameraIntrinsics* K : {&rig.cam0, &rig.cam1}) {
    K->fx = K->fy = 158.28;
    K->distortion = DistortionModel::kNone;
    K->coeffs = {};
    K->projection = ProjectionModel::kDoubleSphere;
    K->xi = -0.17, K->alpha = 0.59;
  }
  rigs.push_back(rig);
  for (const StereoRigCalibration& r : rigs) {
    SCOPED_TRACE(toString(r.cam0.projection) + "-" + toString(r.cam0.distortion));
    const MarkerSetup s =
        makeMarkers(&r, {30.37, 140.81, 256.12, 370.55, 480.93}, {30.44, 256.18, 480.71});
    int beyond_90 = 0;
    const Eigen::Isometry3d T_C0toG =
        (Eigen::Translation3d(s.pose.p_IinG) * s.pose.q_ItoG) * r.T_C0toI;
    for (const Eigen::Vector3d& p_G : s.centres_inG) beyond_90 += (T_C0toG.inverse() * p_G).z() < 0;
    EXPECT_GE(beyond_90, 4);
    expectCentroidsAtProjection(s, 11);
  }
}

TEST(RenderCamera, LeftRightCentroidsSatisfyEpipolarGeometry) {
  const MarkerSetup s = makeMarkers();
  const RenderScene rs = compileScene(s.scene);
  auto r0 = CameraRenderer::create(s.rig.cam0, s.rig.T_C0toI);
  auto r1 = CameraRenderer::create(s.rig.cam1, s.rig.T_C1toI);
  ASSERT_TRUE(r0.isOk() && r1.isOk());
  const std::vector<float> img0 = r0->render(rs, s.pose), img1 = r1->render(rs, s.pose);
  const CameraModel cam0(s.rig.cam0), cam1(s.rig.cam1);
  const Eigen::Isometry3d T_C0toC1 = s.rig.T_C0toC1();
  const Eigen::Matrix3d E = skew(T_C0toC1.translation()) * T_C0toC1.linear();
  const Eigen::Isometry3d T_ItoG = Eigen::Translation3d(s.pose.p_IinG) * s.pose.q_ItoG;
  int pairs = 0;
  double max_err_px = 0.0;
  for (const Eigen::Vector3d& p_G : s.centres_inG) {
    // Guesses from the known point; the measurement is the rendered centroid in each image.
    const auto g0 = cam0.project((T_ItoG * s.rig.T_C0toI).inverse() * p_G);
    const auto g1 = cam1.project((T_ItoG * s.rig.T_C1toI).inverse() * p_G);
    const Centroid c0 = centroidNear(img0, s.rig.cam0.width, s.rig.cam0.height, *g0, 9);
    const Centroid c1 = centroidNear(img1, s.rig.cam1.width, s.rig.cam1.height, *g1, 9);
    if (!c0.found || !c1.found) continue;
    const auto n0 = cam0.pixelToNormalized(c0.uv), n1 = cam1.pixelToNormalized(c1.uv);
    ASSERT_TRUE(n0 && n1);
    const Eigen::Vector3d x0(n0->x(), n0->y(), 1.0), x1(n1->x(), n1->y(), 1.0);
    const Eigen::Vector3d line = E * x0;  // epipolar line of x0 in camera 1's normalized plane
    const double dist = std::abs(x1.dot(line)) / line.head<2>().norm();
    max_err_px = std::max(max_err_px, dist * s.rig.cam1.fx);
    ++pairs;
  }
  std::printf("%d stereo pairs, max epipolar distance %.4f px\n", pairs, max_err_px);
  EXPECT_GE(pairs, 10);
  EXPECT_LT(max_err_px, 0.5) << "distance to the epipolar line, pixel equivalent";
}

TEST(RenderCamera, Avx2AndPortablePathsGiveIdenticalImages) {
  std::vector<Eigen::Vector3d> path;
  for (int i = 0; i < 100; ++i) path.emplace_back(0.04 * i, 0.02 * i, 0.0);
  SceneConfig cfg;
  cfg.seed = 11;
  auto scene = buildScene(path, cfg);
  ASSERT_TRUE(scene.isOk());
  const RenderScene rs = compileScene(*scene);
  const StereoRigCalibration rig = scaledRig(eurocDefaultRig(), 0.5);
  auto fast = CameraRenderer::create(rig.cam0, rig.T_C0toI);
  auto portable = CameraRenderer::create(rig.cam0, rig.T_C0toI);
  ASSERT_TRUE(fast.isOk() && portable.isOk());
  portable->setAllowAvx2(false);
  const Pose pose = lookingAlongX(Eigen::Vector3d(1.0, 0.5, 0.2));
  const std::vector<float> a = fast->render(rs, pose), b = portable->render(rs, pose);
  ASSERT_EQ(a.size(), b.size());
  size_t differing = 0;
  for (size_t i = 0; i < a.size(); ++i) differing += a[i] != b[i] ? 1 : 0;
  EXPECT_EQ(differing, 0u);
}

}  // namespace
}  // namespace dsvio::sim
