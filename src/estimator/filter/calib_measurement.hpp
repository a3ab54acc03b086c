// The stereo (and mono) measurement model with the cameras' calibration in the state: both
// cameras' intrinsics as corrections δk to the written lenses the frontend undistorted with, and
// the stereo extrinsic (calib/camera_calib_variables.hpp for the conventions).
//
// The frontend hands in z = U(uv): the pixel uv undistorted through the WRITTEN lens (K̂, d̂). The
// pixel is the true lens's image of the point, uv = P(π(p); k̂ + δk), so to first order in δk
//   z = π(p) + A δk,   A = (∂P/∂xy)⁻¹ ∂P/∂k   (both at the written lens and at z),
//   ∂P/∂[fx fy cx cy] = [x_d 0 1 0; 0 y_d 0 1]   (x_d: the distorted normalized point),
//   ∂P/∂[k1 k2 p1 p2] = diag(fx, fy) [x r²  x r⁴  2xy  r²+2x²; y r²  y r⁴  r²+2y²  2xy].
// δk is a fraction of a pixel, so the terms of second order are 1e-7 of a pixel and below. A is
// evaluated at the predicted point, not at the observation: A of the observation carries its
// noise n, and A(z)ᵀ r then has the mean σ²/f per row (errors in variables), which pushes the
// focal lengths up steadily (in simulation ~0.5 px/s with σ = 0.5 px).
// The stereo rows use the estimated T_C0toC1: p_C1 = R̂ p_C0 + p̂ with
//   ∂p_C1/∂δθ_s = [R̂ p_C0]×,  ∂p_C1/∂p̃ = I.
// None of these variables moves under a global translation or yaw, so the OC-EKF modification
// (stereo_measurement.hpp) leaves their columns alone. Rays measured on their tangent
// plane (core/feature_ray.hpp: the wide lenses) take the intrinsics as known (A = 0): the model
// above is the plane's.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "camera/camera_model.hpp"
#include "estimator/state/state_variable.hpp"

namespace dsvio::estimator {

// The calibration the measurement model needs, refreshed from the state before the Jacobians of
// a frame are built. Columns of H_c: [cam0 δk (dim0) | cam1 δk (dim1) | stereo (6)], the parts
// not estimated left out; `vars` lists them in that order.
struct MeasurementCalib {
  std::optional<CameraModel> cam0, cam1;  // the written lenses
  int dim0 = 0, dim1 = 0;                 // 0, 4 or 8
  Eigen::VectorXd dk0, dk1;               // current corrections
  bool stereo = false;
  Eigen::Isometry3d T_C0toC1 = Eigen::Isometry3d::Identity();  // current estimate
  VariableList vars;

  int cols() const { return dim0 + dim1 + (stereo ? 6 : 0); }
};

// A (2 × dim, dim 4 or 8) at the normalized undistorted observation xy of `lens` (radtan for 8).
Eigen::MatrixXd intrinsicJacobian(const CameraModel& lens, const Eigen::Vector2d& xy, int dim);

// One observation's calibration columns (2 rows for cam0, 2 more for cam1 when `has_ray1`) and
// the shift of its prediction A δk, at p_C0 (the point in cam0; A at its projections), in the
// charts of the observed rays.
struct CalibRows {
  Eigen::MatrixXd H_c;    // (2 or 4) × calib.cols()
  Eigen::Vector4d shift;  // A0 δk0, A1 δk1 (the second half 0 without cam1)
};
CalibRows calibRows(const MeasurementCalib& calib, const Eigen::Vector3d& p_C0,
                    const Eigen::Vector3d& ray0, const Eigen::Vector3d& ray1, bool has_ray1);

}  // namespace dsvio::estimator
