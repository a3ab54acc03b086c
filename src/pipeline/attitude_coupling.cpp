#include "pipeline/attitude_coupling.hpp"

#include "core/log.hpp"
#include "core/rotation.hpp"

namespace dsvio::pipeline {
namespace {

constexpr double kDefaultImuRateHz = 200.0;

}  // namespace

std::string toString(AttitudeMode mode) {
  switch (mode) {
    case AttitudeMode::kOff:
      return "off";
    case AttitudeMode::kCascade:
      return "cascade";
    case AttitudeMode::kJoint:
      return "joint";
  }
  return "off";
}

Expected<AttitudeMode> parseAttitudeMode(std::string_view name) {
  for (AttitudeMode m : {AttitudeMode::kOff, AttitudeMode::kCascade, AttitudeMode::kJoint}) {
    if (name == toString(m)) return m;
  }
  return makeError("attitude",
                   "unknown attitude coupling '" + std::string(name) + "' (off, cascade, joint)");
}

AttitudeCoupling::AttitudeCoupling(const AttitudeCouplingConfig& config, const ImuNoise& imu_noise,
                                   double gravity_mps2)
    : config_(config), imu_noise_(imu_noise), gravity_mps2_(gravity_mps2) {}

void AttitudeCoupling::onInitialized(const estimator::MsckfEstimator& estimator) {
  samples_ = 0;
  last_sample_.reset();
  joint_window_.reset();
  stage1_.reset();
  if (config_.mode != AttitudeMode::kCascade) return;
  estimator::AttitudeFilterConfig c;
  c.imu_noise = imu_noise_;
  c.gravity_mps2 = gravity_mps2_;
  c.gravity = config_.gravity;
  estimator::AttitudeFilter f(c);
  const estimator::Mat6 P =
      estimator.state().marginalCovariance({estimator.state().imuVariable()}).topLeftCorner<6, 6>();
  const Status st =
      f.initialize(estimator.timeNs(), estimator.imuState().q_GtoI, estimator.imuState().b_g, P);
  if (!st) {
    ++stats_.failures;
    logger()->warn("attitude coupling: stage 1 not started: {}", st.message());
    return;
  }
  stage1_ = std::move(f);
}

void AttitudeCoupling::afterImu(estimator::MsckfEstimator& estimator, const ImuSample& sample) {
  switch (config_.mode) {
    case AttitudeMode::kOff:
      return;
    case AttitudeMode::kCascade:
      cascadeImu(estimator, sample);
      return;
    case AttitudeMode::kJoint:
      jointImu(estimator, sample);
      return;
  }
}

void AttitudeCoupling::cascadeImu(estimator::MsckfEstimator& estimator, const ImuSample& sample) {
  if (!stage1_) return;
  if (config_.gravity.window_s > 0 && config_.cascade_consistent) {
    cascadeImuConsistent(estimator, sample);
    return;
  }
  if (config_.gravity.window_s > 0) stage1_->setAccelBias(estimator.imuState().b_a);
  const std::uint64_t gated_before = stage1_->stats().gated;
  const Expected<bool> updated = stage1_->processImu(sample);
  if (!updated) {
    ++stats_.failures;
    logger()->debug("attitude coupling: {}", updated.message());
    return;
  }
  if (*updated) ++stats_.gravity_updates;
  stats_.gravity_gated += stage1_->stats().gated - gated_before;
  // Stage 1's attitude drives stage 2's next propagation step (mean only; see the header).
  const Status st = estimator.overrideOrientation(stage1_->qGtoI());
  if (!st) {
    ++stats_.failures;
    logger()->debug("attitude coupling: {}", st.message());
  }
}

void AttitudeCoupling::cascadeImuConsistent(estimator::MsckfEstimator& estimator,
                                            const ImuSample& sample) {
  stage1_->setAccelBias(estimator.imuState().b_a);
  const auto m = stage1_->propagateAndMeasure(sample);
  if (!m) {
    ++stats_.failures;
    logger()->debug("attitude coupling: {}", m.message());
    return;
  }
  // Stage 1's attitude drives stage 2's next propagation step.
  Status st = estimator.overrideOrientation(stage1_->qGtoI());
  if (st && *m) {
    // Stage 1's update, performed on stage 2's joint covariance: the same conditioning of the
    // attitude (stage 1's prior is stage 2's marginal since the last hand-over), with stage 2's
    // cross-covariances kept; stage 1 continues from the result.
    st = estimator::applyWindowedGravityUpdate(estimator, **m);
    if (st) st = estimator::writeBackFromStage2(estimator, &*stage1_);
    if (st) ++stats_.gravity_updates;
  }
  if (!st) {
    ++stats_.failures;
    logger()->debug("attitude coupling: {}", st.message());
  }
}

void AttitudeCoupling::jointImu(estimator::MsckfEstimator& estimator, const ImuSample& sample) {
  const double rate_hz = last_sample_ && sample.t_ns > last_sample_->t_ns
                             ? 1.0 / nsToSec(sample.t_ns - last_sample_->t_ns)
                             : kDefaultImuRateHz;
  last_sample_ = sample;
  if (config_.gravity.window_s > 0) {
    if (!joint_window_) {
      joint_window_.emplace(config_.gravity, imu_noise_.accel_noise_density, gravity_mps2_);
    }
    const std::uint64_t gated_before = joint_window_->gated();
    const auto m =
        joint_window_->add(sample, jplToRot(estimator.imuState().q_GtoI), estimator.imuState().b_a);
    stats_.gravity_gated += joint_window_->gated() - gated_before;
    if (!m) return;
    const Status st = estimator::applyWindowedGravityUpdate(estimator, *m);
    if (st) {
      ++stats_.gravity_updates;
    } else {
      ++stats_.failures;
      logger()->debug("attitude coupling: {}", st.message());
    }
    return;
  }
  if (samples_++ % static_cast<std::uint64_t>(config_.gravity.every_n_samples) != 0) return;
  const Expected<bool> applied = estimator::applyJointGravityUpdate(
      estimator, sample, estimator::sensorVarianceFor(imu_noise_, rate_hz), config_.gravity);
  if (!applied) {
    ++stats_.failures;
    logger()->debug("attitude coupling: {}", applied.message());
  } else if (*applied) {
    ++stats_.gravity_updates;
  } else {
    ++stats_.gravity_gated;
  }
}

void AttitudeCoupling::afterFrame(estimator::MsckfEstimator& estimator) {
  if (config_.mode != AttitudeMode::kCascade || !stage1_ || !estimator.initialized()) return;
  const Status st = estimator::writeBackFromStage2(estimator, &*stage1_);
  if (st) {
    ++stats_.write_backs;
  } else {
    ++stats_.failures;
    logger()->debug("attitude coupling: {}", st.message());
  }
}

void AttitudeCoupling::onReset() {
  stage1_.reset();
  joint_window_.reset();
  last_sample_.reset();
  samples_ = 0;
}

}  // namespace dsvio::pipeline
