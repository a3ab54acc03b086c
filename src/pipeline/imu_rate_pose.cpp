#include "pipeline/imu_rate_pose.hpp"

#include <algorithm>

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
  // The input at the copy's time, linear between the last sample and this one (held before).
  ImuSample u0 = sample;
  u0.t_ns = x_.t_ns;
  if (sample.t_ns > last_.t_ns && last_.t_ns <= x_.t_ns) {
    const double s =
        std::max(0.0, nsToSec(x_.t_ns - last_.t_ns) / nsToSec(sample.t_ns - last_.t_ns));
    u0.w_radps = (1.0 - s) * last_.w_radps + s * sample.w_radps;
    u0.a_mps2 = (1.0 - s) * last_.a_mps2 + s * sample.a_mps2;
  }
  x_ = estimator::propagateMean(x_, u0, sample, g_G_);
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
