// Initialization in motion: from a short window of stereo frames and the IMU
// between them, estimate gravity's direction (roll/pitch), velocity, gyro bias (and, where
// observable, accelerometer bias) at the newest frame, so the filter can start while the rig moves
// (S-MSCKF's static initializer cannot). Stereo depth gives metric scale; the frames' relative
// poses are compared against IMU preintegration.
//
// Method: each frame's features are triangulated by stereo (dynamic_init_vision); consecutive
// frames give the left camera's relative motion (seeded 3-point RANSAC, then Gauss-Newton on the
// reprojection errors); the chained poses over the last window_s and the IMU between them are
// aligned (dynamic_init_alignment: gyro bias, then velocities, gravity and accelerometer bias with
// |g| fixed). The state is reported at the newest frame with yaw fixed by the least rotation that
// maps the estimated gravity onto -z of G, position at the first frame's IMU position as origin.
// Any motion is accepted, rest included: stereo gives metric camera positions, so velocity and
// gravity are observable whether the rig walks, jitters in a hand, hovers, rotates in place or sits
// still (at rest tilt and accelerometer bias trade off; the bias prior bounds that and P0 says so).
// Whether the data support a start is decided by the result's own uncertainty (tilt σ, velocity σ),
// not by a motion threshold. Refusals say why: too little data, a broken chain of relative poses,
// less motion than min_travel_m if one is set, a poor fit or an uncertain result.
//
// Interface used by pipeline::Odometry: addImu for every IMU sample, addFrame for every tracked
// frame (IMU clock), then tryInitialize after each frame: the state at that frame's time, or an
// error saying why not yet.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "core/feature_measurements.hpp"
#include "core/status.hpp"
#include "core/types.hpp"
#include "estimator/init/dynamic_init_vision.hpp"
#include "estimator/state/msckf_types.hpp"

namespace dsvio::estimator {

struct DynamicInitConfig {
  double window_s = 1.0;         // data used (frames spanning at least this)
  double max_frame_gap_s = 0.2;  // a longer gap between tracked frames breaks the chain
  int min_frames = 5;
  // Largest camera displacement in the window below which to refuse; 0 (default): none, the
  // covariance gates below decide (a still or rotating start is fine with stereo depth).
  double min_travel_m = 0.0;
  double max_gravity_error_mps2 = 1.0;  // | |g free| - g |
  double max_chi2_per_dof = 100.0;      // of the alignment fit
  double max_tilt_sigma_rad = 0.035;    // refuse results less certain than this
  double max_velocity_sigma_mps = 0.1;
  double sigma_accel_bias_prior_mps2 =
      0.05;  // barely observable in a 1 s window: the prior matters
  double sigma_gyro_bias_prior_radps = 0.1;
  double sigma_position_m = 1e-3;  // suggested 1σ of the (arbitrary) origin and yaw
  double sigma_yaw_rad = 1e-3;
  double covariance_inflation = 1.0;  // multiplies the suggested covariance
  std::uint64_t seed = 1;             // RANSAC
  // Stereo points and relative poses (dynamic_init_vision); pixel thresholds at rig focal_px.
  double min_depth_m = 0.2;
  double max_depth_m = 30.0;
  double max_stereo_error_px = 2.3;
  double inlier_threshold_px = 2.3;
  int ransac_iterations = 120;
  int min_inliers = 15;
};

// What the initializer needs of the rig and sensors.
struct DynamicInitRig {
  Eigen::Isometry3d T_C0toI = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_C0toC1 = Eigen::Isometry3d::Identity();
  ImuNoise imu_noise;
  double gravity_mps2 = kDefaultGravity_mps2;
  double focal_px = 458.0;  // converts the pixel thresholds to normalized coordinates
};

struct DynamicInitResult {
  TimeNs t_ns = 0;  // the newest frame's time: start the filter here
  QuatJpl q_GtoI = QuatJpl(0, 0, 0, 1);
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_IinG = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_IinG = Eigen::Vector3d::Zero();
  Mat15 P0 = Mat15::Identity();  // suggested initial covariance
  double window_s = 0.0;         // span of the data used
  int frames = 0;
  double travel_m = 0.0;           // largest displacement from the first frame
  double gravity_free_mps2 = 0.0;  // |g| before it was fixed
  double chi2_per_dof = 0.0;
  std::string summary;  // one line for logs (frames used, residuals)
};

class DynamicInitializer {
 public:
  DynamicInitializer(const DynamicInitConfig& config, const DynamicInitRig& rig);
  // Rejects non-finite samples and times not after the previous sample.
  Status addImu(const ImuSample& sample);
  void addFrame(const FeatureMeasurements& frame);
  Expected<DynamicInitResult> tryInitialize();
  void clear();

 private:
  struct Entry {
    StereoFrame frame;
    std::optional<RelativePose> from_previous;  // empty: the chain breaks before this frame
    std::string why_broken;
  };
  DynamicInitConfig config_;
  DynamicInitRig rig_;
  StereoVisionConfig vision_;
  std::deque<ImuSample> imu_;
  std::deque<Entry> frames_;
  std::uint64_t frames_added_ = 0;  // seeds RANSAC per frame (deterministic)
};

}  // namespace dsvio::estimator
