#include "sim/truth_error.hpp"

#include <algorithm>
#include <cmath>

#include "core/rotation.hpp"
#include "sim/calibration_error.hpp"
#include "sim/texture.hpp"

namespace dsvio::sim {
namespace {

constexpr double kTwoPi = 6.283185307179586;

double unit(std::uint64_t seed, int axis, int term, std::uint64_t tag) {
  return static_cast<double>(hashCell(seed, axis, term, tag) >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace

TruthError::TruthError(const TruthErrorConfig& c)
    : active_(c.position_rms_m > 0.0 || c.rotation_rms_rad > 0.0),
      t0_ns_(c.t0_ns),
      reference_speed_mps_(c.reference_speed_mps),
      reference_rate_radps_(c.reference_rate_radps) {
  const double log_lo = std::log(c.min_frequency_hz), log_hi = std::log(c.max_frequency_hz);
  auto draw = [&](Axis& axis, double rms, int a, std::uint64_t tag) {
    double power = 0.0;
    for (int k = 0; k < kTerms; ++k) {
      axis.omega_radps[k] = kTwoPi * std::exp(log_lo + (log_hi - log_lo) * unit(c.seed, a, k, tag));
      axis.phase[k] = kTwoPi * unit(c.seed, a, k, tag + 1);
      // Amplitudes in [0.5, 1.5) so no single term dominates; then scaled to the RMS.
      axis.amplitude[k] = 0.5 + unit(c.seed, a, k, tag + 2);
      power += 0.5 * axis.amplitude[k] * axis.amplitude[k];
    }
    const double scale = power > 0.0 ? rms / std::sqrt(power) : 0.0;
    for (double& amp : axis.amplitude) amp *= scale;
  };
  for (int a = 0; a < 3; ++a) {
    draw(position_[a], c.position_rms_m, a, 0x7E11);
    draw(rotation_[a], c.rotation_rms_rad, a, 0x7E21);
  }
}

double TruthError::eval(const Axis& axis, double t_s) {
  double v = 0.0;
  for (int k = 0; k < kTerms; ++k) {
    v += axis.amplitude[k] * std::sin(axis.omega_radps[k] * t_s + axis.phase[k]);
  }
  return v;
}

Eigen::Vector3d TruthError::positionError(TimeNs t_ns) const {
  const double t_s = nsToSec(t_ns - t0_ns_);
  return {eval(position_[0], t_s), eval(position_[1], t_s), eval(position_[2], t_s)};
}

Eigen::Vector3d TruthError::rotationError(TimeNs t_ns) const {
  const double t_s = nsToSec(t_ns - t0_ns_);
  return {eval(rotation_[0], t_s), eval(rotation_[1], t_s), eval(rotation_[2], t_s)};
}

Pose TruthError::apply(TimeNs t_ns, const KinematicState& truth) const {
  if (!active_) return truth.pose;
  const auto scale = [](double motion, double reference) {
    return reference > 0.0 ? std::min(1.0, motion / reference) : 1.0;
  };
  const double s_p = scale(truth.v_IinG.norm(), reference_speed_mps_);
  const double s_r = scale(truth.w_IinI.norm(), reference_rate_radps_);
  Pose p;
  p.p_IinG = truth.pose.p_IinG + s_p * positionError(t_ns);
  p.q_ItoG =
      (truth.pose.q_ItoG * Eigen::Quaterniond(expSO3(s_r * rotationError(t_ns)))).normalized();
  return p;
}

Status parseTruthError(const std::string& text, double* deg, double* mm) {
  return parseDegMm(text, "--truth-error", "0.05,1", deg, mm);
}

}  // namespace dsvio::sim
