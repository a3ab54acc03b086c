// Ground-truth motion for the simulator: a C²-continuous SE(3) spline (cumulative cubic B-spline)
// fitted through poses, evaluated with analytic derivatives. The spline IS the ground truth: IMU
// samples, rendered images and the written ground truth all come from it.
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
  Pose pose;                                            // q_ItoG, p_IinG
  Eigen::Vector3d v_IinG = Eigen::Vector3d::Zero();     // [m/s]
  Eigen::Vector3d a_IinG = Eigen::Vector3d::Zero();     // [m/s²], kinematic (no gravity)
  Eigen::Vector3d w_IinI = Eigen::Vector3d::Zero();     // body angular rate in I [rad/s]
};

class Trajectory {
 public:
  // Fits the spline to stamped poses (e.g. a TUM file or a generated profile), knots spaced about
  // knot_spacing_s apart. Errors on fewer poses than the spline needs, non-finite values or
  // non-increasing time.
  static Expected<Trajectory> fit(const std::vector<StampedPose>& poses, double knot_spacing_s = 0.1);

  // Valid time range (the spline's evaluable span, inside the input's span).
  TimeNs startNs() const;
  TimeNs endNs() const;

  // Requires startNs() <= t_ns <= endNs().
  KinematicState evaluate(TimeNs t_ns) const;

 private:
  Trajectory() = default;
  TimeNs t0_ns_ = 0;
  TimeNs dt_ns_ = 0;
  std::vector<Eigen::Matrix3d> R_knots_ItoG_;
  std::vector<Eigen::Vector3d> p_knots_IinG_;
};

}  // namespace dsvio::sim
