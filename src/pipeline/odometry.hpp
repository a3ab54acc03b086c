// The odometry pipeline: push IMU samples and stereo frames as they come (any interleaving);
// it buffers them and processes in time order: every IMU sample up to a frame's time, then the
// frame through the frontend (StereoTracker) and the estimator (MsckfEstimator); one
// OdometryOutput per processed frame. Single-threaded and deterministic.
//
// Time: IMU samples are on the IMU clock; frames on the camera clock, moved onto the IMU clock with
// the calibration's timeshift (t_imu = t_cam + timeshift_cam_imu). A frame is held until an IMU
// sample at or after its time has arrived (or finish() is called).
//
// Initialization (OdometryConfig::init): `static` waits for an IMU-detected still period
// (estimator::StaticInitializer) that the images confirm (VisualStillness: an IMU cannot tell
// rest from constant velocity); `dynamic` starts from 1 s of stereo frames against IMU
// preintegration at any motion, rest, a hand's jitter, a hover and turning in place included
// (estimator::DynamicInitializer); `auto` takes static when the IMU and the images agree the rig is
// still, else dynamic, whichever is ready first (so it starts within 1 s of data in every kind of
// start); `groundtruth` takes the state from the ground truth given to create() at the first frame
// inside its span. Until then frames are tracked (so features exist at the start) but give outputs
// with initialized = false.
//
// DS-VIO stage 1 (OdometryConfig::attitude, AttitudeCoupling) sees every IMU sample and frame
// once the filter is initialized.
//
// Outages: a frame without a visual update (black, featureless or missing images) still gets the
// IMU-propagated pose, its covariance growing; when images return, new tracks give updates again.
// Such frames are `inertial` (pipeline/frame_modes.hpp; the stats list the spans). The published
// pose (outputs and IMU-rate poses) glides onto the filter's after an outage instead of jumping
// with its first corrections (OdometryConfig::output, pipeline/output_continuity.hpp).
//
// Health (estimator::checkHealth after every frame: non-finite state, covariance not positive
// semidefinite, position std above health.max_position_std_m; the lack of updates only when
// health.max_frames_without_update > 0, off by default): a failing filter is reset and
// re-initialized the same way as at the start, anchored at the last pose that passed the check:
// position and yaw continue from it, the rest is the initializer's, so the outputs stay one
// trajectory in one frame (pipeline/reset_anchor.hpp); resets and their hand-over covariance are
// in the stats. Outputs never hold a non-finite pose: a frame without a valid state has
// initialized = false.
//
// Bad input, documented behaviour (never a crash):
//   - IMU sample not finite, or not after the previous one (out of order, duplicate): refused with
//     an error, counted, the sample is dropped.
//   - Frame not after the previous frame, or with empty/mismatched images: refused, counted.
//   - Frame with no IMU sample within estimator.max_frame_extrapolation_s before it (before the
//     first IMU sample, or inside an IMU gap): skipped, counted (frames_without_imu). The gap
//     itself is bridged by the estimator (counted in its imu_gaps).
//   - Frame arriving after IMU beyond its time was consumed (later than buffer.max_imu_buffer_s):
//     skipped, counted (frames_late).
//   - Frontend or estimator errors on a frame: logged, counted (frames_failed), state unchanged.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera/rig_calibration.hpp"
#include "core/feature_measurements.hpp"
#include "core/stage_timer.hpp"
#include "core/status.hpp"
#include "core/types.hpp"
#include "estimator/init/dynamic_initializer.hpp"
#include "estimator/init/static_initializer.hpp"
#include "estimator/msckf/msckf_estimator.hpp"
#include "frontend/stereo_tracker.hpp"
#include "pipeline/attitude_coupling.hpp"
#include "pipeline/frame_modes.hpp"
#include "pipeline/imu_rate_pose.hpp"
#include "pipeline/odometry_config.hpp"
#include "pipeline/output_continuity.hpp"
#include "pipeline/reset_anchor.hpp"
#include "pipeline/visual_stillness.hpp"

