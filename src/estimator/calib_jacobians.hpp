// How the calibration states enter the MSCKF: the Jacobian of a new left-camera clone w.r.t. the
// IMU error state, the time-shift correction and the cam0 extrinsics (calib_state.hpp for the
// conventions; derivations in src/estimator/README.md, "Online calibration").
//
// The clone is the left-camera pose at the image's IMU-clock time t + dt:
//   R_GtoC0 = R_ItoC0 R_GtoI(t + dt),  p_C0inG = p_IinG(t + dt) + R_GtoI(t + dt)ᵀ p_C0inI,
// and with the filter at t + dt̂ (ω̂ = ω_m - b̂_g the body rate there):
//   ∂[δθ_C0; p̃_C0inG]/∂δt       = [R_ItoC0 ω̂;  v̂_IinG + R̂_GtoIᵀ [ω̂]× p_C0inI]
//   ∂[δθ_C0; p̃_C0inG]/∂δθ_ext   = [I; 0],   ∂/∂p̃_C0inI = [0; R̂_GtoIᵀ]
//   ∂[δθ_C0; p̃_C0inG]/∂x̃_IMU    = cloneJacobian (msckf_state.hpp).
#pragma once

#include <Eigen/Core>

#include "estimator/calib_state.hpp"
#include "estimator/msckf_types.hpp"

namespace dsvio::estimator {

struct CloneJacobians {
  Eigen::Matrix<double, 6, kImuErrorDim> imu = Eigen::Matrix<double, 6, kImuErrorDim>::Zero();
  Eigen::Matrix<double, 6, 1> time = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> extrinsic = Eigen::Matrix<double, 6, 6>::Zero();
};

CloneJacobians cloneJacobians(const ImuState& imu, const CalibState& calib,
                              const Eigen::Vector3d& w_IinI);

}  // namespace dsvio::estimator
