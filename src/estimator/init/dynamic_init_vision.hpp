// The visual half of the motion initializer: metric 3D points from one stereo frame, and the rigid
// motion of the left camera between two stereo frames (3-point RANSAC on the stereo points, then
// Gauss-Newton on the reprojection errors in both directions and both cameras of each frame, then a
// two-view bundle adjustment with the points free, which the stereo depth errors do not bias).
// Coordinates are normalized undistorted (FeatureMeasurements); results are metric (stereo
// baseline).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/feature_measurements.hpp"
#include "core/status.hpp"

namespace dsvio::estimator {

struct StereoPoint {
  std::uint64_t id = 0;
  Eigen::Vector3d X_C0 = Eigen::Vector3d::Zero();  // [m] in the left camera
  Eigen::Vector2d xy0 = Eigen::Vector2d::Zero();
  Eigen::Vector2d xy1 = Eigen::Vector2d::Zero();
};

struct StereoFrame {
  TimeNs t_ns = 0;
  std::vector<StereoPoint> points;  // sorted by id; only features with a valid stereo depth
};

struct StereoVisionConfig {
  double min_depth_m = 0.2;
  double max_depth_m = 30.0;
  double max_stereo_error = 0.005;  // normalized: the right ray's residual at the found depth
  double inlier_threshold = 0.005;  // normalized reprojection error (≈ 2.3 px at f 458)
  int ransac_iterations = 120;
  int min_inliers = 15;
  int refine_iterations = 6;
  int bundle_iterations = 4;  // two-view bundle adjustment (points free) after the fits
};

// Points of `frame` whose left and right rays meet at a plausible depth.
StereoFrame triangulateStereo(const FeatureMeasurements& frame, const Eigen::Isometry3d& T_C0toC1,
                              const StereoVisionConfig& config);

// X_B = R_AtoB X_A + p_AinB for the left cameras of frames A and B; cov is that of the error
// [δθ, δp] with R_AtoB = Exp(δθ) R̂_AtoB, p = p̂ + δp (residual-scaled Gauss-Newton covariance).
struct RelativePose {
  Eigen::Matrix3d R_AtoB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_AinB = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Identity();
  int common = 0;  // points with stereo depth in both frames
  int inliers = 0;
  double rms = 0.0;  // normalized reprojection RMS over the inliers
};

// Deterministic for a given seed.
Expected<RelativePose> relativePose(const StereoFrame& a, const StereoFrame& b,
                                    const Eigen::Isometry3d& T_C0toC1,
                                    const StereoVisionConfig& config, std::uint64_t seed);

}  // namespace dsvio::estimator
