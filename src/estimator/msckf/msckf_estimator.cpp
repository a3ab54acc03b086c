#include "estimator/msckf/msckf_estimator.hpp"

#include <cmath>
#include <set>
#include <string>

#include "core/log.hpp"
#include "estimator/filter/update_budget.hpp"

namespace dsvio::estimator {
namespace {

constexpr const char* kWhere = "estimator";

std::string timeText(TimeNs t_ns) { return formatNsAsSeconds(t_ns) + " s"; }

bool finiteSample(const ImuSample& s) { return s.w_radps.allFinite() && s.a_mps2.allFinite(); }

Status checked(const MsckfConfig& config, const RigModel& rig) {
  DSVIO_RETURN_IF_ERROR(config.validate());
  return rig.validate();
}

}  // namespace

MsckfEstimator::MsckfEstimator(const MsckfConfig& config, const RigModel& rig)
    : config_(config),
      rig_(rig),
      config_status_(checked(config, rig)),
      feature_sigma_(rig.normalized(config.feature_sigma_px)),
      propagator_(rig.imu_noise, config.gravity_mps2),
      noise_meter_(config.noise_from_data),
      feature_noise_(config.feature_noise_from_data, feature_sigma_),
      policy_(makeClonePolicy(config.clone_policy, config.smsckf, config.keyframe, rig.focal_px)),
      slam_(config.slam_features),
      chi2_(config.chi2_probability) {}

Status MsckfEstimator::initialize(TimeNs t_ns, const QuatJpl& q_GtoI, const Eigen::Vector3d& b_g,
                                  const Eigen::Vector3d& v_IinG, const Eigen::Vector3d& b_a,
                                  const Eigen::Vector3d& p_IinG, const Mat15& P0) {
  DSVIO_RETURN_IF_ERROR(config_status_);
  ImuState x;
  x.t_ns = t_ns;
  x.q_GtoI = q_GtoI;
  x.b_g = b_g;
  x.v_IinG = v_IinG;
  x.b_a = b_a;
  x.p_IinG = p_IinG;
  DSVIO_RETURN_IF_ERROR(state_.initialize(x, P0));
  calib_.detach();
  camera_calib_.detach();
  slam_.clear();
  DSVIO_RETURN_IF_ERROR(initializeCalibration());
  features_.clear();
  have_last_sample_ = false;
  recent_imu_.clear();
  policy_ = makeClonePolicy(config_.clone_policy, config_.smsckf, config_.keyframe, rig_.focal_px);
  stats_.frames_without_update = 0;
  return Status::ok();
}

void MsckfEstimator::reset() {
  state_.clear();
  calib_.detach();
  camera_calib_.detach();
  features_.clear();
  slam_.clear();
  have_last_sample_ = false;
  recent_imu_.clear();
}

Pose MsckfEstimator::pose() const {
  Pose p;
  p.q_ItoG = jplToHamilton(state_.imu().q_GtoI);
  p.p_IinG = state_.imu().p_IinG;
  return p;
}

Status MsckfEstimator::applyUpdate(const VariableList& vars, const Eigen::MatrixXd& H,
                                   const Eigen::VectorXd& r, const Eigen::MatrixXd& R) {
  return state_.ekfUpdate(vars, H, r, R);
}

Status MsckfEstimator::overrideOrientation(const QuatJpl& q_GtoI) {
  if (!initialized()) return makeError(kWhere, "overrideOrientation before initialize()");
  if (!q_GtoI.allFinite() || std::abs(q_GtoI.norm() - 1.0) > 1e-6) {
    return makeError(kWhere, "overrideOrientation: non-finite or non-unit quaternion");
  }
  ImuState x = state_.imu();
  x.q_GtoI = q_GtoI;
  // A propagation step with Φ = I and Q = 0: the mean (and the OC-EKF null point) moves, P stays.
  state_.propagate(x, Mat15::Identity(), Mat15::Zero());
  return Status::ok();
}

Status MsckfEstimator::propagateTo(const ImuSample& u0, const ImuSample& u1) {
  PropagationResult res = propagator_.propagate(state_.imu(), u0, u1);
  if (!res.state.q_GtoI.allFinite() || !res.state.v_IinG.allFinite() ||
      !res.state.p_IinG.allFinite() || !res.Phi.allFinite()) {
    return makeError(kWhere, "propagation to " + timeText(u1.t_ns) + " gave a non-finite state");
  }
  if (config_.observability_constraint) {
    applyObservabilityConstraint(state_.imuNull(), res.state, nsToSec(u1.t_ns - u0.t_ns),
                                 propagator_.gravity(), &res.Phi);
  }
  state_.propagate(res.state, res.Phi, res.Q);
  return Status::ok();
}

void MsckfEstimator::observeImu(const ImuSample& sample) {
  if (!config_.noise_from_data.enabled) return;
  noise_meter_.add(sample);
  if (config_.noise_from_data.per_axis) {
    Eigen::Vector3d gyro, accel;
    noise_meter_.effectivePerAxis(rig_.imu_noise, &gyro, &accel);
    propagator_.setAxisDensities(gyro, accel);
  } else {
    propagator_.setNoise(noise_meter_.effective(rig_.imu_noise));
  }
}

Status MsckfEstimator::propagate(const ImuSample& sample) {
  if (!initialized()) return makeError(kWhere, "IMU sample before initialize()");
  if (!finiteSample(sample)) {
    ++stats_.imu_rejected;
    return makeError(kWhere, "IMU sample at " + timeText(sample.t_ns) + " is not finite: skipped");
  }
  const TimeNs t_state = state_.imu().t_ns;
  if ((have_last_sample_ && sample.t_ns <= last_sample_.t_ns) || sample.t_ns < t_state) {
    ++stats_.imu_rejected;
    return makeError(kWhere, "IMU sample at " + timeText(sample.t_ns) +
                                 " is not after the previous one: skipped");
  }
  if (sample.t_ns == t_state) {  // e.g. the sample the filter was initialized at
    last_sample_ = sample;
    have_last_sample_ = true;
    keepForRateFit(sample);
    ++stats_.imu_samples;
    return Status::ok();
  }
  if (nsToSec(sample.t_ns - t_state) > config_.max_imu_gap_s) {
    ++stats_.imu_gaps;
    logger()->warn("estimator: IMU gap of {:.3f} s before {}", nsToSec(sample.t_ns - t_state),
                   timeText(sample.t_ns));
  }
  const ImuSample u0 = have_last_sample_ ? imuInputAt(last_sample_, sample, t_state)
                                         : imuInputAt(sample, sample, t_state);
  DSVIO_RETURN_IF_ERROR(propagateTo(u0, sample));
  last_sample_ = sample;
  have_last_sample_ = true;
  keepForRateFit(sample);
  ++stats_.imu_samples;
  return Status::ok();
}

Status MsckfEstimator::processFrame(const FeatureMeasurements& frame) {
  if (!initialized()) {
    ++stats_.frames_rejected;
    return makeError(kWhere, "frame at " + timeText(frame.t_ns) + " before initialize()");
  }
  const TimeNs t_state = state_.imu().t_ns;
  const TimeNs t_frame = imuTimeOf(frame.t_ns);  // = frame.t_ns without a time-shift state
  if (t_frame < t_state) {
    ++stats_.frames_rejected;
    return makeError(kWhere, "frame at " + timeText(t_frame) + " is older than the state (" +
                                 timeText(t_state) + "): skipped");
  }
  if (t_frame > t_state) {
    if (!have_last_sample_ || nsToSec(t_frame - t_state) > config_.max_frame_extrapolation_s) {
      ++stats_.frames_rejected;
      return makeError(kWhere, "frame at " + timeText(frame.t_ns) +
                                   " has no IMU data up to it (state at " + timeText(t_state) +
                                   "): skipped");
    }
    ImuSample u0 = last_sample_, u1 = last_sample_;  // hold the last sample up to the frame
    u0.t_ns = t_state;
    u1.t_ns = t_frame;
    DSVIO_RETURN_IF_ERROR(propagateTo(u0, u1));
  }

  const CloneId clone_id = next_clone_id_++;
  DSVIO_RETURN_IF_ERROR(augmentCurrentClone(clone_id));
  const FrameAddResult added = features_.addFrame(clone_id, frame);
  stats_.observations_rejected += added.rejected;
  ++stats_.frames;
  const CloneWindowView view{state_.clones(), features_, added.tracking_rate, config_.max_clones};
  policy_->onFrameAdded(view);
  slam_.takeObservations(clone_id, &features_);

  std::vector<ProjectedFeature> accepted;
  const std::uint64_t gated_before = stats_.features_rejected_gating;
  // (a) Tracks that ended, (b) live tracks spanning max_track_length frames (their observations
  // are consumed): within the frame's row budget, oldest first; the rest wait (update_budget.hpp).
  const DueTracks due =
      dueTracks(features_, clone_id, config_.min_track_length, config_.max_track_length);
  for (FeatureId id : due.too_short) {
    if (!features_.find(id)->observations.empty()) ++stats_.features_too_short;
    features_.erase(id);
  }
  const BudgetSplit ended = splitByBudget(due.ended, 0, config_.max_update_rows);
  const BudgetSplit live = splitByBudget(due.live, ended.rows, config_.max_update_rows);
  for (const BudgetSplit* split : {&ended, &live}) {
    for (FeatureId id : split->use) {
      FeatureTrack* t = features_.find(id);
      if (split == &live && promoteToLandmark(t, clone_id, &accepted)) continue;
      std::vector<CloneId> all;
      for (const auto& [cid, o] : t->observations) all.push_back(cid);
      useTrack(t, all, &accepted);
      if (split == &ended) {
        features_.erase(id);
      } else {
        t->observations.clear();
      }
    }
  }
  stats_.features_deferred += ended.wait.size() + live.wait.size();
  // (c) The clones leaving the window: use their observations (two or more per track).
  std::vector<CloneId> remove;
  if (static_cast<int>(state_.clones().size()) > config_.max_clones) {
    remove = policy_->selectClonesToRemove(view);
    const std::set<CloneId> rm(remove.begin(), remove.end());
    std::vector<FeatureId> waited_out;  // ended tracks that waited: used whole, never in part
    for (const auto& [id, track] : features_.tracks()) {
      std::vector<CloneId> involved, all;
      for (const auto& [cid, o] : track.observations) {
        if (rm.count(cid) != 0) involved.push_back(cid);
        all.push_back(cid);
      }
      if (!involved.empty() && track.observations.count(clone_id) == 0) {
        useTrack(features_.find(id), all, &accepted);
        waited_out.push_back(id);
      } else if (!involved.empty() && promoteToLandmark(features_.find(id), clone_id, &accepted)) {
        // A live track that outlived the window's oldest clones: a landmark now.
      } else if (involved.size() >= 2) {
        useTrack(features_.find(id), involved, &accepted);
      }
    }
    for (FeatureId id : waited_out) features_.erase(id);
  }

  stats_.last_features_used = static_cast<int>(accepted.size());
  stats_.last_rejected_gating = static_cast<int>(stats_.features_rejected_gating - gated_before);
  stats_.last_tracking_rate = added.tracking_rate;
  stats_.last_update_rows = 0;
  Status update_status = Status::ok();
  if (!accepted.empty()) {
    const StackedMeasurement m = stackAndCompress(accepted);
    VariableList vars = state_.cloneVariables(m.clones);
    vars.insert(vars.end(), m.calib_vars.begin(), m.calib_vars.end());
    update_status = state_.ekfUpdate(vars, m.H, m.r, feature_noise_.sigma2());
    if (update_status.isOk()) {
      ++stats_.updates;
      stats_.features_used += accepted.size();
      stats_.last_update_rows = static_cast<int>(m.r.size());
      stats_.frames_without_update = 0;
    } else {
      ++stats_.updates_failed;
      logger()->warn("estimator: update at {} failed: {}", timeText(frame.t_ns),
                     update_status.message());
    }
  }
  if (accepted.empty() || !update_status.isOk()) ++stats_.frames_without_update;

  const Status slam_status = slam_.finishFrame(
      &state_, clone_id, jacobianOptions(), feature_noise_.sigma2(), config_.chi2_gating, &chi2_);
  if (!slam_status.isOk()) {
    logger()->warn("estimator: landmarks at {}: {}", timeText(frame.t_ns), slam_status.message());
  }
  stats_.slam = slam_.stats();
  feature_noise_.endFrame();  // the next frame's updates weigh with what this one showed
  stats_.feature_sigma = feature_noise_.sigma();
  checkTimeShiftBound();
  for (CloneId id : remove) {
    DSVIO_RETURN_IF_ERROR(state_.removeClone(id));
    features_.eraseClone(id);
    ++stats_.clones_removed;
  }
  stats_.clones = static_cast<int>(state_.clones().size());
  stats_.tracks = static_cast<int>(features_.size());
  return update_status;
}

bool MsckfEstimator::triangulate(FeatureTrack* track) const {
  std::vector<TrackObservation> obs;
  obs.reserve(track->observations.size());
  for (const auto& [cid, o] : track->observations) {
    const CloneState* c = state_.findClone(cid);
    if (c == nullptr) continue;
    obs.push_back({c->q_GtoC0, c->p_C0inG, o.ray0, o.ray1, o.has_ray1});
  }
  const Eigen::Vector3d* guess = track->p_FinG ? &*track->p_FinG : nullptr;
  const TriangulationResult tri =
      triangulateTrack(obs, currentT_C0toC1(), config_.triangulation, rig_.focal_px, guess);
  if (!tri.ok()) return false;
  track->p_FinG = tri.p_FinG;
  return true;
}

bool MsckfEstimator::passesGate(const ProjectedFeature& f) {
  const bool measure = config_.feature_noise_from_data.enabled;
  const int rows = static_cast<int>(f.r.size());
  if (!config_.chi2_gating) {
    if (measure) feature_noise_.addFeature(f.r.squaredNorm(), rows);
    return true;
  }
  const Eigen::MatrixXd HPHt =
      innovationCovarianceWithoutNoise(state_, f.clones, f.calib_vars, f.unprojected);
  const double quantile = chi2_.quantile(rows);
  // The meter's sample passes a gate at the configured σ, not at its own estimate: gated by its
  // own estimate, it keeps only the residuals that agree with it and shrinks (feature_noise_meter).
  if (measure) {
    const double configured2 = feature_sigma_ * feature_sigma_;
    if (mahalanobisDistance(HPHt, f.r, configured2) <= quantile) {
      feature_noise_.addFeature(f.r.squaredNorm(), rows);
    }
  }
  return mahalanobisDistance(HPHt, f.r, feature_noise_.sigma2()) <= quantile;
}

void MsckfEstimator::useTrack(FeatureTrack* track, const std::vector<CloneId>& use_clones,
                              std::vector<ProjectedFeature>* accepted) {
  ProjectedFeature pf;
  if (!triangulate(track) ||
      !projectFeature(state_, *track, use_clones, *track->p_FinG, jacobianOptions(), &pf)) {
    ++stats_.features_rejected_triangulation;
    return;
  }
  if (!passesGate(pf)) {
    ++stats_.features_rejected_gating;
    return;
  }
  accepted->push_back(std::move(pf));
}

FeatureJacobianOptions MsckfEstimator::jacobianOptions() const {
  FeatureJacobianOptions opt;
  opt.T_C0toC1 = rig_.T_C0toC1;
  opt.observability_constraint = config_.observability_constraint;
  opt.g_G = propagator_.gravity();
  if (camera_calib_.estimatesAny()) {
    MeasurementCalib& c = measurement_calib_;
    c.vars = camera_calib_.variables();
    c.dim0 = camera_calib_.cam0() != nullptr ? camera_calib_.cam0()->dim() : 0;
    c.dim1 = camera_calib_.cam1() != nullptr ? camera_calib_.cam1()->dim() : 0;
    if (c.dim0 > 0) {
      c.dk0 = camera_calib_.cam0()->dk;
      c.dk1 = camera_calib_.cam1()->dk;
      if (!c.cam0) c.cam0.emplace(*rig_.cam0);
      if (!c.cam1) c.cam1.emplace(*rig_.cam1);
    }
    c.stereo = camera_calib_.stereo() != nullptr;
    c.T_C0toC1 = currentT_C0toC1();
    opt.T_C0toC1 = c.T_C0toC1;
    opt.calib = &c;
  }
  return opt;
}

Eigen::Isometry3d MsckfEstimator::currentT_C0toC1() const {
  return camera_calib_.stereo() != nullptr ? camera_calib_.stereo()->T_C0toC1() : rig_.T_C0toC1;
}

}  // namespace dsvio::estimator
