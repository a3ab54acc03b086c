#include "frontend/stereo_geometry.hpp"

#include <cmath>

#include "core/feature_ray.hpp"
#include "core/rotation.hpp"

namespace dsvio::frontend {

StereoGeometry::StereoGeometry(const StereoRigCalibration& rig) {
  const Eigen::Isometry3d T = rig.T_C0toC1();
  R_C0toC1_ = T.linear();
  p_C0inC1_ = T.translation();
  E_ = skew(p_C0inC1_) * R_C0toC1_;
  f1_px_ = 0.5 * (rig.cam1.fx + rig.cam1.fy);
}

double StereoGeometry::signedEpipolarErrorPx(const Eigen::Vector3d& ray0,
                                             const Eigen::Vector3d& ray1) const {
  const Eigen::Vector3d line = E_ * ray0;
  if (!isPlaneRay(ray1)) {
    const double n = line.norm();
    if (!(n > 0.0)) return std::numeric_limits<double>::infinity();
    return ray1.normalized().dot(line) / n * f1_px_;
  }
  const double n = line.head<2>().norm();
  if (!(n > 0.0)) return std::numeric_limits<double>::infinity();
  return ray1.dot(line) / n * f1_px_;
}

double StereoGeometry::epipolarErrorPx(const Eigen::Vector3d& ray0,
                                       const Eigen::Vector3d& ray1) const {
  return std::abs(signedEpipolarErrorPx(ray0, ray1));
}

std::optional<double> StereoGeometry::depthInC0(const Eigen::Vector3d& ray0,
                                                const Eigen::Vector3d& ray1) const {
  // p_C1 = d * R x0 + t must be parallel to x1: d (R x0 × x1) = -(t × x1), least squares in d.
  const Eigen::Vector3d& x1 = ray1;
  const Eigen::Vector3d a = (R_C0toC1_ * ray0).cross(x1);
  const Eigen::Vector3d b = -p_C0inC1_.cross(x1);
  const double aa = a.squaredNorm();
  if (aa < 1e-14) return std::nullopt;
  const double depth = a.dot(b) / aa;
  if (!(depth > 0.0) || !std::isfinite(depth)) return std::nullopt;
  if (depthAlongRay(ray1, rightPoint(ray0, depth)) <= 0.0) return std::nullopt;
  return depth;
}

Eigen::Vector3d StereoGeometry::rightPoint(const Eigen::Vector3d& ray0, double depth_m) const {
  return R_C0toC1_ * (depth_m * ray0) + p_C0inC1_;
}

}  // namespace dsvio::frontend
