// Scene construction: the room encloses the path with the margin, obstacles stay clear of every
// path position (and between samples), and the rendered texture gives trackers plenty of corners.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/photometric.hpp"
#include "sim/renderer.hpp"
#include "sim/scene.hpp"
#include "sim/simulate.hpp"

namespace dsvio::sim {
namespace {

std::vector<Eigen::Vector3d> helixPath() {
  std::vector<Eigen::Vector3d> path;
  for (int i = 0; i <= 2000; ++i) {
    const double s = 0.005 * i;  // 10 "seconds"
    path.emplace_back(3.0 * std::cos(0.6 * s), 2.0 * std::sin(0.6 * s), 1.0 + 0.3 * std::sin(s));
  }
  return path;
}

TEST(Scene, RoomEnclosesPathWithMarginAndObstaclesKeepClear) {
  const std::vector<Eigen::Vector3d> path = helixPath();
  SceneConfig cfg;
  cfg.seed = 3;
  auto scene = buildScene(path, cfg);
  ASSERT_TRUE(scene.isOk()) << scene.message();
  for (const auto& p : path) {
    EXPECT_TRUE(((p - scene->room.min_inG).array() >= cfg.margin_m - 1e-9).all());
    EXPECT_TRUE(((scene->room.max_inG - p).array() >= cfg.margin_m - 1e-9).all());
  }
  EXPECT_GE(static_cast<int>(scene->boxes.size()), cfg.min_obstacles);
  EXPECT_GE(minObstacleDistance(*scene, path), cfg.clearance_m);
  // Between samples too: a path 10× denser than the one the scene saw.
  std::vector<Eigen::Vector3d> dense;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    for (int k = 0; k < 10; ++k) dense.push_back(path[i] + (path[i + 1] - path[i]) * (0.1 * k));
  }
  EXPECT_GE(minObstacleDistance(*scene, dense), cfg.clearance_m);
  for (const auto& b : scene->boxes) {
    EXPECT_TRUE(((b.min_inG - scene->room.min_inG).array() >= -1e-9).all());
    EXPECT_TRUE(((scene->room.max_inG - b.max_inG).array() >= -1e-9).all());
  }
}

TEST(Scene, SeedDecidesTheObstacles) {
  const std::vector<Eigen::Vector3d> path = helixPath();
  SceneConfig a, b;
  a.seed = 1;
  b.seed = 2;
  const Scene s1 = *buildScene(path, a), s1b = *buildScene(path, a), s2 = *buildScene(path, b);
  ASSERT_EQ(s1.boxes.size(), s1b.boxes.size());
  for (size_t i = 0; i < s1.boxes.size(); ++i) {
    EXPECT_EQ(s1.boxes[i].min_inG, s1b.boxes[i].min_inG);
    EXPECT_EQ(s1.boxes[i].max_inG, s1b.boxes[i].max_inG);
  }
  EXPECT_NE(s1.boxes.front().min_inG, s2.boxes.front().min_inG);
}

TEST(Scene, RejectsEmptyOrNonFinitePath) {
  EXPECT_FALSE(buildScene({}, SceneConfig{}).isOk());
  std::vector<Eigen::Vector3d> path = {Eigen::Vector3d::Zero(), Eigen::Vector3d(NAN, 0.0, 0.0)};
  const auto r = buildScene(path, SceneConfig{});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("not finite"), std::string::npos);
}

TEST(Scene, RenderedImagesHaveHundredsOfCorners) {
  const std::vector<Eigen::Vector3d> path = helixPath();
  SceneConfig cfg;
  cfg.seed = 5;
  const RenderScene rs = compileScene(*buildScene(path, cfg));
  const StereoRigCalibration rig = eurocDefaultRig();
  auto renderer = CameraRenderer::create(rig.cam0, rig.T_C0toI);
  ASSERT_TRUE(renderer.isOk());
  // Three viewpoints on the path, looking along it (EuRoC mounting: I x up, z forward).
  for (int k : {0, 700, 1400}) {
    const Eigen::Vector3d fwd = (path[k + 1] - path[k]).normalized();
    Eigen::Matrix3d R_ItoG;
    R_ItoG.col(0) = Eigen::Vector3d::UnitZ();
    R_ItoG.col(2) = (fwd - fwd.z() * Eigen::Vector3d::UnitZ()).normalized();
    R_ItoG.col(1) = R_ItoG.col(2).cross(R_ItoG.col(0));
    Pose pose;
    pose.q_ItoG = Eigen::Quaterniond(R_ItoG);
    pose.p_IinG = path[k];
    const ImageU8 img =
        radianceToImage(renderer->render(rs, pose), rig.cam0.width, rig.cam0.height, 1.0, 2.0, 1);
    const cv::Mat mat(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.pixels.data()));
    std::vector<cv::Point2f> corners;
    cv::goodFeaturesToTrack(mat, corners, 2000, 0.01, 8.0);
    EXPECT_GE(corners.size(), 300u) << "viewpoint " << k;
    cv::Scalar mean, stddev;
    cv::meanStdDev(mat, mean, stddev);
    EXPECT_GT(stddev[0], 25.0) << "contrast at viewpoint " << k;
  }
}

}  // namespace
}  // namespace dsvio::sim