namespace dsvio::pipeline {

// A processed frame's images and the frontend's measurements, for drawing the tracks.
struct TrackedFrame {
  StereoImages images;
  FeatureMeasurements measurements;
};

struct OdometryOutput {
  TimeNs t_ns = 0;                       // frame time on the IMU clock
  bool initialized = false;              // false: no valid state (pose fields are not meaningful)
  FrameMode mode = FrameMode::kNoState;  // visual update, IMU only, or no state
  InitMode init = InitMode::kStatic;     // how the current state was initialized (never kAuto)
  Pose pose;                             // q_ItoG (Hamilton), p_IinG
  Eigen::Vector3d v_IinG = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Zero();  // [δθ, p]
  double frontend_ms = 0.0;      // StereoTracker::track (wall time; diagnostics only)
  double estimator_ms = 0.0;     // propagation since the last frame + frame update + health check
  double frontend_cpu_ms = 0.0;  // the same two as this thread's CPU time (core/stage_timer.hpp)
  double estimator_cpu_ms = 0.0;
  int features_tracked = 0;  // frontend output
  int features_used = 0;     // in this frame's estimator update
  // With online calibration (estimator.online_calib): the estimate after this frame.
  std::optional<estimator::CalibEstimate> calib;
  // With enableTrackedFrames(true): the frame as tracked; else null.
  std::shared_ptr<const TrackedFrame> tracked;
};

// Where the filter restarted after a reset (pipeline/reset_anchor.hpp).
struct ResetHandover {
  TimeNs t_ns = 0;         // the re-initialized state's time
  TimeNs anchor_t_ns = 0;  // the trusted pose it continues from
  bool anchored = false;   // false: no trusted pose (or ground truth), the initializer's frame
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Zero();  // [δθ, p]
};

struct ResetEvent {
  TimeNs t_ns = 0;
  std::string reason;
  std::optional<ResetHandover> handover;  // once re-initialized
};

struct OdometryStats {
  std::uint64_t imu_pushed = 0;
  std::uint64_t imu_rejected_non_finite = 0;
  std::uint64_t imu_rejected_out_of_order = 0;
  std::uint64_t frames_pushed = 0;
  std::uint64_t frames_refused = 0;  // pushFrame errors
  std::uint64_t frames_tracked = 0;  // through the frontend
  std::uint64_t frames_output = 0;   // with a valid state
  std::uint64_t frames_without_imu = 0;
  std::uint64_t frames_late = 0;
  std::uint64_t frames_failed = 0;
  std::uint64_t initializations = 0;
  std::uint64_t resets = 0;
  std::optional<TimeNs> initialized_at_ns;    // first initialization (IMU clock)
  std::optional<InitMode> first_init_method;  // how it was done (auto: static or dynamic)
  std::optional<TimeNs> first_frame_ns;       // first frame pushed (IMU clock)
  std::vector<ResetEvent> reset_events;       // the first 100
  FrameModeLog modes;                         // frames per mode, inertial-only spans
  std::string last_init_message;              // why static initialization is still waiting, etc.
  // Output continuity after outages (pipeline/output_continuity.hpp): frames whose published pose
  // is offset from the filter's, and the largest position offset [m].
  std::uint64_t frames_smoothed = 0;
  double max_smoothing_offset_m = 0.0;
};

class Odometry {
 public:
  // `ground_truth` (time-sorted) is required for InitMode::kGroundTruth and unused otherwise.
  static Expected<Odometry> create(const StereoRigCalibration& rig, const OdometryConfig& config,
                                   std::vector<GroundTruthState> ground_truth = {});

  Status pushImu(const ImuSample& sample);
  Status pushFrame(StereoImages images);  // camera clock
  // End of input: processes the frames still held, with the IMU there is.
  void finish();

