// Plain state types of the stage-2 MSCKF: the IMU state, its OC-EKF "null" (first-estimate) point
// and the camera clones (their variables: imu_variable.hpp, clone_variable.hpp).
//
// Conventions (core/rotation.hpp): JPL q_GtoI with R_GtoI = jplToRot(q_GtoI); the orientation error
// δθ is defined by R_GtoI = (I - [δθ]×) R̂_GtoI (i.e. q = δq ⊗ q̂, δq ≈ [δθ/2, 1]); every other
// component has an additive error x = x̂ + x̃.
//
// IMU error state (15): [δθ, b̃_g, ṽ_IinG, b̃_a, p̃_IinG] at offsets 0, 3, 6, 9, 12.
// Clone error state (6): [δθ_C0, p̃_C0inG]. We clone the LEFT CAMERA pose (q_GtoC0, p_C0inG), as
// S-MSCKF does: the stereo measurement is then a function of the clone alone, and the extrinsic
// T_C0toI (and, with online calibration, the time shift) enters once, in the augmentation
// Jacobian (calib_jacobians.hpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "core/rotation.hpp"
#include "core/time.hpp"

namespace dsvio::estimator {

inline constexpr int kImuErrorDim = 15;
inline constexpr int kCloneErrorDim = 6;

// Offsets inside the IMU error state.
inline constexpr int kOffTheta = 0;
inline constexpr int kOffBg = 3;
inline constexpr int kOffV = 6;
inline constexpr int kOffBa = 9;
inline constexpr int kOffP = 12;

using Mat15 = Eigen::Matrix<double, kImuErrorDim, kImuErrorDim>;
using Vec15 = Eigen::Matrix<double, kImuErrorDim, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

struct ImuState {
  TimeNs t_ns = 0;
  QuatJpl q_GtoI = QuatJpl(0, 0, 0, 1);
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();     // gyro bias [rad/s]
  Eigen::Vector3d v_IinG = Eigen::Vector3d::Zero();  // [m/s]
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();     // accel bias [m/s²]
  Eigen::Vector3d p_IinG = Eigen::Vector3d::Zero();  // [m]
};

// OC-EKF bookkeeping (Hesch et al.; msckf_vio's *_null members): the IMU estimate right after the
// last propagation, before any update. The unobservable directions (global position, yaw) are
// evaluated at these points so that Φ maps them from one step to the next.
struct ImuNullState {
  QuatJpl q_GtoI = QuatJpl(0, 0, 0, 1);
  Eigen::Vector3d v_IinG = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_IinG = Eigen::Vector3d::Zero();
};

using CloneId = std::uint64_t;

// A left-camera pose kept in the sliding window.
struct CloneState {
  CloneId id = 0;  // strictly increasing with time
  TimeNs t_ns = 0;
  QuatJpl q_GtoC0 = QuatJpl(0, 0, 0, 1);
  Eigen::Vector3d p_C0inG = Eigen::Vector3d::Zero();
  // The pose at augmentation time (first estimate), for the OC-modified measurement Jacobian.
  QuatJpl q_GtoC0_null = QuatJpl(0, 0, 0, 1);
  Eigen::Vector3d p_C0inG_null = Eigen::Vector3d::Zero();
};

}  // namespace dsvio::estimator
