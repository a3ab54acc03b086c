// A continuous published pose after a vision outage. While the filter runs on the IMU alone its
// position drifts; the first visual updates afterwards pull the filter back (mostly toward the
// truth) in one or two frames, a jump a controller downstream would follow. This module keeps the
// filter as it is and publishes the filter's pose plus an offset: the corrections (position and
// yaw) the filter makes during the first kRecoverySpanS after an outage of at least kMinOutageS
// are absorbed into the offset, which then shrinks toward zero at most at a set rate (m/s, °/s),
// so the published pose glides onto the filter's. Every output takes the same offset (frame poses,
// IMU-rate poses). Without an outage the offset is zero and the published pose is the filter's,
// bit for bit.
//
// Offset: p_pub = p_filter + e_p, R_pub = Rz(e_ψ) R_filter (yaw about the body's own position, so
// a heading offset does not move the position); velocities are turned by Rz(e_ψ) alike.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "core/time.hpp"
#include "core/types.hpp"

namespace dsvio::pipeline {

struct OutputContinuityConfig {
  double max_rate_mps = 0.5;      // key output.recovery_rate_mps; 0: off (the filter's pose)
  double max_yaw_rate_dps = 2.0;  // key output.recovery_yaw_rate_dps; 0: yaw not smoothed
};

// Frames without a visual update for at least this long are an outage (single frames and short
// runs without an update happen in normal tracking and are left alone).
constexpr double kMinOutageS = 0.5;
// The corrections absorbed after an outage: those of the frames until the window of clones holds
// the new images (the filter's window spans about a second).
constexpr double kRecoverySpanS = 1.0;

class OutputContinuity {
 public:
  explicit OutputContinuity(const OutputContinuityConfig& config) : config_(config) {}
  bool enabled() const { return config_.max_rate_mps > 0; }

  // A frame with a state: `prior` is the filter's pose at the frame's time before the frame's
  // update, `posterior` after it; `updated`: the frame had a visual update. Moves the offset;
  // the pose to publish is then published(posterior).
  void onFrame(TimeNs t_ns, const Pose& prior, const Pose& posterior, bool updated);

  // A filter pose (a frame's, or one at IMU rate) with the current offset.
  Pose published(const Pose& filter_pose) const;
  Eigen::Vector3d publishedVelocity(const Eigen::Vector3d& v_IinG) const;

  bool active() const { return e_yaw_rad_ != 0.0 || !e_p_.isZero(0.0); }
  double offsetM() const { return e_p_.norm(); }
  double offsetYawRad() const { return e_yaw_rad_; }

 private:
  OutputContinuityConfig config_;
  Eigen::Vector3d e_p_ = Eigen::Vector3d::Zero();  // published - filter position [m]
  double e_yaw_rad_ = 0.0;                         // published - filter heading [rad]
  std::optional<TimeNs> last_frame_ns_;
  std::optional<TimeNs> last_update_ns_;  // or the first frame, before any update
  std::optional<TimeNs> absorb_until_ns_;
};

}  // namespace dsvio::pipeline
