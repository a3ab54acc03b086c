// The stage-2 stereo MSCKF with OC-EKF (S-MSCKF baseline): feed it IMU samples and per-frame
// feature measurements in time order; read the IMU pose, its covariance and stats.
//
// Per frame (msckf_vio's order): propagate to the frame time, clone the left-camera pose, add the
// observations to the tracks, then one EKF update with (a) tracks that ended, (b) tracks that
// reached max_track_length, (c) the observations of the clones the policy removes; finally
// marginalize those clones. (a) and (b) share a row budget (max_update_rows, update_budget.hpp):
// the tracks beyond it wait for a later frame.
//
// Bad input is refused with an error and leaves the state untouched:
// - propagate: non-finite samples; times not after the previous sample (out of order, duplicate).
//   Gaps longer than max_imu_gap_s are bridged (the covariance grows accordingly) and counted.
// - processFrame: before initialize; a frame older than the state; a frame more than
//   max_frame_extrapolation_s after the last IMU sample (the state is propagated up to the frame
//   by holding the last sample over shorter distances). Non-finite or duplicate features in a
//   frame are skipped and counted.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>

#include "core/feature_measurements.hpp"
#include "core/status.hpp"
#include "core/types.hpp"
#include "estimator/calib/camera_calibration.hpp"
#include "estimator/calib/online_calibration.hpp"
#include "estimator/clones/clone_policy.hpp"
#include "estimator/filter/chi2.hpp"
#include "estimator/filter/feature_map.hpp"
#include "estimator/filter/feature_update.hpp"
#include "estimator/filter/propagator.hpp"
#include "estimator/msckf/msckf_config.hpp"
#include "estimator/msckf/rig_model.hpp"
#include "estimator/slam/slam_landmarks.hpp"
#include "estimator/state/msckf_state.hpp"

namespace dsvio::estimator {

struct EstimatorStats {
  std::uint64_t frames = 0;
  std::uint64_t imu_samples = 0;
  std::uint64_t imu_rejected = 0;  // non-finite or not increasing in time
  std::uint64_t imu_gaps = 0;      // gaps above max_imu_gap_s (bridged)
  std::uint64_t frames_rejected = 0;
  std::uint64_t observations_rejected = 0;  // non-finite / duplicate features
  std::uint64_t features_used = 0;
  std::uint64_t features_rejected_gating = 0;
  std::uint64_t features_rejected_triangulation = 0;
  std::uint64_t features_too_short = 0;
  std::uint64_t updates = 0;
  std::uint64_t updates_failed = 0;
  std::uint64_t clones_removed = 0;
  std::uint64_t features_deferred = 0;  // due live tracks over a frame's row budget (waited)
  // The last frame.
  int last_features_used = 0;
  int last_rejected_gating = 0;
  int last_update_rows = 0;  // rows after compression
  double last_tracking_rate = 0.0;
  int frames_without_update = 0;  // consecutive frames with no accepted feature
  int clones = 0;                 // window size after the last frame
  int tracks = 0;                 // live feature tracks after the last frame
  SlamStats slam;                 // SLAM landmarks (slam_features > 0)
  double feature_sigma = 0.0;     // image noise the updates use now (normalized units)
};

class MsckfEstimator {
 public:
  // `config`: the user's settings; `rig`: what the sensors are (rig_model.hpp). Both are checked
  // here; initialize refuses when either is invalid.
  MsckfEstimator(const MsckfConfig& config, const RigModel& rig);

  // Starts (or restarts) the filter at t_ns with the given IMU state and its 15×15 covariance in
  // the error-state order [δθ, b̃_g, ṽ, b̃_a, p̃]. Clears clones and tracks.
  Status initialize(TimeNs t_ns, const QuatJpl& q_GtoI, const Eigen::Vector3d& b_g,
                    const Eigen::Vector3d& v_IinG, const Eigen::Vector3d& b_a,
                    const Eigen::Vector3d& p_IinG, const Mat15& P0);
  bool initialized() const { return state_.initialized(); }
  // Back to uninitialized (e.g. after a health failure); stats are kept.
  void reset();

  Status propagate(const ImuSample& sample);
  // Every IMU sample of the stream, initialized or not (and across resets), for the noise meter
  // (MsckfConfig::noise_from_data); the next propagations use its densities.
  void observeImu(const ImuSample& sample);
  // G Q_c Gᵀ the propagation uses now, at an orientation.
  Mat15 propagationNoise(const Eigen::Matrix3d& R_GtoI) const {
    return propagator_.continuousNoise(R_GtoI);
  }
  Status processFrame(const FeatureMeasurements& frame);

