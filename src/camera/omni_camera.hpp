// The omni family (Mei's unified model, Kalibr's `omni`): a point goes to the unit sphere, is
// projected from a centre xi behind the sphere's centre onto the normalized plane, distorted there
// (radtan or none) and scaled by fx fy cx cy. xi = 0 is the pinhole camera; xi near 1 covers a
// hemisphere and more, which catadioptric and fisheye lenses need.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "camera/camera_intrinsics.hpp"

namespace dsvio::omni {

// Inside the part of the sphere the model maps one to one: z > -min(xi, 1/xi) |p|.
bool inFieldOfView(const CameraIntrinsics& K, const Eigen::Vector3d& p_inC);
std::optional<Eigen::Vector2d> project(const CameraIntrinsics& K, const Eigen::Vector3d& p_inC,
                                       Eigen::Matrix<double, 2, 3>* J_uv_wrt_p);
// Pixel -> unit bearing; nullopt outside the image of the field of view.
std::optional<Eigen::Vector3d> unproject(const CameraIntrinsics& K, const Eigen::Vector2d& uv);

}  // namespace dsvio::omni
