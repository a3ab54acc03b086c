// Calibrated stereo geometry of the rig on normalized undistorted coordinates: the essential
// matrix E = [t]x R of T_C0toC1, the epipolar distance of a left/right match in pixels, stereo
// depth, and where a left point at a given depth lands in the right image. Shared by the tracker
// (to seed and gate stereo matches) and by track scoring (to measure them).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "camera/rig_calibration.hpp"

namespace dsvio::frontend {

class StereoGeometry {
 public:
  explicit StereoGeometry(const StereoRigCalibration& rig);

  const Eigen::Matrix3d& R_C0toC1() const { return R_C0toC1_; }
  const Eigen::Vector3d& p_C0inC1() const { return p_C0inC1_; }
  const Eigen::Matrix3d& essential() const { return E_; }  // x1ᵀ E x0 = 0

  // Distance of xy1 to the epipolar line of xy0 in the right image, in right-camera pixels (the
  // normalized-plane distance times the mean focal length of cam1).
  double epipolarErrorPx(const Eigen::Vector2d& xy0, const Eigen::Vector2d& xy1) const;
  // The same with a sign: positive on the side of the line its normal E xy0 (first two rows)
  // points to; infinite for a degenerate line.
  double signedEpipolarErrorPx(const Eigen::Vector2d& xy0, const Eigen::Vector2d& xy1) const;

  // Depth along C0's z of the point seen at xy0 and xy1 (least squares on the two rays); nullopt
  // when the rays are parallel or the point is behind either camera.
  std::optional<double> depthInC0(const Eigen::Vector2d& xy0, const Eigen::Vector2d& xy1) const;

  // Normalized C1 coordinates of the C0 point at xy0 with depth depth_m; nullopt behind C1.
  std::optional<Eigen::Vector2d> rightNormalized(const Eigen::Vector2d& xy0, double depth_m) const;

 private:
  Eigen::Matrix3d R_C0toC1_;
  Eigen::Vector3d p_C0inC1_;
  Eigen::Matrix3d E_;
  double f1_px_;
};

}  // namespace dsvio::frontend
