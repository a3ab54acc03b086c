// How the calibration states enter the MSCKF: the Jacobian of a new left-camera clone w.r.t. the
// IMU error state, the time-shift correction and the cam0 extrinsics (calib_state.hpp for the
// conventions; derivations in src/estimator/README.md, "Online calibration").
//
// The clone is the left-camera pose at the image's IMU-clock time t + dt:
//   R_GtoC0 = R_ItoC0 R_GtoI(t + dt),  p_C0inG = p_IinG(t + dt) + R_GtoI(t + dt)ᵀ p_C0inI,
// and with the filter at t + dt̂ (ω̂ = ω_m - b̂_g the body rate there):
//   ∂[δθ_C0; p̃_C0inG]/∂δt       = [R_ItoC0 ω̂;  v̂_IinG + R̂_GtoIᵀ [ω̂]× p_C0inI]
//   ∂[δθ_C0; p̃_C0inG]/∂δθ_ext   = [I; 0],   ∂/∂p̃_C0inI = [0; R̂_GtoIᵀ]
//   ∂[δθ_C0; p̃_C0inG]/∂x̃_IMU    = cloneJacobian (state/msckf_state.hpp).
#pragma once

#include <Eigen/Core>
#include <deque>
#include <vector>

#include "core/types.hpp"
#include "estimator/calib/calib_state.hpp"
#include "estimator/state/msckf_types.hpp"

namespace dsvio::estimator {

struct CloneJacobians {
  Eigen::Matrix<double, 6, kImuErrorDim> imu = Eigen::Matrix<double, 6, kImuErrorDim>::Zero();
  Eigen::Matrix<double, 6, 1> time = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> extrinsic = Eigen::Matrix<double, 6, 6>::Zero();
};

CloneJacobians cloneJacobians(const ImuState& imu, const CalibState& calib,
                              const Eigen::Vector3d& w_IinI);

// The body rate for the time column: a least-squares line through the gyro samples of the last
// `window_s` (up to the newest) evaluated at `t_ns`, bias not removed. One sample's white noise
// (σ_c/√dt per axis, 2.4 mrad/s at EuRoC's density and 200 Hz) is as large as the change of the
// true rate between clones (~0.15 rad/s² × 50 ms), so a time column from the held sample pretends
// the clones' rates differ where they do not, and that is information on the time shift the
// measurements do not carry. `*var_factor` (optional): the fitted value's variance per unit sample
// variance (1 for a single sample). Fewer than 3 samples in the window: the newest sample.
Eigen::Vector3d fitBodyRate(const std::deque<ImuSample>& recent, TimeNs t_ns, double window_s,
                            double* var_factor = nullptr);

// The OC-EKF null point of a left-camera clone with cam0's extrinsics in the state.
//
// The OC-modified measurement Jacobian (stereo_measurement.hpp) pins the yaw direction at each
// clone's first estimate, assuming the clone's estimate stays near it. With the extrinsics in the
// state it does not: every clone moves with the extrinsic estimate (δθ_C0 = δθ_ext + ...), a
// degree or so while the extrinsic converges, and a null point left at the augmentation-time
// camera pose turns that motion into spurious information (Monte-Carlo ANEES of the extrinsic
// rotation 10 for 3 dof, of the time shift 7.8 for 1). The nullspace of the whole system is the
// IMU's first estimate mapped through the CURRENT extrinsics (the extrinsics do not move under a
// global yaw or translation; OpenVINS' FEJ also evaluates clone poses at their first estimate and
// extrinsics at the current one), so when the extrinsic estimate changes from `before` to
// `after` each clone's null point is carried along (OnlineCalibration does it after each update):
//   R_GtoC0,null <- R_ItoC0,after R_ItoC0,beforeᵀ R_GtoC0,null,
//   p_C0inG,null <- p_C0inG,null + R_GtoI,nullᵀ (p_C0inI,after - p_C0inI,before),
// with R_GtoI,null = R_ItoC0,beforeᵀ R_GtoC0,null (the IMU's first estimate).
void rebaseCloneNull(const CalibState& before, const CalibState& after, QuatJpl* q_GtoC0_null,
                     Eigen::Vector3d* p_C0inG_null);

}  // namespace dsvio::estimator
