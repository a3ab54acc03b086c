// The double sphere family (Usenko et al. 2018, Kalibr's `ds`): a point is put on a unit sphere,
// shifted by xi along the axis onto a second sphere, and projected as a pinhole with weight alpha
// against a unified-model projection; then scaled by fx fy cx cy. Closed-form project and
// unproject, cheap enough for every pixel, fits lenses beyond 180°. xi = alpha = 0 is the pinhole.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "camera/camera_intrinsics.hpp"

namespace dsvio::double_sphere {

// Inside the model's valid region: z > -w2 |p| (Usenko et al., eq. 43).
bool inFieldOfView(const CameraIntrinsics& K, const Eigen::Vector3d& p_inC);
std::optional<Eigen::Vector2d> project(const CameraIntrinsics& K, const Eigen::Vector3d& p_inC,
                                       Eigen::Matrix<double, 2, 3>* J_uv_wrt_p);
std::optional<Eigen::Vector3d> unproject(const CameraIntrinsics& K, const Eigen::Vector2d& uv);

}  // namespace dsvio::double_sphere
