// Internal to sim: the uniform cubic B-spline basis, SO(3) Jacobians and the least-squares fits
// behind Trajectory::fit. Exposed in a header only so that tests can check the analytic residual
// Jacobian against finite differences; not part of the public sim API.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/time.hpp"
#include "core/types.hpp"

namespace dsvio::sim::detail {

// Uniform knots t0 + k*dt (k = 0..M); control j (j = 0..M+2) is centred on knot j-1 and segment
// i (u in [0,1)) blends controls i..i+3.
struct SplineLayout {
  TimeNs t0_ns = 0;
  TimeNs dt_ns = 1;
  int num_segments = 0;

  int numControls() const { return num_segments + 3; }
  double dtSec() const { return static_cast<double>(dt_ns) * 1e-9; }
  TimeNs knotNs(int k) const { return t0_ns + static_cast<TimeNs>(k) * dt_ns; }
  // Segment index and local parameter u of t (t clamped into the span; u = 1 at the end).
  void locate(TimeNs t_ns, int* segment, double* u) const;
};

// Basis values at u: plain (b) and cumulative (cb, cb[0] = 1), each with d/du and d²/du².
struct CubicBasis {
  std::array<double, 4> b, db, ddb;
  std::array<double, 4> cb, dcb, ddcb;
};
CubicBasis cubicBasis(double u);

// SO(3) Jacobians: Exp(φ + δ) ≈ Exp(φ) Exp(Jr(φ) δ); Jl(φ) = Jr(-φ).
Eigen::Matrix3d rightJacobianSO3(const Eigen::Vector3d& phi);
Eigen::Matrix3d rightJacobianInvSO3(const Eigen::Vector3d& phi);
inline Eigen::Matrix3d leftJacobianInvSO3(const Eigen::Vector3d& phi) {
  return rightJacobianInvSO3(-phi);
}

// R(u) = R0 · Π_j Exp(cb_j(u) · Log(R_{j-1}^T R_j)) for the four controls of one segment.
Eigen::Matrix3d segmentRotation(const std::array<Eigen::Matrix3d, 4>& R_ctrl, double u);

// Residual r = Log(R(u)^T R_meas) of one measured rotation and its Jacobians w.r.t. right
// increments of the four controls (R_j <- R_j Exp(δ_j)): J[j] = dr/dδ_j.
Eigen::Vector3d rotationResidual(const std::array<Eigen::Matrix3d, 4>& R_ctrl, double u,
                                 const Eigen::Matrix3d& R_meas,
                                 std::array<Eigen::Matrix3d, 4>* J = nullptr);

// A control held at a fixed value (its support saw one bit-identical input pose).
struct HeldControls {
  std::vector<char> held;  // per control
  std::vector<Eigen::Vector3d> p_IinG;
  std::vector<Eigen::Matrix3d> R_ItoG;
};
HeldControls findHeldControls(const SplineLayout& layout, const std::vector<StampedPose>& poses);

// Linear least squares for the control positions.
std::vector<Eigen::Vector3d> fitPositions(const SplineLayout& layout,
                                          const std::vector<StampedPose>& poses,
                                          const HeldControls& held);

// Robust Gauss-Newton for the control rotations, started from slerp-interpolated input.
std::vector<Eigen::Matrix3d> fitRotations(const SplineLayout& layout,
                                          const std::vector<StampedPose>& poses,
                                          const HeldControls& held);

}  // namespace dsvio::sim::detail
