// The stereo measurement model of one feature in one clone, with its Jacobians.
//
//   p_C0 = R_GtoC0 (p_FinG - p_C0inG),  p_C1 = R_C0toC1 p_C0 + p_C0inC1,  z = [π(p_C0); π(p_C1)],
//   π(p) = (X/Z, Y/Z)   (normalized undistorted coordinates; DESIGN.md §4: a quotient, not a
//   product), or its tangent-plane chart for rays beyond 60° off the axis (core/feature_ray.hpp).
// With the clone error R_GtoC0 = (I - [δθ]×) R̂_GtoC0, p_C0inG = p̂ + p̃:
//   ∂p_C0/∂δθ = [p_C0]×,  ∂p_C0/∂p̃_C0inG = -R_GtoC0,  ∂p_C0/∂p_FinG = R_GtoC0,
// and ∂p_C1 = R_C0toC1 ∂p_C0; Jπ(p) = [1/Z 0 -X/Z²; 0 1/Z -Y/Z²] on the plane.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "core/feature_ray.hpp"
#include "estimator/state/msckf_types.hpp"

namespace dsvio::estimator {

struct StereoJacobians {
  Eigen::Vector4d residual = Eigen::Vector4d::Zero();                     // z - h(x̂)
  Eigen::Matrix<double, 4, 6> H_x = Eigen::Matrix<double, 4, 6>::Zero();  // [δθ_C0, p̃_C0inG]
  Eigen::Matrix<double, 4, 3> H_f = Eigen::Matrix<double, 4, 3>::Zero();  // p_FinG
};

// h(x): predicted normalized [xy0; xy1], nullopt when the point is not in front of both cameras.
std::optional<Eigen::Vector4d> predictStereo(const QuatJpl& q_GtoC0, const Eigen::Vector3d& p_C0inG,
                                             const Eigen::Vector3d& p_FinG,
                                             const Eigen::Isometry3d& T_C0toC1);

// Residual and Jacobians at the clone's current estimate; false when the point is not in front
// of both cameras (depthAlongRay <= min_depth_m).
bool stereoJacobians(const CloneState& clone, const Eigen::Vector3d& p_FinG,
                     const Eigen::Vector3d& ray0, const Eigen::Vector3d& ray1,
                     const Eigen::Isometry3d& T_C0toC1, StereoJacobians* out,
                     double min_depth_m = 1e-3);

// OC-EKF modification (Hesch et al.; msckf_vio's "Modify the measurement Jacobian" step).
// The unobservable directions seen by this measurement, at the clone's FIRST estimate, are
// global translation (clone [0; I], feature I) and yaw (clone [R_GtoC0,null g; -[p_null]× g],
// feature -[p_F]× g). We require
//   H_x [0; I] + H_f = 0   and   H_x [R_null g; -[p_null]× g] - H_f [p_F]× g = 0.
// Setting H_f = -H_x,p satisfies the first; the second becomes H_x u = 0 with
// u = [R_null g; [p_F - p_null]× g]: H_x <- H_x - (H_x u)(uᵀu)⁻¹uᵀ (the closest such H_x), then
// H_f = -H_x,p.
void constrainMeasurementJacobian(const CloneState& clone, const Eigen::Vector3d& p_FinG,
                                  const Eigen::Vector3d& g_G, StereoJacobians* J);

}  // namespace dsvio::estimator
