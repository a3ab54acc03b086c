#include "pipeline/odometry.hpp"

#include <algorithm>
#include <utility>

#include "core/log.hpp"
#include "core/rotation.hpp"
#include "estimator/filter/health.hpp"
#include "estimator/filter/propagator.hpp"
#include "pipeline/groundtruth_init.hpp"

namespace dsvio::pipeline {
namespace {

constexpr const char* kWhere = "odometry";
constexpr size_t kMaxResetEvents = 100;
constexpr size_t kMaxTrackerImu = 4096;  // gyro samples kept between frames (20 s at 200 Hz)

std::string sec(TimeNs t_ns) { return formatNsAsSeconds(t_ns) + " s"; }

estimator::DynamicInitRig dynamicInitRig(const estimator::RigModel& m, double gravity_mps2) {
  estimator::DynamicInitRig r;
  r.T_C0toI = m.T_C0toI;
  r.T_C0toC1 = m.T_C0toC1;
  r.imu_noise = m.imu_noise;
  r.gravity_mps2 = gravity_mps2;
  r.focal_px = m.focal_px;
  return r;
}

}  // namespace

Expected<Odometry> Odometry::create(const StereoRigCalibration& rig, const OdometryConfig& config,
                                    std::vector<GroundTruthState> ground_truth) {
  auto tracker = frontend::StereoTracker::create(rig, config.tracker);
  if (!tracker) return tracker.error();
  DSVIO_RETURN_IF_ERROR(config.msckf.validate());
  DSVIO_RETURN_IF_ERROR(rigModelFor(rig, config).validate());
  DSVIO_RETURN_IF_ERROR(config.attitude.gravity.validate());
  if (!(config.buffer.max_imu_buffer_s > 0) || config.buffer.max_pending_frames < 1) {
    return makeError(kWhere, "buffer.max_imu_buffer_s and max_pending_frames must be positive");
  }
  if (config.init == InitMode::kGroundTruth && ground_truth.size() < 2) {
    return makeError(kWhere, "initialization from ground truth needs ground truth (none given)");
  }
  return Odometry(rig, config, std::move(*tracker), std::move(ground_truth));
}

Odometry::Odometry(const StereoRigCalibration& rig, const OdometryConfig& config,
                   frontend::StereoTracker tracker, std::vector<GroundTruthState> ground_truth)
    : rig_(rig),
      config_(config),
      tracker_(std::move(tracker)),
      estimator_(config.msckf, rigModelFor(rig, config)),
      static_init_(config.static_init, config.msckf.gravity_mps2),
      visual_still_(config.static_init_images, meanFocalPx(rig)),
      dynamic_init_(config.dynamic_init,
                    dynamicInitRig(estimator_.rig(), config.msckf.gravity_mps2)),
      attitude_(config.attitude, estimator_.rig().imu_noise, config.msckf.gravity_mps2),
      ground_truth_(std::move(ground_truth)),
      predictor_(config.msckf.gravity_mps2),
      continuity_(config.output) {}

bool Odometry::usesStaticInit() const {
  return config_.init == InitMode::kStatic || config_.init == InitMode::kAuto;
}

bool Odometry::usesDynamicInit() const {
  return config_.init == InitMode::kDynamic || config_.init == InitMode::kAuto;
}

Status Odometry::pushImu(const ImuSample& sample) {
  if (!sample.w_radps.allFinite() || !sample.a_mps2.allFinite()) {
    ++stats_.imu_rejected_non_finite;
    return makeError(kWhere, "IMU sample at " + sec(sample.t_ns) + " is not finite: skipped");
  }
  if (newest_imu_ns_ && sample.t_ns <= *newest_imu_ns_) {
    ++stats_.imu_rejected_out_of_order;
    return makeError(kWhere, "IMU sample at " + sec(sample.t_ns) + " is not after the previous (" +
                                 sec(*newest_imu_ns_) + "): skipped");
  }
  ++stats_.imu_pushed;
  imu_.push_back(sample);
  newest_imu_ns_ = sample.t_ns;
  drain(false);
  if (imu_rate_on_ && predictor_.active()) {
    // Through the samples since the last frame not yet in the copy (normally this one alone).
    for (const ImuSample& s : imu_) (void)predictor_.advance(s);
    if (predictor_.timeNs() == sample.t_ns) {
      ImuRatePose p = predictor_.pose();
      p.pose = continuity_.published(p.pose);
      p.v_IinG = continuity_.publishedVelocity(p.v_IinG);
      imu_rate_poses_.push_back(p);
    }
  }
  return Status::ok();
}

void Odometry::enableImuRatePoses(bool on) {
  imu_rate_on_ = on;
  if (!on) predictor_.stop();
}

std::vector<ImuRatePose> Odometry::takeImuRatePoses() {
  std::vector<ImuRatePose> out;
  out.swap(imu_rate_poses_);
  return out;
}

Status Odometry::pushFrame(StereoImages images) {
  const auto& c = rig_.cam0;
  const auto sizeOk = [&](const ImageU8& im) {
    return !im.empty() && im.width == c.width && im.height == c.height &&
           im.pixels.size() == static_cast<size_t>(im.width) * static_cast<size_t>(im.height);
  };
  // An empty right image is cam1 absent: the frame is tracked on cam0 alone.
  if (!sizeOk(images.left) || (!images.right.empty() && !sizeOk(images.right))) {
    ++stats_.frames_refused;
    return makeError(kWhere, "frame at " + sec(images.t_ns) + ": images missing or not " +
                                 std::to_string(c.width) + "x" + std::to_string(c.height));
  }
  const TimeNs t_imu = images.t_ns + rig_.timeshift_cam_imu_ns;
  if (newest_frame_ns_ && t_imu <= *newest_frame_ns_) {
    ++stats_.frames_refused;
    return makeError(kWhere,
                     "frame at " + sec(images.t_ns) + " is not after the previous frame: skipped");
  }
  newest_frame_ns_ = t_imu;
  ++stats_.frames_pushed;
  if (!stats_.first_frame_ns) stats_.first_frame_ns = t_imu;
  frames_.push_back({t_imu, std::move(images)});
  drain(false);
  return Status::ok();
}

void Odometry::finish() { drain(true); }

std::vector<OdometryOutput> Odometry::takeOutputs() {
  std::vector<OdometryOutput> out;
  out.swap(outputs_);
  return out;
}

void Odometry::drain(bool flush) {
  while (!frames_.empty()) {
    // (The estimated time-shift correction moves the frame on the IMU clock; 0 when off.)
    const bool covered =
        newest_imu_ns_ && *newest_imu_ns_ >= estimator_.imuTimeOf(frames_.front().t_imu_ns);
    const bool too_many = static_cast<int>(frames_.size()) > config_.buffer.max_pending_frames;
    if (!flush && !covered && !too_many) break;
    PendingFrame f = std::move(frames_.front());
    frames_.pop_front();
    processFrame(std::move(f));
  }
  // Without a frame waiting, IMU older than the buffer span is consumed (bounded memory); a frame
  // older than that would arrive too late anyway.
  if (frames_.empty() && newest_imu_ns_) {
    const TimeNs keep_from = *newest_imu_ns_ - secToNs(config_.buffer.max_imu_buffer_s);
    while (!imu_.empty() && imu_.front().t_ns < keep_from) {
      consumeImu(imu_.front());
      imu_.pop_front();
    }
  }
}

void Odometry::consumeImu(const ImuSample& sample) {
  const StageTimer timer;
  estimator_.observeImu(sample);
  if (estimator_.initialized()) {
    const Status st = estimator_.propagate(sample);
    if (st) {
      attitude_.afterImu(estimator_, sample);
    } else {
      logger()->debug("{}", st.message());
    }
  } else {
    if (usesStaticInit()) {
      const Status st = static_init_.addImu(sample);
      if (!st) logger()->debug("{}", st.message());
    }
    if (usesDynamicInit()) {
      const Status st = dynamic_init_.addImu(sample);
      if (!st) logger()->debug("{}", st.message());
    }
  }
  pending_estimator_ += timer.elapsed();
  if (imu_rate_on_) (void)predictor_.advance(sample);  // IMU consumed without a frame
  if (tracker_imu_.size() >= kMaxTrackerImu) {
    tracker_imu_.erase(tracker_imu_.begin(), tracker_imu_.begin() + kMaxTrackerImu / 2);
  }
  tracker_imu_.push_back(sample);
  last_consumed_ = sample;
}

void Odometry::processFrame(PendingFrame frame) {
  const TimeNs t = estimator_.imuTimeOf(frame.t_imu_ns);
  while (!imu_.empty() && imu_.front().t_ns <= t) {
    consumeImu(imu_.front());
    imu_.pop_front();
  }
  if (last_consumed_ && last_consumed_->t_ns > t) {
    ++stats_.frames_late;
    logger()->warn("odometry: frame at {} arrived after the IMU beyond it was used: skipped",
                   sec(t));
    return;
  }
  const TimeNs max_extrapolation = secToNs(config_.msckf.max_frame_extrapolation_s);
  if (!last_consumed_ || t - last_consumed_->t_ns > max_extrapolation) {
    ++stats_.frames_without_imu;
    logger()->warn("odometry: frame at {} has no IMU sample shortly before it: skipped", sec(t));
    return;
  }

  // The tracker integrates the gyro between frames: give it the sample after the frame too.
  std::vector<ImuSample> gyro = std::move(tracker_imu_);
  tracker_imu_.clear();
  if (!imu_.empty()) gyro.push_back(imu_.front());
  const StageTimer frontend_timer;
  auto measurements = tracker_.track(frame.images, gyro);
  OdometryOutput out;
  out.t_ns = t;
  const StageTime frontend = frontend_timer.elapsed();
  out.frontend_ms = frontend.wall_ms;
  out.frontend_cpu_ms = frontend.cpu_ms;
  if (!measurements) {
    ++stats_.frames_failed;
    logger()->warn("odometry: frontend: {}", measurements.message());
    return;
  }
  ++stats_.frames_tracked;
  out.features_tracked = static_cast<int>(measurements->features.size());

  if (!estimator_.initialized()) {
    if (usesStaticInit()) visual_still_.addFrame(*measurements);
    if (usesDynamicInit()) dynamic_init_.addFrame(*measurements);
  }
  const StageTimer estimator_timer;
  // The filter's pose at the frame before its update, for a continuous output after an outage.
  std::optional<Pose> prior;
  if (continuity_.enabled() && estimator_.initialized()) prior = priorPoseAt(t);
  bool frame_ok = estimator_.initialized() || tryInitialize(t);
  if (frame_ok) {
    const Status st = estimator_.processFrame(*measurements);
    if (!st) {
      ++stats_.frames_failed;
      logger()->warn("odometry: {}", st.message());
      frame_ok = false;
    } else {
      attitude_.afterFrame(estimator_);
    }
    checkHealthAndReset(t);
  }
  pending_estimator_ += estimator_timer.elapsed();
  out.estimator_ms = pending_estimator_.wall_ms;
  out.estimator_cpu_ms = pending_estimator_.cpu_ms;
  pending_estimator_ = StageTime{};
  out.initialized = frame_ok && estimator_.initialized();
  if (out.initialized) {
    out.init = current_init_;
    out.pose = estimator_.pose();
    out.v_IinG = estimator_.imuState().v_IinG;
    out.pose_covariance = estimator_.poseCovariance();
    out.features_used = estimator_.stats().last_features_used;
    if (config_.msckf.calib.mode != estimator::OnlineCalib::kNone) {
      out.calib = estimator_.calibration();
    }
    // checkHealth has passed, so this holds; kept as the last guard against a NaN pose.
    out.initialized = out.pose.p_IinG.allFinite() && out.pose.q_ItoG.coeffs().allFinite();
  }
  const bool updated = estimator_.stats().frames_without_update == 0;
  if (out.initialized && prior) {
    continuity_.onFrame(t, *prior, out.pose, updated);
    out.pose = continuity_.published(out.pose);
    out.v_IinG = continuity_.publishedVelocity(out.v_IinG);
    if (continuity_.active()) {
      ++stats_.frames_smoothed;
      stats_.max_smoothing_offset_m =
          std::max(stats_.max_smoothing_offset_m, continuity_.offsetM());
    }
  }
  if (imu_rate_on_) {
    if (out.initialized && last_consumed_) {
      predictor_.restart(estimator_.imuState(), *last_consumed_);
    } else {
      predictor_.stop();
    }
  }
  if (out.initialized) {
    ++stats_.frames_output;
    const bool mono = tracker_.lastStats().right_image != frontend::RightImageState::kUsable;
    out.mode = !updated ? FrameMode::kInertial : mono ? FrameMode::kMono : FrameMode::kVisual;
  }
  stats_.modes.add(t, out.mode);
  logger()->debug(
      "odometry: frame {}: frontend {:.2f} ms, estimator {:.2f} ms, features {} used {}{}", sec(t),
      out.frontend_ms, out.estimator_ms, out.features_tracked, out.features_used,
      out.initialized ? "" : " (no state)");
  if (keep_tracked_) {
    out.tracked = std::make_shared<const TrackedFrame>(
        TrackedFrame{std::move(frame.images), std::move(*measurements)});
  }
  outputs_.push_back(out);
}

Pose Odometry::priorPoseAt(TimeNs t_ns) const {
  estimator::ImuState x = estimator_.imuState();
  if (last_consumed_ && t_ns > x.t_ns) {
    // As the estimator: the last sample held up to the frame.
    ImuSample u0 = *last_consumed_, u1 = *last_consumed_;
    u0.t_ns = x.t_ns;
    u1.t_ns = t_ns;
    x = estimator::propagateMean(x, u0, u1, Eigen::Vector3d(0.0, 0.0, -config_.msckf.gravity_mps2));
  }
  return Pose{jplToHamilton(x.q_GtoI), x.p_IinG};
}

bool Odometry::tryInitialize(TimeNs t_ns) {
  TimeNs t_state = t_ns;
  Status st;
  InitMode used = config_.init;
  switch (config_.init) {
    case InitMode::kStatic:
      st = initializeStatic(t_ns, &t_state);
      break;
    case InitMode::kDynamic:
      st = initializeDynamic(t_ns, &t_state);
      break;
    case InitMode::kAuto: {
      // A still period wins (it also gives the biases cleanly); otherwise start in motion.
      st = initializeStatic(t_ns, &t_state);
      used = InitMode::kStatic;
      if (!st) {
        const std::string why_not_static = stats_.last_init_message;
        st = initializeDynamic(t_ns, &t_state);
        used = InitMode::kDynamic;
        if (!st) {
          stats_.last_init_message =
              "static: " + why_not_static + "; dynamic: " + stats_.last_init_message;
        }
      }
      break;
    }
    case InitMode::kGroundTruth:
      st = initializeFromGroundTruth(t_ns, &t_state);
      break;
  }
  if (!st) return false;
  // The sample the state starts at gives the estimator its interpolation start.
  if (last_consumed_ && last_consumed_->t_ns == t_state) {
    (void)estimator_.propagate(*last_consumed_);
  }
  static_init_.clear();
  visual_still_.clear();
  dynamic_init_.clear();
  attitude_.onInitialized(estimator_);
  current_init_ = used;
  ++stats_.initializations;
  if (!stats_.initialized_at_ns) {
    stats_.initialized_at_ns = t_ns;
    stats_.first_init_method = used;
  }
  logger()->info("odometry: initialized at {} ({})", sec(t_ns), stats_.last_init_message);
  return true;
}

// Records a failure of estimator_.initialize (a bad suggested state) and passes it on.
Status Odometry::initializeStatic(TimeNs t_ns, TimeNs* t_state) {
  const auto r = static_init_.tryInitialize();
  if (!r) {
    stats_.last_init_message = r.message();
    return r.error();
  }
  const StillnessVerdict images =
      visual_still_.judge(r->t_ns - secToNs(config_.static_init.window_s), std::max(t_ns, r->t_ns));
  if (!images.still) {
    stats_.last_init_message = fmt::format("the IMU looks still ({:.2f} s) but the images move: {}",
                                           r->still_s, images.message());
    return makeError(kWhere, stats_.last_init_message);
  }
  *t_state = r->t_ns;
  const Status st =
      startFilter({r->t_ns, r->q_GtoI, r->b_g, r->v_IinG, r->b_a, r->p_IinG, r->P0}, true);
  stats_.last_init_message =
      st ? fmt::format("static: {:.2f} s still, {}", r->still_s, images.message()) : st.message();
  if (!st) logger()->warn("odometry: initialization failed: {}", st.message());
  return st;
}

Status Odometry::initializeDynamic(TimeNs t_ns, TimeNs* t_state) {
  (void)t_ns;
  const auto r = dynamic_init_.tryInitialize();
  if (!r) {
    stats_.last_init_message = r.message();
    return r.error();
  }
  *t_state = r->t_ns;
  const Status st =
      startFilter({r->t_ns, r->q_GtoI, r->b_g, r->v_IinG, r->b_a, r->p_IinG, r->P0}, true);
  stats_.last_init_message = st ? "dynamic: " + r->summary : st.message();
  if (!st) logger()->warn("odometry: initialization failed: {}", st.message());
  return st;
}

Status Odometry::initializeFromGroundTruth(TimeNs t_ns, TimeNs* t_state) {
  const auto x = groundTruthInitialState(ground_truth_, t_ns, config_.groundtruth_init);
  if (!x) {
    stats_.last_init_message = x.message();
    return x.error();
  }
  *t_state = t_ns;
  // The ground truth's frame is the trajectory's already.
  const Status st = startFilter(static_cast<const FilterStart&>(*x), false);
  stats_.last_init_message =
      st ? std::string("groundtruth: pose") +
               (x->velocity_from_positions ? ", velocity from positions" : ", velocity") +
               (x->biases_known ? ", biases" : ", biases zero (not in the ground truth)")
         : st.message();
  if (!st) logger()->warn("odometry: initialization failed: {}", st.message());
  return st;
}

void Odometry::checkHealthAndReset(TimeNs t_ns) {
  if (!estimator_.initialized()) return;
  // The full semidefiniteness test every few frames and after a failed update (HealthConfig).
  ++health_checks_;
  const auto every =
      static_cast<std::uint64_t>(std::max(1, config_.health.definiteness_every_frames));
  const std::uint64_t updates_failed = estimator_.stats().updates_failed;
  const bool test_definiteness =
      updates_failed != updates_failed_seen_ || health_checks_ % every == 0;
  updates_failed_seen_ = updates_failed;
  const estimator::HealthReport report =
      estimator::checkHealth(estimator_.state(), config_.health,
                             estimator_.stats().frames_without_update, test_definiteness);
  if (!report.healthy()) {
    resetFilter(t_ns, report.message);
    return;
  }
  const estimator::ImuState& x = estimator_.imuState();
  trusted_ = TrustedPose{x.t_ns, x.q_GtoI, x.p_IinG, estimator_.poseCovariance()};
}

Status Odometry::startFilter(FilterStart fresh, bool may_anchor) {
  const bool anchored = may_anchor && anchor_.has_value();
  if (anchored) fresh = anchorAtTrustedPose(fresh, *anchor_);
  DSVIO_RETURN_IF_ERROR(estimator_.initialize(fresh.t_ns, fresh.q_GtoI, fresh.b_g, fresh.v_IinG,
                                              fresh.b_a, fresh.p_IinG, fresh.P0));
  if (!stats_.reset_events.empty() && !stats_.reset_events.back().handover) {
    ResetHandover h;
    h.t_ns = fresh.t_ns;
    h.anchored = anchored;
    if (anchored) h.anchor_t_ns = anchor_->t_ns;
    h.pose_covariance = estimator_.poseCovariance();
    stats_.reset_events.back().handover = h;
  }
  if (anchored) {
    logger()->info("odometry: re-initialized at {} in the trajectory's frame, from the pose at {}",
                   sec(fresh.t_ns), sec(anchor_->t_ns));
  }
  anchor_.reset();
  return Status::ok();
}

void Odometry::resetFilter(TimeNs t_ns, const std::string& reason) {
  estimator_.reset();
  if (trusted_) anchor_ = trusted_;  // else (failed at its first frame) the older anchor, if any
  trusted_.reset();
  static_init_.clear();
  visual_still_.clear();
  dynamic_init_.clear();
  attitude_.onReset();
  ++stats_.resets;
  if (stats_.reset_events.size() < kMaxResetEvents)
    stats_.reset_events.push_back({t_ns, reason, std::nullopt});
  logger()->warn("odometry: reset at {}: {}; re-initializing ({})", sec(t_ns), reason,
                 toString(config_.init));
}

}  // namespace dsvio::pipeline
