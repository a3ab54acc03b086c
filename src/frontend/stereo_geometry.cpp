#include "frontend/stereo_geometry.hpp"

#include <cmath>

#include "core/rotation.hpp"

namespace dsvio::frontend {

StereoGeometry::StereoGeometry(const StereoRigCalibration& rig) {
  const Eigen::Isometry3d T = rig.T_C0toC1();
  R_C0toC1_ = T.linear();
  p_C0inC1_ = T.translation();
  E_ = skew(p_C0inC1_) * R_C0toC1_;
  f1_px_ = 0.5 * (rig.cam1.fx + rig.cam1.fy);
}

double StereoGeometry::signedEpipolarErrorPx(const Eigen::Vector2d& xy0,
                                             const Eigen::Vector2d& xy1) const {
  const Eigen::Vector3d line = E_ * xy0.homogeneous();
  const double n = line.head<2>().norm();
  if (!(n > 0.0)) return std::numeric_limits<double>::infinity();
  return xy1.homogeneous().dot(line) / n * f1_px_;
}

double StereoGeometry::epipolarErrorPx(const Eigen::Vector2d& xy0,
                                       const Eigen::Vector2d& xy1) const {
  return std::abs(signedEpipolarErrorPx(xy0, xy1));
}

std::optional<double> StereoGeometry::depthInC0(const Eigen::Vector2d& xy0,
                                                const Eigen::Vector2d& xy1) const {
  // p_C1 = d * R x0 + t must be parallel to x1: d (R x0 × x1) = -(t × x1), least squares in d.
  const Eigen::Vector3d x1 = xy1.homogeneous();
  const Eigen::Vector3d a = (R_C0toC1_ * xy0.homogeneous()).cross(x1);
  const Eigen::Vector3d b = -p_C0inC1_.cross(x1);
  const double aa = a.squaredNorm();
  if (aa < 1e-14) return std::nullopt;
  const double depth = a.dot(b) / aa;
  if (!(depth > 0.0) || !std::isfinite(depth)) return std::nullopt;
  if ((R_C0toC1_ * (depth * xy0.homogeneous()) + p_C0inC1_).z() <= 0.0) return std::nullopt;
  return depth;
}

std::optional<Eigen::Vector2d> StereoGeometry::rightNormalized(const Eigen::Vector2d& xy0,
                                                               double depth_m) const {
  const Eigen::Vector3d p_inC1 = R_C0toC1_ * (depth_m * xy0.homogeneous()) + p_C0inC1_;
  if (p_inC1.z() <= 1e-6) return std::nullopt;
  return p_inC1.hnormalized();
}

}  // namespace dsvio::frontend
