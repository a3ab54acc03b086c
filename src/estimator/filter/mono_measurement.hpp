// The monocular (cam0-only) measurement model of one feature in one clone, with its Jacobians:
// the left half of the stereo model (stereo_measurement.hpp), used when the right camera gave no
// observation of the frame (image absent, black, saturated or frozen).
//
//   p_C0 = R_GtoC0 (p_FinG - p_C0inG),  z = π(p_C0) = (X/Z, Y/Z) (or its tangent-plane chart,
//   core/feature_ray.hpp),
//   ∂p_C0/∂δθ = [p_C0]×,  ∂p_C0/∂p̃_C0inG = -R_GtoC0,  ∂p_C0/∂p_FinG = R_GtoC0.
#pragma once

#include <Eigen/Core>

#include "estimator/state/msckf_types.hpp"

namespace dsvio::estimator {

struct MonoJacobians {
  Eigen::Vector2d residual = Eigen::Vector2d::Zero();                     // z - h(x̂)
  Eigen::Matrix<double, 2, 6> H_x = Eigen::Matrix<double, 2, 6>::Zero();  // [δθ_C0, p̃_C0inG]
  Eigen::Matrix<double, 2, 3> H_f = Eigen::Matrix<double, 2, 3>::Zero();  // p_FinG
};

// Residual and Jacobians at the clone's current estimate; false when the point is not in front
// of the left camera (depthAlongRay <= min_depth_m).
bool monoJacobians(const CloneState& clone, const Eigen::Vector3d& p_FinG,
                   const Eigen::Vector3d& ray0, MonoJacobians* out, double min_depth_m = 1e-3);

// The OC-EKF modification of constrainMeasurementJacobian (stereo_measurement.hpp) for the two
// rows: H_x <- H_x - (H_x u)(uᵀu)⁻¹uᵀ with u = [R_null g; [p_F - p_null]× g], then H_f = -H_x,p.
void constrainMonoJacobian(const CloneState& clone, const Eigen::Vector3d& p_FinG,
                           const Eigen::Vector3d& g_G, MonoJacobians* J);

}  // namespace dsvio::estimator
