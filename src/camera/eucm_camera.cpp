#include "camera/eucm_camera.hpp"

#include <cmath>

namespace dsvio::eucm {
namespace {

double rhoOf(const CameraIntrinsics& K, const Eigen::Vector3d& p) {
  return std::sqrt(K.beta * (p.x() * p.x() + p.y() * p.y()) + p.z() * p.z());
}

}  // namespace

bool inFieldOfView(const CameraIntrinsics& K, const Eigen::Vector3d& p) {
  const double a = K.alpha;
  const double w = a <= 0.5 ? a / (1.0 - a) : (1.0 - a) / a;
  const double rho = rhoOf(K, p);
  return rho > 0.0 && p.z() > -w * rho;
}

std::optional<Eigen::Vector2d> project(const CameraIntrinsics& K, const Eigen::Vector3d& p,
                                       Eigen::Matrix<double, 2, 3>* J) {
  if (!inFieldOfView(K, p)) return std::nullopt;
  const double x = p.x(), y = p.y(), z = p.z();
  const double a = K.alpha, b = K.beta;
  const double rho = rhoOf(K, p);
  const double D = a * rho + (1.0 - a) * z;
  if (!(D > 0.0)) return std::nullopt;
  const double mx = x / D, my = y / D;
  if (J) {
    const Eigen::Vector3d drho_dp = Eigen::Vector3d(b * x, b * y, z) / rho;
    const Eigen::Vector3d dD_dp = a * drho_dp + (1.0 - a) * Eigen::Vector3d::UnitZ();
    J->row(0) = K.fx * (Eigen::RowVector3d(1.0 / D, 0.0, 0.0) - (mx / D) * dD_dp.transpose());
    J->row(1) = K.fy * (Eigen::RowVector3d(0.0, 1.0 / D, 0.0) - (my / D) * dD_dp.transpose());
  }
  return Eigen::Vector2d(K.fx * mx + K.cx, K.fy * my + K.cy);
}

std::optional<Eigen::Vector3d> unproject(const CameraIntrinsics& K, const Eigen::Vector2d& uv) {
  const double a = K.alpha, b = K.beta;
  const double mx = (uv.x() - K.cx) / K.fx, my = (uv.y() - K.cy) / K.fy;
  const double r2 = mx * mx + my * my;
  const double s = 1.0 - (2.0 * a - 1.0) * b * r2;
  if (!(s >= 0.0)) return std::nullopt;  // alpha > 0.5: outside the image of the valid region
  const double mz = (1.0 - b * a * a * r2) / (a * std::sqrt(s) + 1.0 - a);
  const Eigen::Vector3d v(mx, my, mz);
  if (!inFieldOfView(K, v)) return std::nullopt;
  return v.normalized();
}

}  // namespace dsvio::eucm
