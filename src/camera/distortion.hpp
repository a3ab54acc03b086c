// Lens distortion on the normalized image plane, shared by the projection families that apply it
// after their own projection (pinhole; omni/Mei): radtan (Brown-Conrady k1 k2 p1 p2), equidistant
// (Kannala-Brandt k1..k4 on atan(r)), fov (Devernay-Faugeras, one parameter w) or none.
// distort() maps an undistorted normalized point to a distorted one with an optional 2x2 Jacobian;
// undistort() inverts it (closed form for fov, Gauss-Newton otherwise).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

namespace dsvio {

enum class DistortionModel { kNone, kRadtan, kEquidistant, kFov };

// Number of coefficients the model reads from CameraIntrinsics::coeffs: 0, 4, 4 or 1.
int distortionCoeffCount(DistortionModel model);

Eigen::Vector2d distort(DistortionModel model, const std::array<double, 4>& coeffs,
                        const Eigen::Vector2d& xy, Eigen::Matrix2d* J_d_wrt_xy = nullptr);

// Distorted normalized point -> undistorted one. nullopt when the inversion fails (outside the
// region the model maps one to one).
std::optional<Eigen::Vector2d> undistort(DistortionModel model, const std::array<double, 4>& coeffs,
                                         const Eigen::Vector2d& xy_distorted);

}  // namespace dsvio
