#include "pipeline/output_continuity.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace dsvio::pipeline {
namespace {

constexpr double kPi = 3.14159265358979323846;

double yawOf(const Eigen::Quaterniond& q_ItoG) {
  const Eigen::Matrix3d R = q_ItoG.normalized().toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

double wrapPi(double a) { return std::remainder(a, 2.0 * kPi); }

// x moved toward zero by at most `step` (>= 0).
double shrink(double x, double step) {
  if (std::abs(x) <= step) return 0.0;
  return x > 0 ? x - step : x + step;
}

}  // namespace

void OutputContinuity::onFrame(TimeNs t_ns, const Pose& prior, const Pose& posterior,
                               bool updated) {
  if (!enabled()) return;
  if (!last_update_ns_) last_update_ns_ = t_ns;
  if (updated) {
    if (nsToSec(t_ns - *last_update_ns_) >= kMinOutageS) {
      absorb_until_ns_ = t_ns + secToNs(kRecoverySpanS);
    }
    last_update_ns_ = t_ns;
  }
  if (absorb_until_ns_ && t_ns <= *absorb_until_ns_) {
    // The published pose keeps what it had before this frame's correction.
    e_p_ -= posterior.p_IinG - prior.p_IinG;
    if (config_.max_yaw_rate_dps > 0) {
      e_yaw_rad_ = wrapPi(e_yaw_rad_ - wrapPi(yawOf(posterior.q_ItoG) - yawOf(prior.q_ItoG)));
    }
  }
  if (last_frame_ns_ && t_ns > *last_frame_ns_) {
    const double dt = nsToSec(t_ns - *last_frame_ns_);
    const double n = e_p_.norm();
    const double step = config_.max_rate_mps * dt;
    e_p_ = n <= step ? Eigen::Vector3d::Zero() : Eigen::Vector3d(e_p_ * ((n - step) / n));
    e_yaw_rad_ = shrink(e_yaw_rad_, config_.max_yaw_rate_dps * kPi / 180.0 * dt);
  }
  last_frame_ns_ = t_ns;
}

Pose OutputContinuity::published(const Pose& filter_pose) const {
  if (!active()) return filter_pose;
  Pose p = filter_pose;
  p.p_IinG = filter_pose.p_IinG + e_p_;
  if (e_yaw_rad_ != 0.0) {
    p.q_ItoG =
        (Eigen::AngleAxisd(e_yaw_rad_, Eigen::Vector3d::UnitZ()) * filter_pose.q_ItoG).normalized();
  }
  return p;
}

Eigen::Vector3d OutputContinuity::publishedVelocity(const Eigen::Vector3d& v_IinG) const {
  if (e_yaw_rad_ == 0.0) return v_IinG;
  return Eigen::AngleAxisd(e_yaw_rad_, Eigen::Vector3d::UnitZ()) * v_IinG;
}

}  // namespace dsvio::pipeline
