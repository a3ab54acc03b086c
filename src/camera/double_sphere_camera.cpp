#include "camera/double_sphere_camera.hpp"

#include <cmath>

namespace dsvio::double_sphere {

bool inFieldOfView(const CameraIntrinsics& K, const Eigen::Vector3d& p) {
  const double a = K.alpha, xi = K.xi;
  const double w1 = a <= 0.5 ? a / (1.0 - a) : (1.0 - a) / a;
  const double w2 = (w1 + xi) / std::sqrt(2.0 * w1 * xi + xi * xi + 1.0);
  const double d1 = p.norm();
  return d1 > 0.0 && p.z() > -w2 * d1;
}

std::optional<Eigen::Vector2d> project(const CameraIntrinsics& K, const Eigen::Vector3d& p,
                                       Eigen::Matrix<double, 2, 3>* J) {
  if (!inFieldOfView(K, p)) return std::nullopt;
  const double x = p.x(), y = p.y(), z = p.z();
  const double a = K.alpha, xi = K.xi;
  const double d1 = p.norm();
  const double k = xi * d1 + z;
  const double d2 = std::sqrt(x * x + y * y + k * k);
  const double D = a * d2 + (1.0 - a) * k;
  if (!(D > 0.0)) return std::nullopt;
  const double mx = x / D, my = y / D;
  if (J) {
    const Eigen::Vector3d dk_dp = xi * p / d1 + Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d dd2_dp = (Eigen::Vector3d(x, y, 0.0) + k * dk_dp) / d2;
    const Eigen::Vector3d dD_dp = a * dd2_dp + (1.0 - a) * dk_dp;
    J->row(0) = K.fx * (Eigen::RowVector3d(1.0 / D, 0.0, 0.0) - (mx / D) * dD_dp.transpose());
    J->row(1) = K.fy * (Eigen::RowVector3d(0.0, 1.0 / D, 0.0) - (my / D) * dD_dp.transpose());
  }
  return Eigen::Vector2d(K.fx * mx + K.cx, K.fy * my + K.cy);
}

std::optional<Eigen::Vector3d> unproject(const CameraIntrinsics& K, const Eigen::Vector2d& uv) {
  const double a = K.alpha, xi = K.xi;
  const double mx = (uv.x() - K.cx) / K.fx, my = (uv.y() - K.cy) / K.fy;
  const double r2 = mx * mx + my * my;
  const double s = 1.0 - (2.0 * a - 1.0) * r2;
  if (!(s >= 0.0)) return std::nullopt;  // alpha > 0.5: outside the image of the valid region
  const double mz = (1.0 - a * a * r2) / (a * std::sqrt(s) + 1.0 - a);
  const double disc = mz * mz + (1.0 - xi * xi) * r2;
  if (!(disc >= 0.0)) return std::nullopt;
  const double f = (mz * xi + std::sqrt(disc)) / (mz * mz + r2);
  const Eigen::Vector3d b(f * mx, f * my, f * mz - xi);
  if (!inFieldOfView(K, b)) return std::nullopt;
  return b.normalized();
}

}  // namespace dsvio::double_sphere
