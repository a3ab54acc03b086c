#include "camera/omni_camera.hpp"

#include <cmath>

namespace dsvio::omni {

bool inFieldOfView(const CameraIntrinsics& K, const Eigen::Vector3d& p) {
  const double w = K.xi <= 1.0 ? K.xi : 1.0 / K.xi;
  const double rho = p.norm();
  return rho > 0.0 && p.z() > -w * rho;
}

std::optional<Eigen::Vector2d> project(const CameraIntrinsics& K, const Eigen::Vector3d& p,
                                       Eigen::Matrix<double, 2, 3>* J) {
  if (!inFieldOfView(K, p)) return std::nullopt;
  const double rho = p.norm();
  const double D = p.z() + K.xi * rho;
  const Eigen::Vector2d m(p.x() / D, p.y() / D);
  Eigen::Matrix2d J_d;
  const Eigen::Vector2d d = distort(K.distortion, K.coeffs, m, J ? &J_d : nullptr);
  if (J) {
    const Eigen::Vector3d dD_dp = K.xi * p / rho + Eigen::Vector3d::UnitZ();
    Eigen::Matrix<double, 2, 3> J_m;
    J_m << 1.0 / D, 0.0, 0.0, 0.0, 1.0 / D, 0.0;
    J_m -= (m / D) * dD_dp.transpose();
    const Eigen::Matrix<double, 2, 3> J_dp = J_d * J_m;
    J->row(0) = K.fx * J_dp.row(0);
    J->row(1) = K.fy * J_dp.row(1);
  }
  return Eigen::Vector2d(K.fx * d.x() + K.cx, K.fy * d.y() + K.cy);
}

std::optional<Eigen::Vector3d> unproject(const CameraIntrinsics& K, const Eigen::Vector2d& uv) {
  const auto m = undistort(K.distortion, K.coeffs,
                           Eigen::Vector2d((uv.x() - K.cx) / K.fx, (uv.y() - K.cy) / K.fy));
  if (!m) return std::nullopt;
  // Lift onto the unit sphere: the point at distance 1 from the centre on the ray from (0, 0, -xi).
  const double r2 = m->squaredNorm();
  const double disc = 1.0 + (1.0 - K.xi * K.xi) * r2;
  if (!(disc >= 0.0)) return std::nullopt;
  const double f = (K.xi + std::sqrt(disc)) / (1.0 + r2);
  const Eigen::Vector3d b(f * m->x(), f * m->y(), f - K.xi);
  if (!inFieldOfView(K, b)) return std::nullopt;
  return b.normalized();
}

}  // namespace dsvio::omni
