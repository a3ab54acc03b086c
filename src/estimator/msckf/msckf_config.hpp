// Settings of the stage-2 MSCKF (S-MSCKF baseline with OC-EKF): what a user chooses, each in one
// field. What comes from the sensors (IMU noise, extrinsics, focal length, time-shift prior) is the
// estimator's RigModel (rig_model.hpp); the settings in pixels here become normalized image units
// with its focal_px.
#pragma once

#include "core/status.hpp"
#include "core/types.hpp"
#include "estimator/calib/calib_state.hpp"
#include "estimator/clones/clone_policy.hpp"
#include "estimator/filter/triangulation.hpp"
#include "estimator/noise/feature_noise_meter.hpp"
#include "estimator/noise/imu_noise_meter.hpp"

namespace dsvio::estimator {

struct MsckfConfig {
  // The propagation's white-noise densities measured from the IMU stream (imu_noise_meter.hpp),
  // the rig's densities (RigModel::imu_noise) being the floor.
  ImuNoiseMeterConfig noise_from_data;
  double gravity_mps2 = kDefaultGravity_mps2;  // g_G = (0, 0, -gravity)
  double feature_sigma_px = 1.0;               // image noise per coordinate [cam0 px]
  // The image noise measured from the updates' innovations (feature_noise_meter.hpp), bounded
  // around feature_sigma_px.
  FeatureNoiseMeterConfig feature_noise_from_data;

  int max_clones = 20;       // window size N (S-MSCKF's EuRoC setting)
  int min_track_length = 3;  // ended tracks with fewer observations are dropped unused
  int max_track_length =
      20;  // live tracks this long are used (and their observations consumed); 0 off
  // Row budget of one frame's update: live tracks at max_track_length beyond it wait for the next
  // frame (update_budget.hpp); 0: no budget. A mean frame stacks ~300 rows, the spikes ~1000.
  int max_update_rows = 500;
  // SLAM landmarks in the state beside the MSCKF features, at most this many (slam_landmarks.hpp);
  // 0: a pure MSCKF.
  int slam_features = 0;
  bool observability_constraint = true;  // OC-EKF on Φ and the measurement Jacobians
  bool chi2_gating = true;
  double chi2_probability = 0.95;
  TriangulationConfig triangulation;
  ClonePolicyKind clone_policy = ClonePolicyKind::kSmsckf;
  SmsckfPolicyConfig smsckf;
  KeyframePolicyConfig keyframe;
  // Online calibration of the camera-IMU time shift and cam0 extrinsics (calib_state.hpp); the
  // rig's T_C0toI and time shift are then the prior.
  CalibConfig calib;

  // Input handling.
  double max_frame_extrapolation_s = 0.02;  // a frame this far past the last IMU sample is refused
  double max_imu_gap_s = 0.05;              // longer IMU gaps are bridged but counted and logged

  Status validate() const;
};

}  // namespace dsvio::estimator
