// A small synthetic world for driving the estimator without images (test support only; the full
// image simulator lives in src/sim and is deliberately not used here).
//
// - Trajectory: analytic, smooth: a Lissajous figure-eight in x/y with a vertical bob (~1 m/s),
//   orientation Rz(yaw) Ry(pitch) Rx(roll) · R_base with sinusoidal and drifting yaw, where R_base
//   makes the IMU's x axis point up and its z axis (the EuRoC cameras' optical axis) horizontal.
//   Velocity, acceleration and body rate are exact derivatives.
// - IMU at 200 Hz: exact ω and specific force f = R_GtoI (a - g), plus bias random walks and white
//   noise drawn from Kalibr densities (discrete σ = σ_c / √dt), seeded.
// - Landmarks on the walls, floor and ceiling of a room around the trajectory; per 20 Hz frame,
//   FeatureMeasurements of the visible ones (both cameras, EuRoC extrinsics, 752×480 at f 458 for
//   visibility) with Gaussian pixel noise converted to normalized units; tracks start on visible
//   landmarks up to a feature budget and live a random number of frames.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/feature_measurements.hpp"
#include "core/types.hpp"
#include "estimator/state/msckf_types.hpp"

namespace dsvio::estimator::test {

struct TruthState {
  TimeNs t_ns = 0;
  Eigen::Matrix3d R_ItoG = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_IinG = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_IinG = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_IinG = Eigen::Vector3d::Zero();  // kinematic acceleration
  Eigen::Vector3d w_IinI = Eigen::Vector3d::Zero();  // body rate
};

// The analytic trajectory, t in seconds from the start.
TruthState lissajousTruth(double t_s, double speed_scale = 1.0);

struct SimConfig {
  double duration_s = 20.0;
  TimeNs t0_ns = 1'000'000'000;  // nonzero on purpose
  int imu_rate_hz = 200;
  int camera_rate_hz = 20;
  double speed_scale = 1.0;
  double gravity_mps2 = 9.81;
  ImuNoise imu_noise;
  bool imu_noise_on = true;
  Eigen::Vector3d b_g0 = Eigen::Vector3d(0.002, -0.003, 0.001);
  Eigen::Vector3d b_a0 = Eigen::Vector3d(0.02, -0.03, 0.01);
  double pixel_sigma_px = 0.5;
  double focal_px = 458.0;
  int width_px = 752;
  int height_px = 480;
  int num_landmarks = 3000;
  int max_features = 150;
  int min_track_frames = 5;
  int max_track_frames = 40;
  std::uint64_t seed = 1;
  // Calibration truth (online calibration tests): the image stamped t_cam is taken at IMU time
  // t_cam + timeshift_s, and the cameras sit at the nominal extrinsic perturbed by
  // R_ItoC0,true = exp(-[extrinsic_dtheta]×) R_ItoC0, p_C0inI,true = p_C0inI + extrinsic_dp (the
  // stereo pair moves rigidly). The filter is given the nominal values (SimData::T_C0toI).
  double timeshift_s = 0.0;
  Eigen::Vector3d extrinsic_dtheta = Eigen::Vector3d::Zero();
  Eigen::Vector3d extrinsic_dp = Eigen::Vector3d::Zero();
  // The cameras' own calibration truth: each camera's pinhole lens (written: f, f, w/2, h/2, no
  // distortion) is off by cam*_dk = [δfx δfy δcx δcy] px (true minus written), and the stereo
  // extrinsic by R_C0toC1,true = exp(-[stereo_dtheta]×) R_C0toC1, p_C0inC1,true = p + stereo_dp.
  // The measurements are the true lens's pixels read through the written lens.
  Eigen::Vector4d cam0_dk = Eigen::Vector4d::Zero();
  Eigen::Vector4d cam1_dk = Eigen::Vector4d::Zero();
  Eigen::Vector3d stereo_dtheta = Eigen::Vector3d::Zero();
  Eigen::Vector3d stereo_dp = Eigen::Vector3d::Zero();
};

struct SimData {
  SimConfig config;
  Eigen::Isometry3d T_C0toI, T_C1toI, T_C0toC1;  // nominal (what the filter is told)
  Eigen::Isometry3d T_C0toI_true;                // what rendered the frames
  Eigen::Isometry3d T_C0toC1_true;
  std::vector<ImuSample> imu;
  std::vector<TruthState> imu_truth;      // same index as imu
  std::vector<Eigen::Vector3d> b_g, b_a;  // true biases at each IMU sample
  std::vector<FeatureMeasurements> frames;
  std::vector<Eigen::Vector3d> landmarks_G;
  double sigma_normalized() const { return config.pixel_sigma_px / config.focal_px; }
};

SimData simulate(const SimConfig& config);

// The true IMU state (JPL) at IMU sample k.
ImuState truthImuState(const SimData& sim, size_t k);

}  // namespace dsvio::estimator::test
