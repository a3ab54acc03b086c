// The error of a real recording's ground truth. EuRoC's ground truth is not the true pose: the
// machine-hall sequences have a Leica laser tracker's position (about a millimetre) fused with the
// IMU for orientation, with the prism-to-body calibration and the time alignment estimated
// offline; the Vicon rooms have the same kind of residuals. So a real clip's reprojection error
// against its ground truth holds the ground truth's own error on top of the tracker's, while a
// replay rendered exactly along the ground truth does not.
//
// A replay therefore writes its ground truth as the rendered path ⊕ a smooth perturbation (this
// module): per axis a sum of sinusoids with frequencies log-uniform in a band and random phases,
// drawn from the seed and scaled to a given RMS; its size is recorded in simulation.txt. The rig
// itself flies the real ground truth, because the real IMU it is paired with followed the true
// motion, which the real ground truth approximates best: moving the rendered rig off it instead
// made the images disagree with the real accelerometer by the error's acceleration (about
// 0.05 m/s² at 1 mm, 0.1–2 Hz), which the filter takes as tilt.
//
// The size follows the motion: the position error is scaled by min(1, speed / 0.1 m/s),
// the rotation error by min(1, rate / 0.1 rad/s). A ground truth at rest is nearly exact (a still
// real clip under Vicon reprojects against it far better than its replay did with an error of
// constant size), while in motion its errors (time alignment, marker and prism calibration, the
// fusion's lag) are of the given size (as on the moving real MH_01 clip; docs/simulator.md).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/status.hpp"
#include "core/time.hpp"
#include "core/types.hpp"
#include "sim/trajectory.hpp"

namespace dsvio::sim {

struct TruthErrorConfig {
  double position_rms_m = 0.0;    // per axis, in G
  double rotation_rms_rad = 0.0;  // per axis, in the body frame I
  double min_frequency_hz = 0.1;  // band of the error: slower than the motion's detail,
  double max_frequency_hz = 2.0;  // faster than a constant offset the calibration absorbs
  // Motion at which the error reaches its full size (below: in proportion; 0: always full).
  double reference_speed_mps = 0.1;
  double reference_rate_radps = 0.1;
  TimeNs t0_ns = 0;  // phases refer to this instant (the sequence start)
  std::uint64_t seed = 0;
};

class TruthError {
 public:
  static constexpr int kTerms = 8;  // sinusoids per axis

  // No error (the identity) unless a size is set.
  TruthError() = default;
  explicit TruthError(const TruthErrorConfig& config);

  bool active() const { return active_; }
  // Position error [m] in G and rotation error [rad] (rotation vector in I) at t_ns.
  Eigen::Vector3d positionError(TimeNs t_ns) const;
  Eigen::Vector3d rotationError(TimeNs t_ns) const;
  // The pose a ground-truth system reports when the rig is at `truth` (its pose, velocity and
  // body rate): p + s_p δp, q · exp(s_r δθ), with the motion scales above.
  Pose apply(TimeNs t_ns, const KinematicState& truth) const;

 private:
  struct Axis {
    std::array<double, kTerms> amplitude{}, omega_radps{}, phase{};
  };
  static double eval(const Axis& axis, double t_s);
  bool active_ = false;
  TimeNs t0_ns_ = 0;
  double reference_speed_mps_ = 0.0, reference_rate_radps_ = 0.0;
  std::array<Axis, 3> position_{}, rotation_{};
};

// EuRoC ground-truth rows (header lines, then "t_ns,px,py,pz,qw,qx,qy,qz[,...]") as a tracking
// system with this error would have written them: each row's position and orientation moved by
// apply() at its stamp, the motion taken from `traj`; the header, further columns and line ends
// kept byte for byte. A row that does not parse is an error naming `file`.
Expected<std::string> perturbTruthRows(const std::string& csv, const Trajectory& traj,
                                       const TruthError& error, const std::string& file);

// "DEG,MM" of --truth-error (two numbers >= 0); a one-line error otherwise.
Status parseTruthError(const std::string& text, double* deg, double* mm);

}  // namespace dsvio::sim
