// The left camera's motion between two frames measured from the tracks themselves: points
// triangulated by stereo in the previous frame and their left and right observations in the
// current one, fitted by robust (Cauchy) Gauss-Newton from the gyro's rotation. The gyro rotation
// alone carries the bias (EuRoC MH_01: ~0.08 rad/s, 1.9 px of image roll per frame), which would
// otherwise bias RANSAC against good tracks near the image corners; the measured rotation both
// replaces it for outlier rejection and drives the tracker's gyro bias estimate.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace dsvio::frontend {

struct StereoPointMatch {
  Eigen::Vector3d p_inC0prev = Eigen::Vector3d::Zero();  // stereo point of the previous frame
  Eigen::Vector2d xy0_cur = Eigen::Vector2d::Zero();     // its normalized observations now
  Eigen::Vector2d xy1_cur = Eigen::Vector2d::Zero();
};

struct MotionRefinementOptions {
  double cauchy_scale = 1.0 / 450.0;  // robust scale on the normalized plane (~1 px)
  int iterations = 8;
  int min_points = 8;
  double max_rotation_change_rad = 0.02;  // larger corrections of the prior are not trusted
};

struct RelativeMotion {
  Eigen::Matrix3d R_C0prevToC0cur = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_C0previnC0cur = Eigen::Vector3d::Zero();  // p_cur = R p_prev + p
  int num_points = 0;
};

// Residual of one match for the motion (R, t) = (R_C0prevToC0cur, p_C0previnC0cur): predicted
// minus observed normalized coordinates, [left; right]. J (optional) is its Jacobian wrt the
// increment [dθ; dt] of R <- Exp(dθ) R, t <- t + dt. nullopt when the point is (nearly) behind
// either camera.
std::optional<Eigen::Vector4d> stereoMotionResidual(const StereoPointMatch& match,
                                                    const Eigen::Matrix3d& R,
                                                    const Eigen::Vector3d& t,
                                                    const Eigen::Matrix3d& R_C0toC1,
                                                    const Eigen::Vector3d& p_C0inC1,
                                                    Eigen::Matrix<double, 4, 6>* J = nullptr);

// nullopt with too few points, a degenerate system, or a correction beyond the limit.
std::optional<RelativeMotion> refineMotion(const std::vector<StereoPointMatch>& matches,
                                           const Eigen::Matrix3d& R_C0toC1,
                                           const Eigen::Vector3d& p_C0inC1,
                                           const Eigen::Matrix3d& R_prior,
                                           const MotionRefinementOptions& options = {});

}  // namespace dsvio::frontend
