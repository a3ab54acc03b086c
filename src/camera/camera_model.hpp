// Pinhole camera with radial-tangential (radtan, Kalibr/OpenCV k1 k2 p1 p2) or equidistant
// (Kannala-Brandt / OpenCV fisheye, k1..k4) distortion.
//
// Coordinates: a 3D point p_inC in the camera frame; its normalized undistorted image point
// xy = (X/Z, Y/Z); its pixel uv after distortion and intrinsics. Jacobians are optional outputs
// (pass a pointer to get them), checked against finite differences in tests/camera.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "core/status.hpp"

namespace dsvio {

enum class DistortionModel { kNone, kRadtan, kEquidistant };

// "radtan"/"radial-tangential"/"plumb_bob" -> kRadtan, "equidistant"/"fisheye" -> kEquidistant,
// "none" -> kNone.
std::optional<DistortionModel> parseDistortionModel(const std::string& name);
std::string toString(DistortionModel model);  // Kalibr's spelling: "radtan", "equidistant", "none"

struct CameraIntrinsics {
  int width = 0;   // [px]
  int height = 0;  // [px]
  double fx = 0, fy = 0, cx = 0, cy = 0;
  DistortionModel distortion = DistortionModel::kNone;
  std::array<double, 4> coeffs{};  // radtan: k1 k2 p1 p2; equidistant: k1 k2 k3 k4
};

// Checks finiteness, positive size and focal lengths, principal point inside the image.
Status validate(const CameraIntrinsics& intrinsics, const std::string& where);

class CameraModel {
 public:
  explicit CameraModel(const CameraIntrinsics& intrinsics) : K_(intrinsics) {}
  const CameraIntrinsics& intrinsics() const { return K_; }

  // Normalized undistorted point -> distorted pixel.
  Eigen::Vector2d normalizedToPixel(const Eigen::Vector2d& xy,
                                    Eigen::Matrix2d* J_uv_wrt_xy = nullptr) const;
  // Pixel -> normalized undistorted point by Gauss-Newton on normalizedToPixel. nullopt if it does
  // not converge (far outside the valid field of view).
  std::optional<Eigen::Vector2d> pixelToNormalized(const Eigen::Vector2d& uv) const;

  // Point in the camera frame -> pixel. nullopt when the point is not in front (Z <= min_depth).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_inC,
                                         Eigen::Matrix<double, 2, 3>* J_uv_wrt_p = nullptr,
                                         double min_depth = 1e-6) const;
  // Pixel -> unit bearing vector in the camera frame.
  std::optional<Eigen::Vector3d> unproject(const Eigen::Vector2d& uv) const;

  bool inImage(const Eigen::Vector2d& uv, double border_px = 0.0) const;

 private:
  // Distortion on the normalized plane, xy -> xy_distorted, with its 2x2 Jacobian.
  Eigen::Vector2d distort(const Eigen::Vector2d& xy, Eigen::Matrix2d* J) const;

  CameraIntrinsics K_;
};

}  // namespace dsvio