  // An update from another measurement source (e.g. a gravity measurement) over state variables.
  Status applyUpdate(const VariableList& vars, const Eigen::MatrixXd& H, const Eigen::VectorXd& r,
                     const Eigen::MatrixXd& R);

  TimeNs timeNs() const { return state_.imu().t_ns; }
  const ImuState& imuState() const { return state_.imu(); }
  Pose pose() const;  // Hamilton q_ItoG, p_IinG
  // [δθ (in I), p̃_IinG] 6×6, and velocity 3×3.
  Mat6 poseCovariance() const { return state_.imuPoseCovariance(); }
  Eigen::Matrix3d velocityCovariance() const { return state_.velocityCovariance(); }
  const MsckfState& state() const { return state_; }
  const OnlineCalibration& onlineCalibration() const { return calib_; }
  const CameraCalibration& cameraCalibrationStates() const { return camera_calib_; }
  const SlamLandmarks& landmarks() const { return slam_; }
  const FeatureMap& features() const { return features_; }
  const EstimatorStats& stats() const { return stats_; }
  // Cascade coupling (pipeline/attitude_coupling.hpp): replaces the IMU orientation mean by stage
  // 1's, so the next propagation integrates velocity and position with it. The covariance is left
  // as it is: stage 2 takes no credit for the accelerometer information that moved the mean (no
  // double counting when stage 2's covariance is written back into stage 1). Refused for a
  // non-finite or non-unit quaternion, or before initialize.
  Status overrideOrientation(const QuatJpl& q_GtoI);

  // Online calibration (MsckfConfig::calib). A frame stamped t (IMU clock, prior time shift
  // applied) is processed at imuTimeOf(t) = t + the estimated correction: feed the IMU samples up
  // to that time before the frame.
  TimeNs imuTimeOf(TimeNs frame_t_ns) const;
  // The current estimate with its standard deviations; the prior (config) before initialize.
  CalibEstimate calibration() const;
  // The cameras' intrinsics and stereo extrinsic (intrinsics modes): corrections and σ.
  CameraCalibEstimate cameraCalibration() const;

  const MsckfConfig& config() const { return config_; }
  const RigModel& rig() const { return rig_; }
  const Status& configStatus() const { return config_status_; }

 private:
  // Triangulates `track` over all its observations, builds its projected system over
  // `use_clones` and gates it; appends to `accepted` when it passes.
  void useTrack(FeatureTrack* track, const std::vector<CloneId>& use_clones,
                std::vector<ProjectedFeature>* accepted);
  // Triangulates `track` over all its observations (the last estimate as the guess); on success
  // stores the point in track->p_FinG.
  bool triangulate(FeatureTrack* track) const;
  // The χ² gate at dof = rows (always true with gating off).
  bool passesGate(const ProjectedFeature& f);
  Status propagateTo(const ImuSample& u0, const ImuSample& u1);
  Status initializeCalibration();
  Status attachCameraCalibration();  // the cameras' intrinsics and stereo (intrinsics modes)
  Status augmentCurrentClone(CloneId id);
  void checkTimeShiftBound();
  void keepForRateFit(const ImuSample& sample);  // the gyro window of the time column's rate
  // SLAM landmarks (msckf_estimator_slam.cpp). A due live track becomes a landmark when there is
  // room and it passes the gate: its MSCKF rows join `accepted`; true when promoted.
  bool promoteToLandmark(FeatureTrack* track, CloneId current,
                         std::vector<ProjectedFeature>* accepted);
  FeatureJacobianOptions jacobianOptions() const;
  // The stereo extrinsic the measurements use: the estimate with a stereo state, else the rig's.
  Eigen::Isometry3d currentT_C0toC1() const;

  MsckfConfig config_;
  RigModel rig_;
  Status config_status_;
  double feature_sigma_;  // config_.feature_sigma_px in normalized units
  ImuPropagator propagator_;
  ImuNoiseMeter noise_meter_;
  FeatureNoiseMeter feature_noise_;
  MsckfState state_;
  OnlineCalibration calib_;
  CameraCalibration camera_calib_;
  // The measurement model's view of camera_calib_, refreshed by jacobianOptions().
  mutable MeasurementCalib measurement_calib_;
  FeatureMap features_;
  std::unique_ptr<ClonePolicy> policy_;
  SlamLandmarks slam_;
  Chi2Table chi2_;
  EstimatorStats stats_;
  bool have_last_sample_ = false;
  ImuSample last_sample_;
  std::deque<ImuSample> recent_imu_;  // with a time-shift state: the rate fit's window
  CloneId next_clone_id_ = 1;
  std::string calib_note_;  // why a calibration state was dropped
};

}  // namespace dsvio::estimator
