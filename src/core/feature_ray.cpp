#include "core/feature_ray.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace dsvio {

namespace {
bool withinPlane(const Eigen::Vector3d& d) { return d.z() >= kRayPlaneMinZ * d.norm(); }
}  // namespace

Eigen::Vector3d rayFromDirection(const Eigen::Vector3d& d) {
  if (withinPlane(d)) return Eigen::Vector3d(d.x() / d.z(), d.y() / d.z(), 1.0);
  return d.normalized();
}

std::optional<Eigen::Vector2d> planeCoordinates(const Eigen::Vector3d& ray) {
  if (!withinPlane(ray)) return std::nullopt;
  return Eigen::Vector2d(ray.head<2>() / ray.z());
}

Eigen::Matrix<double, 2, 3> normalizedProjectionJacobian(const Eigen::Vector3d& p) {
  const double iz = 1.0 / p.z();
  Eigen::Matrix<double, 2, 3> J;
  J << iz, 0.0, -p.x() * iz * iz, 0.0, iz, -p.y() * iz * iz;
  return J;
}

Eigen::Matrix<double, 3, 2> tangentBasis(const Eigen::Vector3d& b) {
  // The axis least aligned with b gives a well-conditioned cross product.
  Eigen::Vector3d e = Eigen::Vector3d::UnitX();
  if (std::abs(b.y()) < std::abs(b.x()) && std::abs(b.y()) <= std::abs(b.z())) {
    e = Eigen::Vector3d::UnitY();
  } else if (std::abs(b.z()) < std::abs(b.x()) && std::abs(b.z()) < std::abs(b.y())) {
    e = Eigen::Vector3d::UnitZ();
  }
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = b.cross(e).normalized();
  B.col(1) = b.cross(B.col(0));
  return B;
}

double depthAlongRay(const Eigen::Vector3d& ray, const Eigen::Vector3d& p_inC) {
  if (isPlaneRay(ray)) return p_inC.z();
  return p_inC.dot(ray.normalized());
}

std::optional<Eigen::Vector2d> rayResidual(const Eigen::Vector3d& ray,
                                           const Eigen::Vector3d& p_inC,
                                           Eigen::Matrix<double, 2, 3>* H_wrt_p, double min_depth) {
  if (isPlaneRay(ray)) {
    if (!(p_inC.z() > min_depth)) return std::nullopt;
    if (H_wrt_p != nullptr) *H_wrt_p = normalizedProjectionJacobian(p_inC);
    return Eigen::Vector2d(ray.head<2>() - p_inC.head<2>() / p_inC.z());
  }
  const Eigen::Vector3d b = ray.normalized();
  if (!(p_inC.dot(b) > min_depth)) return std::nullopt;
  const double n = p_inC.norm();
  const Eigen::Vector3d u = p_inC / n;
  const Eigen::Matrix<double, 3, 2> B = tangentBasis(b);
  if (H_wrt_p != nullptr) {
    *H_wrt_p = B.transpose() * (Eigen::Matrix3d::Identity() - u * u.transpose()) / n;
  }
  return Eigen::Vector2d(-B.transpose() * u);
}

}  // namespace dsvio
