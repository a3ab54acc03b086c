#include "sim/trajectory.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/rotation.hpp"
#include "sim/trajectory_fit.hpp"

namespace dsvio::sim {
namespace {

constexpr const char* kWhere = "Trajectory::fit";
constexpr int kMinSegments = 4;

Status checkPoses(const std::vector<StampedPose>& poses) {
  for (size_t k = 0; k < poses.size(); ++k) {
    const Pose& p = poses[k].pose;
    const std::string which =
        "pose " + std::to_string(k) + " (t = " + formatNsAsSeconds(poses[k].t_ns) + " s)";
    if (!p.p_IinG.allFinite() || !p.q_ItoG.coeffs().allFinite()) {
      return makeError(kWhere, which + " has a non-finite position or orientation");
    }
    if (std::abs(p.q_ItoG.norm() - 1.0) > 1e-2) {
      return makeError(kWhere, which + " has a quaternion of norm " +
                                   std::to_string(p.q_ItoG.norm()) + ", expected 1");
    }
    if (k > 0 && poses[k].t_ns <= poses[k - 1].t_ns) {
      return makeError(kWhere, which + " is not after the previous pose (t = " +
                                   formatNsAsSeconds(poses[k - 1].t_ns) + " s)");
    }
  }
  return Status::ok();
}

// Log(Ra^T Rb), exactly zero for identical controls so that a held stretch has ω = 0 exactly.
Eigen::Vector3d relativeLog(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) {
  if (Ra == Rb) return Eigen::Vector3d::Zero();
  return logSO3(Ra.transpose() * Rb);
}

}  // namespace

Expected<Trajectory> Trajectory::fit(const std::vector<StampedPose>& poses, double knot_spacing_s) {
  if (!std::isfinite(knot_spacing_s) || knot_spacing_s < 1e-3) {
    return makeError(kWhere, "knot spacing " + std::to_string(knot_spacing_s) +
                                 " s is not a finite value of at least 1 ms");
  }
  if (poses.size() < 2) {
    return makeError(kWhere, "needs at least " + std::to_string(kMinSegments + 3) +
                                 " poses spanning " + std::to_string(kMinSegments) +
                                 " knot spacings, got " + std::to_string(poses.size()));
  }
  DSVIO_RETURN_IF_ERROR(checkPoses(poses));

  const TimeNs span_ns = poses.back().t_ns - poses.front().t_ns;
  const double span_s = nsToSec(span_ns);
  const long segments = std::lround(span_s / knot_spacing_s);
  if (segments < kMinSegments) {
    return makeError(kWhere, "the poses span " + std::to_string(span_s) + " s, shorter than " +
                                 std::to_string(kMinSegments) + " knot spacings of " +
                                 std::to_string(knot_spacing_s) + " s");
  }
  if (segments > 50'000'000) {
    return makeError(kWhere, "span / knot spacing gives too many spline segments");
  }
  detail::SplineLayout layout;
  layout.t0_ns = poses.front().t_ns;
  layout.num_segments = static_cast<int>(segments);
  layout.dt_ns = span_ns / segments;  // end = t0 + M·dt stays inside the input's span
  if (poses.size() < static_cast<size_t>(layout.numControls())) {
    return makeError(kWhere, "needs at least as many poses as spline controls (" +
                                 std::to_string(layout.numControls()) + " for knots " +
                                 std::to_string(knot_spacing_s) + " s apart), got " +
                                 std::to_string(poses.size()) + "; use a larger knot spacing");
  }

  const detail::HeldControls held = detail::findHeldControls(layout, poses);
  Trajectory traj;
  traj.t0_ns_ = layout.t0_ns;
  traj.dt_ns_ = layout.dt_ns;
  traj.p_ctrl_IinG_ = detail::fitPositions(layout, poses, held);
  traj.R_ctrl_ItoG_ = detail::fitRotations(layout, poses, held);
  traj.d_ctrl_.resize(traj.R_ctrl_ItoG_.size() - 1);
  for (size_t j = 0; j + 1 < traj.R_ctrl_ItoG_.size(); ++j) {
    traj.d_ctrl_[j] = relativeLog(traj.R_ctrl_ItoG_[j], traj.R_ctrl_ItoG_[j + 1]);
  }
  for (size_t j = 0; j < traj.p_ctrl_IinG_.size(); ++j) {
    if (!traj.p_ctrl_IinG_[j].allFinite() || !traj.R_ctrl_ItoG_[j].allFinite()) {
      return makeError(kWhere, "the spline fit is degenerate (non-finite control point " +
                                   std::to_string(j) + ")");
    }
  }
  return traj;
}

TimeNs Trajectory::startNs() const { return t0_ns_; }

TimeNs Trajectory::endNs() const { return t0_ns_ + static_cast<TimeNs>(numSegments()) * dt_ns_; }

KinematicState Trajectory::evaluate(TimeNs t_ns) const {
  detail::SplineLayout layout{t0_ns_, dt_ns_, numSegments()};
  int s = 0;
  double u = 0.0;
  layout.locate(t_ns, &s, &u);
  const detail::CubicBasis B = detail::cubicBasis(u);
  const double dt = layout.dtSec();

  KinematicState out;
  out.t_ns = std::clamp(t_ns, startNs(), endNs());
  // Position in difference form: identical controls give v = a = 0 exactly.
  Eigen::Vector3d p = p_ctrl_IinG_[s];
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
  // Rotation: R = R_s Π Exp(cb_j d_j); body rate ω_j = A_j^T ω_{j-1} + dcb_j d_j.
  Eigen::Matrix3d R = R_ctrl_ItoG_[s];
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  for (int j = 1; j < 4; ++j) {
    const Eigen::Vector3d dp = p_ctrl_IinG_[s + j] - p_ctrl_IinG_[s + j - 1];
    p += B.cb[j] * dp;
    v += B.dcb[j] * dp;
    a += B.ddcb[j] * dp;
    const Eigen::Vector3d& d = d_ctrl_[s + j - 1];
    const Eigen::Matrix3d A = expSO3(B.cb[j] * d);
    R = R * A;
    w = A.transpose() * w + B.dcb[j] * d;
  }
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;  // one sign per rotation: deterministic output
  out.pose.q_ItoG = q;
  out.pose.p_IinG = p;
  out.v_IinG = v / dt;
  out.a_IinG = a / (dt * dt);
  out.w_IinI = w / dt;
  return out;
}

}  // namespace dsvio::sim
