// Motion blur: averaging sub-frames over the exposure leaves a still camera's image unchanged and
// smooths the image of a rotating one (less gradient energy), by more for a longer exposure.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/photometric.hpp"
#include "sim/renderer.hpp"
#include "sim/simulate.hpp"

namespace dsvio::sim {
namespace {

Pose yawed(double yaw) {
  Eigen::Matrix3d mount;  // EuRoC mounting: I x up, y right, z forward (G x)
  mount.col(0) = Eigen::Vector3d::UnitZ();
  mount.col(1) = -Eigen::Vector3d::UnitY();
  mount.col(2) = Eigen::Vector3d::UnitX();
  Pose p;
  p.q_ItoG = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * mount);
  p.p_IinG = Eigen::Vector3d(0.5, 0.2, 0.0);
  return p;
}

// Blurred radiance: `subframes` renders spread over yaw_span (rad), as simulate() does in time.
std::vector<float> blurred(const CameraRenderer& cam, const RenderScene& scene, double yaw_span,
                           int subframes) {
  std::vector<float> acc;
  for (int s = 0; s < subframes; ++s) {
    const double yaw = yaw_span * ((s + 0.5) / subframes - 0.5);
    cam.accumulate(scene, yawed(yaw), 1.0f / subframes, &acc);
  }
  return acc;
}

double gradientEnergy(const std::vector<float>& img, int w, int h) {
  double sum = 0.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x + 1 < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      sum += std::abs(img[i + 1] - img[i]);
    }
  }
  return sum;
}

TEST(RenderBlur, StillCameraIsUnchangedRotatingCameraIsSmoothed) {
  Scene scene;
  scene.room.min_inG = Eigen::Vector3d(-4, -4, -3);
  scene.room.max_inG = Eigen::Vector3d(4, 4, 3);
  scene.texture_seed = 9;
  const RenderScene rs = compileScene(scene);
  const StereoRigCalibration rig = scaledRig(eurocDefaultRig(), 0.5);
  auto cam = CameraRenderer::create(rig.cam0, rig.T_C0toI);
  ASSERT_TRUE(cam.isOk());
  const int w = cam->width(), h = cam->height();

  const std::vector<float> sharp = cam->render(rs, yawed(0.0));
  const std::vector<float> still = blurred(*cam, rs, 0.0, 5);
  const ImageU8 a = radianceToImage(sharp, w, h, 1.0, 0.0, 0);
  const ImageU8 b = radianceToImage(still, w, h, 1.0, 0.0, 0);
  int max_diff = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    max_diff = std::max(max_diff, std::abs(int(a.pixels[i]) - int(b.pixels[i])));
  }
  EXPECT_LE(max_diff, 1) << "sub-frames of a still camera average to the same image";

  // 3 rad/s for 5 ms and 20 ms: about 2 px and 8 px of smear at 229 px focal length.
  const double e_sharp = gradientEnergy(sharp, w, h);
  const double e_short = gradientEnergy(blurred(*cam, rs, 0.015, 5), w, h);
  const double e_long = gradientEnergy(blurred(*cam, rs, 0.06, 16), w, h);
  EXPECT_LT(e_short, 0.9 * e_sharp);
  EXPECT_LT(e_long, 0.7 * e_short);
}

}  // namespace
}  // namespace dsvio::sim
