#include "estimator/noise/imu_noise_meter.hpp"

#include <algorithm>
#include <cmath>

namespace dsvio::estimator {
namespace {

// Neighbouring intervals differing by more than this are a gap (the triple is skipped).
constexpr double kMaxSpacingMismatch = 0.1;

}  // namespace

ImuNoiseMeter::ImuNoiseMeter(const ImuNoiseMeterConfig& config) : config_(config) {}

void ImuNoiseMeter::add(const ImuSample& sample) {
  if (!sample.w_radps.allFinite() || !sample.a_mps2.allFinite()) return;
  if (have_ > 0 && sample.t_ns <= prev1_.t_ns) return;
  if (have_ == 2) {
    const double h0 = nsToSec(prev1_.t_ns - prev2_.t_ns);
    const double h1 = nsToSec(sample.t_ns - prev1_.t_ns);
    if (std::abs(h1 - h0) <= kMaxSpacingMismatch * std::min(h0, h1)) {
      const double h = 0.5 * (h0 + h1);
      const Eigen::Vector3d dw = sample.w_radps - 2.0 * prev1_.w_radps + prev2_.w_radps;
      const Eigen::Vector3d da = sample.a_mps2 - 2.0 * prev1_.a_mps2 + prev2_.a_mps2;
      const Term term{prev1_.t_ns, h / 6.0 * dw.cwiseAbs2(), h / 6.0 * da.cwiseAbs2()};
      terms_.push_back(term);
      sum_gyro_ += term.gyro;
      sum_accel_ += term.accel;
    }
  }
  prev2_ = prev1_;
  prev1_ = sample;
  have_ = std::min(have_ + 1, 2);
  const TimeNs oldest_kept = sample.t_ns - secToNs(config_.window_s);
  bool dropped = false;
  while (!terms_.empty() && terms_.front().t_ns < oldest_kept) {
    sum_gyro_ -= terms_.front().gyro;
    sum_accel_ -= terms_.front().accel;
    terms_.pop_front();
    dropped = true;
  }
  // Running sums accumulate rounding; refresh them once per window's worth of samples.
  if (dropped && ++since_recompute_ >= static_cast<int>(terms_.size())) recomputeSums();
}

void ImuNoiseMeter::recomputeSums() {
  sum_gyro_.setZero();
  sum_accel_.setZero();
  for (const Term& t : terms_) {
    sum_gyro_ += t.gyro;
    sum_accel_ += t.accel;
  }
  since_recompute_ = 0;
}

double ImuNoiseMeter::spanS() const {
  return terms_.size() < 2 ? 0.0 : nsToSec(terms_.back().t_ns - terms_.front().t_ns);
}

bool ImuNoiseMeter::measuredPerAxis(Eigen::Vector3d* gyro_density,
                                    Eigen::Vector3d* accel_density) const {
  if (terms_.empty() || spanS() < config_.min_span_s) return false;
  const double n = static_cast<double>(terms_.size());
  *gyro_density = (sum_gyro_.cwiseMax(0.0) / n).cwiseSqrt();
  *accel_density = (sum_accel_.cwiseMax(0.0) / n).cwiseSqrt();
  return true;
}

bool ImuNoiseMeter::measured(double* gyro_density, double* accel_density) const {
  Eigen::Vector3d g, a;
  if (!measuredPerAxis(&g, &a)) return false;
  *gyro_density = std::sqrt(g.squaredNorm() / 3.0);
  *accel_density = std::sqrt(a.squaredNorm() / 3.0);
  return true;
}

ImuNoise ImuNoiseMeter::effective(const ImuNoise& datasheet) const {
  ImuNoise out = datasheet;
  double gyro = 0.0, accel = 0.0;
  if (!config_.enabled || !measured(&gyro, &accel)) return out;
  out.gyro_noise_density = std::max(datasheet.gyro_noise_density, gyro);
  out.accel_noise_density = std::max(datasheet.accel_noise_density, accel);
  return out;
}

void ImuNoiseMeter::effectivePerAxis(const ImuNoise& datasheet, Eigen::Vector3d* gyro_density,
                                     Eigen::Vector3d* accel_density) const {
  Eigen::Vector3d g, a;
  const bool have = config_.enabled && measuredPerAxis(&g, &a);
  const Eigen::Vector3d g_floor = Eigen::Vector3d::Constant(datasheet.gyro_noise_density);
  const Eigen::Vector3d a_floor = Eigen::Vector3d::Constant(datasheet.accel_noise_density);
  *gyro_density = have ? g.cwiseMax(g_floor) : g_floor;
  *accel_density = have ? a.cwiseMax(a_floor) : a_floor;
}

}  // namespace dsvio::estimator
