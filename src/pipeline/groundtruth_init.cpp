#include "pipeline/groundtruth_init.hpp"

#include <algorithm>

#include "core/pose_interpolation.hpp"
#include "core/rotation.hpp"

namespace dsvio::pipeline {
namespace {

constexpr const char* kWhere = "ground truth";

std::optional<Eigen::Vector3d> lerpOptional(const std::optional<Eigen::Vector3d>& a,
                                            const std::optional<Eigen::Vector3d>& b, double s) {
  if (!a || !b) return std::nullopt;
  return ((1.0 - s) * *a + s * *b).eval();
}

Eigen::Vector3d positionAt(const std::vector<GroundTruthState>& gt, TimeNs t_ns) {
  const TimeNs t = std::clamp(t_ns, gt.front().t_ns, gt.back().t_ns);
  return interpolateGroundTruth(gt, t)->pose.p_IinG;
}

}  // namespace

Expected<GroundTruthState> interpolateGroundTruth(const std::vector<GroundTruthState>& gt,
                                                  TimeNs t_ns) {
  if (gt.size() < 2) return makeError(kWhere, "needs at least two rows to interpolate");
  if (t_ns < gt.front().t_ns || t_ns > gt.back().t_ns) {
    return makeError(kWhere, "time " + formatNsAsSeconds(t_ns) + " s is outside its span " +
                                 formatNsAsSeconds(gt.front().t_ns) + " .. " +
                                 formatNsAsSeconds(gt.back().t_ns) + " s");
  }
  // First row at or after t; its predecessor brackets t from below.
  auto hi = std::lower_bound(gt.begin(), gt.end(), t_ns,
                             [](const GroundTruthState& g, TimeNs t) { return g.t_ns < t; });
  if (hi->t_ns == t_ns) return *hi;
  const GroundTruthState& a = *(hi - 1);
  const GroundTruthState& b = *hi;
  const double s = interpolationFraction(a.t_ns, b.t_ns, t_ns);
  GroundTruthState out;
  out.t_ns = t_ns;
  out.pose = interpolatePose(a.pose, b.pose, s);
  out.v_IinG = lerpOptional(a.v_IinG, b.v_IinG, s);
  out.b_g = lerpOptional(a.b_g, b.b_g, s);
  out.b_a = lerpOptional(a.b_a, b.b_a, s);
  return out;
}

Expected<InitialState> groundTruthInitialState(const std::vector<GroundTruthState>& gt, TimeNs t_ns,
                                               const GroundTruthInitConfig& config) {
  auto g = interpolateGroundTruth(gt, t_ns);
  if (!g) return g.error();
  InitialState x;
  x.t_ns = t_ns;
  x.q_GtoI = hamiltonToJpl(g->pose.q_ItoG.normalized());
  x.p_IinG = g->pose.p_IinG;
  if (g->v_IinG) {
    x.v_IinG = *g->v_IinG;
  } else {
    const TimeNs h = secToNs(config.velocity_half_window_s);
    const TimeNs t0 = std::max(gt.front().t_ns, t_ns - h);
    const TimeNs t1 = std::min(gt.back().t_ns, t_ns + h);
    if (t1 <= t0) return makeError(kWhere, "too short to differentiate positions");
    x.v_IinG = (positionAt(gt, t1) - positionAt(gt, t0)) / nsToSec(t1 - t0);
    x.velocity_from_positions = true;
  }
  x.biases_known = g->b_g.has_value() && g->b_a.has_value();
  if (x.biases_known) {
    x.b_g = *g->b_g;
    x.b_a = *g->b_a;
  }
  if (!x.q_GtoI.allFinite() || !x.p_IinG.allFinite() || !x.v_IinG.allFinite() ||
      !x.b_g.allFinite() || !x.b_a.allFinite()) {
    return makeError(kWhere, "non-finite state at " + formatNsAsSeconds(t_ns) + " s");
  }
  const double sbg =
      x.biases_known ? config.sigma_gyro_bias_radps : config.sigma_unknown_gyro_bias_radps;
  const double sba =
      x.biases_known ? config.sigma_accel_bias_mps2 : config.sigma_unknown_accel_bias_mps2;
  estimator::Vec15 sigma;
  sigma << Eigen::Vector3d::Constant(config.sigma_theta_rad), Eigen::Vector3d::Constant(sbg),
      Eigen::Vector3d::Constant(config.sigma_velocity_mps), Eigen::Vector3d::Constant(sba),
      Eigen::Vector3d::Constant(config.sigma_position_m);
  x.P0 = sigma.cwiseAbs2().asDiagonal();
  return x;
}

}  // namespace dsvio::pipeline
