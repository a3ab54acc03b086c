#include "pipeline/imu_rate_pose.hpp"

#include "core/rotation.hpp"
#include "estimator/filter/propagator.hpp"

namespace dsvio::pipeline {

ImuRatePredictor::ImuRatePredictor(double gravity_mps2) : g_G_(0.0, 0.0, -gravity_mps2) {}

void ImuRatePredictor::restart(const estimator::ImuState& x, const ImuSample& last) {
  x_ = x;
  last_ = last;
  active_ = true;
}

void ImuRatePredictor::stop() { active_ = false; }

bool ImuRatePredictor::advance(const ImuSample& sample) {
  if (!active_) return false;
  if (sample.t_ns <= x_.t_ns) return sample.t_ns == x_.t_ns;
  // The input at the copy's time, as the estimator takes it (last_ is at or before that time).
  x_ = estimator::propagateMean(x_, estimator::imuInputAt(last_, sample, x_.t_ns), sample, g_G_);
  last_ = sample;
  return true;
}

ImuRatePose ImuRatePredictor::pose() const {
  ImuRatePose p;
  p.t_ns = x_.t_ns;
  p.pose.q_ItoG = jplToHamilton(x_.q_GtoI);
  p.pose.p_IinG = x_.p_IinG;
  p.v_IinG = x_.v_IinG;
  p.w_IinI = last_.w_radps - x_.b_g;
  return p;
}

}  // namespace dsvio::pipeline
