// The pinhole family: a 3D point goes to the normalized plane (X/Z, Y/Z), is distorted there
// (radtan, equidistant, fov or none) and scaled by fx fy cx cy. Equidistant (Kannala-Brandt) also
// works on the angle from the axis directly, so a fisheye lens keeps points at and beyond 90°,
// which the normalized plane cannot hold.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "camera/camera_intrinsics.hpp"

namespace dsvio::pinhole {

// Normalized undistorted point -> distorted pixel, with d(uv)/d(xy).
Eigen::Vector2d normalizedToPixel(const CameraIntrinsics& K, const Eigen::Vector2d& xy,
                                  Eigen::Matrix2d* J_uv_wrt_xy);
// Pixel -> normalized undistorted point; nullopt if the distortion cannot be inverted there.
std::optional<Eigen::Vector2d> pixelToNormalized(const CameraIntrinsics& K,
                                                 const Eigen::Vector2d& uv);

// Kannala-Brandt θ_d(θ) = θ (1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸): the largest angle from the axis
// [rad] up to which θ_d still increases (the model is one to one), at most π.
double equidistantMaxAngle(const std::array<double, 4>& k);
// Any point with angle θ from the axis in (0, theta_max) -> pixel, with d(uv)/d(p).
std::optional<Eigen::Vector2d> projectEquidistant(const CameraIntrinsics& K,
                                                  const Eigen::Vector3d& p_inC, double theta_max,
                                                  Eigen::Matrix<double, 2, 3>* J_uv_wrt_p);
// Pixel -> unit bearing at any angle below theta_max.
std::optional<Eigen::Vector3d> unprojectEquidistant(const CameraIntrinsics& K,
                                                    const Eigen::Vector2d& uv, double theta_max);

}  // namespace dsvio::pinhole