  // Outputs produced since the last call, in time order.
  std::vector<OdometryOutput> takeOutputs();

  // Poses at IMU rate (pipeline/imu_rate_pose.hpp): with this on, each pushed IMU sample gives
  // the pose at its time while the filter has a state, predicted from the last processed frame.
  // Off by default (no cost).
  void enableImuRatePoses(bool on);
  std::vector<ImuRatePose> takeImuRatePoses();
  // Outputs keep the frame's images and measurements (OdometryOutput::tracked). Off by default.
  void enableTrackedFrames(bool on) { keep_tracked_ = on; }

  bool initialized() const { return estimator_.initialized(); }
  const OdometryStats& stats() const { return stats_; }
  const estimator::EstimatorStats& estimatorStats() const { return estimator_.stats(); }
  // The online calibration's current estimate (the prior when off or not initialized).
  estimator::CalibEstimate calibration() const { return estimator_.calibration(); }
  const OdometryConfig& config() const { return config_; }
  size_t pendingFrames() const { return frames_.size(); }
  size_t pendingImu() const { return imu_.size(); }

 private:
  struct PendingFrame {
    TimeNs t_imu_ns = 0;
    StereoImages images;
  };

  Odometry(const StereoRigCalibration& rig, const OdometryConfig& config,
           frontend::StereoTracker tracker, std::vector<GroundTruthState> ground_truth);
  void drain(bool flush);
  void consumeImu(const ImuSample& sample);
  void processFrame(PendingFrame frame);
  bool tryInitialize(TimeNs t_ns);
  Pose priorPoseAt(TimeNs t_ns) const;  // the filter's mean propagated to t_ns, no update
  // One initialization method each: on success the estimator is initialized and *t_state is the
  // state's time; on failure stats_.last_init_message says why.
  Status initializeStatic(TimeNs t_ns, TimeNs* t_state);
  Status initializeDynamic(TimeNs t_ns, TimeNs* t_state);
  Status initializeFromGroundTruth(TimeNs t_ns, TimeNs* t_state);
  bool usesStaticInit() const;
  bool usesDynamicInit() const;
  void checkHealthAndReset(TimeNs t_ns);
  void resetFilter(TimeNs t_ns, const std::string& reason);
  // estimator_.initialize with an initializer's state, anchored at anchor_ when there is one.
  Status startFilter(FilterStart fresh, bool may_anchor);

  StereoRigCalibration rig_;
  OdometryConfig config_;
  frontend::StereoTracker tracker_;
  estimator::MsckfEstimator estimator_;
  estimator::StaticInitializer static_init_;
  VisualStillness visual_still_;
  estimator::DynamicInitializer dynamic_init_;
  AttitudeCoupling attitude_;
  std::vector<GroundTruthState> ground_truth_;
  InitMode current_init_ = InitMode::kStatic;  // the method that gave the current state
  std::optional<TrustedPose> trusted_;         // the last frame that passed the health check
  std::optional<TrustedPose> anchor_;          // after a reset: where the next start continues
  std::uint64_t health_checks_ = 0;
  std::uint64_t updates_failed_seen_ = 0;  // the estimator's count at the last health check

  std::deque<ImuSample> imu_;  // pushed, not yet consumed
  std::deque<PendingFrame> frames_;
  std::optional<TimeNs> newest_imu_ns_;
  std::optional<TimeNs> newest_frame_ns_;  // IMU clock
  std::optional<ImuSample> last_consumed_;
  std::vector<ImuSample> tracker_imu_;  // consumed since the last frame, for the gyro prediction
  StageTime pending_estimator_;         // propagation time since the last frame
  std::vector<OdometryOutput> outputs_;
  bool imu_rate_on_ = false;
  bool keep_tracked_ = false;
  ImuRatePredictor predictor_;
  OutputContinuity continuity_;
  std::vector<ImuRatePose> imu_rate_poses_;
  OdometryStats stats_;
};

}  // namespace dsvio::pipeline
