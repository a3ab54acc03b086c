// Calibrated stereo geometry of the rig on undistorted rays (core/feature_ray.hpp): the essential
// matrix E = [t]x R of T_C0toC1, the epipolar distance of a left/right match in pixels, stereo
// depth, and where a left point at a given depth lands in the right camera. Shared by the tracker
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

  // Distance of ray1 to the epipolar line of ray0 in the right image, in right-camera pixels (the
  // normalized-plane distance, or for ray1 off the plane the angle to the epipolar plane, times
  // the mean focal length of cam1).
  double epipolarErrorPx(const Eigen::Vector3d& ray0, const Eigen::Vector3d& ray1) const;
  // The same with a sign: positive on the side of the line its normal E ray0 points to; infinite
  // for a degenerate line.
  double signedEpipolarErrorPx(const Eigen::Vector3d& ray0, const Eigen::Vector3d& ray1) const;

  // The scale d of the point p_C0 = d ray0 seen along ray0 and ray1 (least squares on the two
  // rays; the depth along C0's z for a ray on the plane); nullopt when the rays are parallel or
  // the point is behind either camera.
  std::optional<double> depthInC0(const Eigen::Vector3d& ray0, const Eigen::Vector3d& ray1) const;

  // The C0 point depth_m * ray0 in C1.
  Eigen::Vector3d rightPoint(const Eigen::Vector3d& ray0, double depth_m) const;

 private:
  Eigen::Matrix3d R_C0toC1_;
  Eigen::Vector3d p_C0inC1_;
  Eigen::Matrix3d E_;
  double f1_px_;
};

}  // namespace dsvio::frontend
