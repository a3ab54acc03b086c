// The extended unified family (Khomutenko et al. 2016, Kalibr's `eucm`): a point is put on an
// ellipsoid of shape beta and projected with weight alpha from its centre against a pinhole
// projection; then scaled by fx fy cx cy. alpha = 0 is the pinhole; beta = 1 is Mei's unified
// model with xi = alpha / (1 - alpha). Closed-form project and unproject.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "camera/camera_intrinsics.hpp"

namespace dsvio::eucm {

// Inside the model's valid region: z > -w rho, rho = sqrt(beta (x² + y²) + z²).
bool inFieldOfView(const CameraIntrinsics& K, const Eigen::Vector3d& p_inC);
std::optional<Eigen::Vector2d> project(const CameraIntrinsics& K, const Eigen::Vector3d& p_inC,
                                       Eigen::Matrix<double, 2, 3>* J_uv_wrt_p);
std::optional<Eigen::Vector3d> unproject(const CameraIntrinsics& K, const Eigen::Vector2d& uv);

}  // namespace dsvio::eucm
