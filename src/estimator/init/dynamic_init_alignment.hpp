// The visual-inertial alignment of the motion initializer (the idea of VINS-Mono's and
// ORB-SLAM3's inertial initialization, with metric scale known from stereo): given the IMU poses
// of a few frames from vision (in V, the first frame's left camera, yaw and position arbitrary)
// and the IMU between them,
//  1. gyro bias from rotation consistency: Log(ΔR(b_g)ᵀ R_vis) = 0 for each frame pair (iterated,
//     re-integrating with the new bias);
//  2. velocities, gravity in V and accelerometer bias (with a prior) from the preintegrated
//     velocity and position changes, linear in all of them: first with gravity free (its norm is a
//     check), then Gauss-Newton with |g| fixed (two tangent parameters);
//  3. covariances from the whitened normal equations, scaled up by χ²/dof when the fit is worse
//     than the noise model says.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"
#include "estimator/init/dynamic_init_vision.hpp"

namespace dsvio::estimator {

struct AlignmentInput {
  std::vector<TimeNs> t_ns;              // frame times, increasing
  std::vector<Eigen::Matrix3d> R_C0toV;  // left camera orientation per frame
  std::vector<Eigen::Vector3d> p_C0inV;  // [m]
  std::vector<RelativePose> relative;    // relative[k]: frame k to k+1 (for its covariance)
  std::vector<ImuSample> imu;            // covering [t_ns.front(), t_ns.back()]
};

struct AlignmentConfig {
  Eigen::Isometry3d T_C0toI = Eigen::Isometry3d::Identity();
  ImuNoise noise;
  double gravity_mps2 = kDefaultGravity_mps2;
  double sigma_gyro_bias_prior_radps = 0.1;
  double sigma_accel_bias_prior_mps2 = 0.1;
  int gyro_iterations = 3;
  int gravity_iterations = 4;
};

struct AlignmentResult {
  std::vector<Eigen::Matrix3d> R_ItoV;  // per frame
  std::vector<Eigen::Vector3d> p_IinV;
  std::vector<Eigen::Vector3d> v_IinV;
  Eigen::Vector3d g_V = Eigen::Vector3d::Zero();       // |g_V| = gravity_mps2
  Eigen::Vector3d g_V_free = Eigen::Vector3d::Zero();  // the unconstrained estimate
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov_bg = Eigen::Matrix3d::Identity();
  // Joint covariance of [v_newest (3), w (2), b_a (3)], with g_V's error ≈ |g| B w.
  Eigen::Matrix<double, 8, 8> cov_v_w_ba = Eigen::Matrix<double, 8, 8>::Identity();
  Eigen::Matrix<double, 3, 2> B = Eigen::Matrix<double, 3, 2>::Zero();  // tangent basis at g_V
  double gyro_chi2_per_dof = 0.0;
  double chi2_per_dof = 0.0;
};

Expected<AlignmentResult> alignVisualInertial(const AlignmentInput& in,
                                              const AlignmentConfig& config);

}  // namespace dsvio::estimator
