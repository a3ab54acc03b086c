// One interface to every Kalibr camera model a stereo-inertial rig uses: pinhole with radtan,
// equidistant, fov or no distortion; omni (Mei) with radtan or none; double sphere (ds); extended
// unified (eucm). Each family lives in its own file (pinhole_camera, omni_camera,
// double_sphere_camera, eucm_camera); this class picks the family from the intrinsics.
//
// Coordinates: a 3D point p_inC in the camera frame; its unit bearing b = p/|p|; its pixel uv.
// The frontend and the estimator's measurement seam use rays (core/feature_ray.hpp): a pinhole
// lens's points (x, y, 1) of the normalized plane xy = (X/Z, Y/Z) within 60° of the axis, unit
// bearings beyond and for the wide lenses. pixelToRay / project convert to and from them at every
// angle the model covers (beyond 90° for the wide ones); normalizedToPixel / pixelToNormalized go
// through the plane only. Jacobians are
// optional outputs (pass a pointer), checked against finite differences in tests/camera.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>

#include "camera/camera_intrinsics.hpp"
#include "core/feature_ray.hpp"

namespace dsvio {

class CameraModel {
 public:
  explicit CameraModel(const CameraIntrinsics& intrinsics);
  const CameraIntrinsics& intrinsics() const { return K_; }

  // Normalized undistorted point -> pixel (the point (x, y, 1) projected).
  Eigen::Vector2d normalizedToPixel(const Eigen::Vector2d& xy,
                                    Eigen::Matrix2d* J_uv_wrt_xy = nullptr) const;
  // Pixel -> normalized undistorted point. nullopt if the model cannot invert it there, or (the
  // wide models: equidistant, omni, ds, eucm) its bearing is more than acos(kMinPlaneZ) off the
  // axis.
  std::optional<Eigen::Vector2d> pixelToNormalized(const Eigen::Vector2d& uv) const;

  // Point in the camera frame -> pixel. nullopt outside the field of view; for the pinhole family
  // with radtan, fov or no distortion that is Z <= min_depth.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_inC,
                                         Eigen::Matrix<double, 2, 3>* J_uv_wrt_p = nullptr,
                                         double min_depth = 1e-6) const;
  // Pixel -> unit bearing vector in the camera frame.
  std::optional<Eigen::Vector3d> unproject(const Eigen::Vector2d& uv) const;
  // Pixel -> the seam's ray: for the pinhole family with radtan, fov or no distortion (x, y, 1)
  // within 60° of the axis and the unit bearing beyond; for the wide models (equidistant, omni,
  // ds, eucm) the unit bearing, measured on its tangent plane (their pixels are nearly uniform in
  // angle).
  std::optional<Eigen::Vector3d> pixelToRay(const Eigen::Vector2d& uv) const;

  // The point lies where the model projects one to one (the direction only counts).
  bool inFieldOfView(const Eigen::Vector3d& p_inC) const;
  // Largest angle from the optical axis [rad] the model can represent.
  double maxAngleFromAxis() const { return max_angle_rad_; }

  bool inImage(const Eigen::Vector2d& uv, double border_px = 0.0) const;

  // The wide models give normalized points only for bearings with z >= kMinPlaneZ |b| (60° off
  // the axis): a pixel's noise grows on the plane as 1/cos²θ radially.
  static constexpr double kMinPlaneZ = kRayPlaneMinZ;

 private:
  bool wideEquidistant() const;

  CameraIntrinsics K_;
  double max_angle_rad_ = 0.5 * M_PI;
};

}  // namespace dsvio
