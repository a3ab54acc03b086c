// Outlier rejection for temporal matches when the inter-frame rotation is known from the gyro
// (the two-point RANSAC of S-MSCKF, Troiani et al. 2014): with R fixed, the epipolar constraint
// x_curᵀ [t]x R x_prev = 0 is linear in the translation direction t, so two matches fix t. The
// sampling uses a seeded std::mt19937_64 (deterministic).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace dsvio::frontend {

struct RansacOptions {
  double threshold = 1.5 / 450.0;  // epipolar distance on the normalized plane [rad off it]
  int max_iterations = 100;
  double confidence = 0.995;
  std::uint64_t seed = 42;
  int min_points = 6;  // with fewer matches every match is kept (no model can be trusted)
};

struct RansacResult {
  std::vector<std::uint8_t> inlier;                 // one flag per match
  Eigen::Vector3d t_dir = Eigen::Vector3d::Zero();  // unit translation direction (sign arbitrary)
  int iterations = 0;
  int num_inliers = 0;
};

// ray_prev[i] ↔ ray_cur[i] are undistorted rays (core/feature_ray.hpp); R_prevToCur rotates
// previous camera coordinates into the current camera.
RansacResult twoPointRansac(const std::vector<Eigen::Vector3d>& ray_prev,
                            const std::vector<Eigen::Vector3d>& ray_cur,
                            const Eigen::Matrix3d& R_prevToCur, const RansacOptions& options);

// Distance of ray_cur to the epipolar line of ray_prev for the motion (R_prevToCur, t_dir): on the
// normalized plane, or for ray_cur off it the angle to the epipolar plane.
double epipolarDistance(const Eigen::Vector3d& ray_prev, const Eigen::Vector3d& ray_cur,
                        const Eigen::Matrix3d& R_prevToCur, const Eigen::Vector3d& t_dir);

}  // namespace dsvio::frontend
