// The frontend's geometry on rays off the normalized plane (wide lenses beyond 60° and 90°):
// stereo depth and epipolar distance, and the two-point RANSAC.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/feature_ray.hpp"
#include "core/rotation.hpp"
#include "frontend/stereo_geometry.hpp"
#include "frontend/two_point_ransac.hpp"
#include "synthetic_views.hpp"

namespace dsvio::frontend {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d direction(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

TEST(WideRayGeometry, StereoDepthAndEpipolarErrorBeyondNinetyDegrees) {
  const auto rig = test::syntheticRig();
  const StereoGeometry g(rig);
  const double f1 = 0.5 * (rig.cam1.fx + rig.cam1.fy);
  for (const double theta_deg : {70.0, 100.0, 140.0}) {
    // Azimuth across the baseline, where stereo has parallax.
    const Eigen::Vector3d p_C0 = 3.0 * direction(theta_deg * kDeg, 0.2);
    const Eigen::Vector3d ray0 = rayFromDirection(p_C0);
    const Eigen::Vector3d ray1 = rayFromDirection(g.rightPoint(ray0, 3.0));
    ASSERT_FALSE(isPlaneRay(ray1));
    EXPECT_LT(g.epipolarErrorPx(ray0, ray1), 1e-9);
    const auto depth = g.depthInC0(ray0, ray1);
    ASSERT_TRUE(depth) << theta_deg;
    EXPECT_NEAR(*depth, 3.0, 1e-9);  // p_C0 = depth * ray0 with a unit ray0
    // Turned 2 px (2 / f1 rad) out of the epipolar plane: 2 px.
    const Eigen::Vector3d n = (g.essential() * ray0).normalized();
    const Eigen::Vector3d off = Eigen::AngleAxisd(2.0 / f1, n.cross(ray1).normalized()) * ray1;
    EXPECT_NEAR(g.epipolarErrorPx(ray0, off), 2.0, 1e-4);
    // Along the epipolar plane: none.
    const Eigen::Vector3d along = Eigen::AngleAxisd(0.05, n) * ray1;
    EXPECT_LT(g.epipolarErrorPx(ray0, along), 1e-9);
  }
  // Rays that diverge behind the rig: no positive depth.
  const Eigen::Vector3d ray0 = direction(100.0 * kDeg, M_PI);
  EXPECT_FALSE(g.depthInC0(ray0, direction(100.0 * kDeg, 0.0)));
}

TEST(WideRayRansac, KeepsRimInliersAndRejectsOutliers) {
  // Points all around a fisheye's field of view (up to 120° off the axis), moved by (R, t).
  const Eigen::Matrix3d R = expSO3(Eigen::Vector3d(0.02, -0.03, 0.01));
  const Eigen::Vector3d t(0.1, 0.02, 0.05);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> theta(0.0, 120.0 * kDeg), phi(-M_PI, M_PI),
      depth(1.0, 8.0);
  std::normal_distribution<double> noise(0.0, 0.5 / 450.0);
  std::vector<Eigen::Vector3d> prev, cur;
  std::vector<bool> outlier;
  while (prev.size() < 200) {
    const Eigen::Vector3d p = depth(rng) * direction(theta(rng), phi(rng));
    const Eigen::Vector3d q = R * p + t;
    if (std::acos(q.normalized().z()) > 125.0 * kDeg) continue;
    const bool out = prev.size() % 10 == 0;
    Eigen::Vector3d d = q.normalized() + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    if (out) d = Eigen::AngleAxisd(0.05, d.cross(Eigen::Vector3d(0.3, 0.8, 0.1)).normalized()) * d;
    prev.push_back(rayFromDirection(p));
    cur.push_back(rayFromDirection(d));
    outlier.push_back(out);
  }
  RansacOptions opt;
  opt.threshold = 3.0 / 450.0;
  const RansacResult r = twoPointRansac(prev, cur, R, opt);
  int kept_outliers = 0, lost_inliers = 0, rim = 0;
  for (size_t i = 0; i < prev.size(); ++i) {
    if (outlier[i] && r.inlier[i]) ++kept_outliers;
    if (!outlier[i] && !r.inlier[i]) ++lost_inliers;
    if (!outlier[i] && cur[i].z() < 0.0 && r.inlier[i]) ++rim;
  }
  EXPECT_EQ(kept_outliers, 0);
  EXPECT_LE(lost_inliers, 2);
  EXPECT_GT(rim, 10);  // inliers beyond 90° kept
  EXPECT_GT(std::abs(r.t_dir.dot(t.normalized())), 0.99);
}

}  // namespace
}  // namespace dsvio::frontend
