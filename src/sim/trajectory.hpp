// Ground-truth motion for the simulator: a C²-continuous SE(3) spline (cumulative cubic B-spline)
// fitted through poses, evaluated with analytic derivatives. The spline IS the ground truth: IMU
// samples, rendered images and the written ground truth all come from it.
//
// Representation (split spline): rotation R_ItoG(t) is a cumulative cubic B-spline on SO(3),
// position p_IinG(t) a uniform cubic B-spline on R³, both on the same uniform knots; both are C²,
// so velocity, acceleration and body rate ω are continuous (and ω's derivative too).
// Fitting: position by linear least squares (with a vanishing second-difference prior so gaps in
// the input stay well posed), rotation by robust (Huber) Gauss-Newton on SO(3) residuals started
// from the slerp-interpolated input. Control points whose whole support sees one bit-identical
// input pose are held at that pose, so a recorded or generated hover stays exactly still.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/status.hpp"
#include "core/time.hpp"
#include "core/types.hpp"

namespace dsvio::sim {

// Everything about the body at one instant.
struct KinematicState {
  TimeNs t_ns = 0;
  Pose pose;                                         // q_ItoG, p_IinG
  Eigen::Vector3d v_IinG = Eigen::Vector3d::Zero();  // [m/s]
  Eigen::Vector3d a_IinG = Eigen::Vector3d::Zero();  // [m/s²], kinematic (no gravity)
  Eigen::Vector3d w_IinI = Eigen::Vector3d::Zero();  // body angular rate in I [rad/s]
};

class Trajectory {
 public:
  // Fits the spline to stamped poses (e.g. a TUM file or a generated profile), knots spaced about
  // knot_spacing_s apart. Errors on fewer poses than the spline needs, non-finite values or
  // non-increasing time.
  static Expected<Trajectory> fit(const std::vector<StampedPose>& poses,
                                  double knot_spacing_s = 0.1);

  // Valid time range (the spline's evaluable span, inside the input's span).
  TimeNs startNs() const;
  TimeNs endNs() const;

  // Requires startNs() <= t_ns <= endNs() (times outside are clamped to the span).
  KinematicState evaluate(TimeNs t_ns) const;

  // Spline layout: knots at startNs() + k * knotSpacingNs(), k = 0..numSegments().
  TimeNs knotSpacingNs() const { return dt_ns_; }
  int numSegments() const { return static_cast<int>(p_ctrl_IinG_.size()) - 3; }

 private:
  Trajectory() = default;
  TimeNs t0_ns_ = 0;
  TimeNs dt_ns_ = 0;
  std::vector<Eigen::Matrix3d> R_ctrl_ItoG_;  // control rotations, N = numSegments() + 3
  std::vector<Eigen::Vector3d> d_ctrl_;       // Log(R_ctrl[j]^T R_ctrl[j+1]), N - 1 of them
  std::vector<Eigen::Vector3d> p_ctrl_IinG_;  // control positions, N
};

}  // namespace dsvio::sim
