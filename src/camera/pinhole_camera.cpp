#include "camera/pinhole_camera.hpp"

#include <cmath>

namespace dsvio::pinhole {
namespace {

double thetaD(const std::array<double, 4>& k, double th) {
  const double th2 = th * th;
  return th * (1.0 + th2 * (k[0] + th2 * (k[1] + th2 * (k[2] + th2 * k[3]))));
}

double dThetaD(const std::array<double, 4>& k, double th) {
  const double th2 = th * th;
  return 1.0 + th2 * (3.0 * k[0] + th2 * (5.0 * k[1] + th2 * (7.0 * k[2] + th2 * 9.0 * k[3])));
}

}  // namespace

Eigen::Vector2d normalizedToPixel(const CameraIntrinsics& K, const Eigen::Vector2d& xy,
                                  Eigen::Matrix2d* J_uv_wrt_xy) {
  Eigen::Matrix2d J_d;
  const Eigen::Vector2d d = distort(K.distortion, K.coeffs, xy, J_uv_wrt_xy ? &J_d : nullptr);
  if (J_uv_wrt_xy) {
    J_uv_wrt_xy->row(0) = K.fx * J_d.row(0);
    J_uv_wrt_xy->row(1) = K.fy * J_d.row(1);
  }
  return {K.fx * d.x() + K.cx, K.fy * d.y() + K.cy};
}

std::optional<Eigen::Vector2d> pixelToNormalized(const CameraIntrinsics& K,
                                                 const Eigen::Vector2d& uv) {
  const Eigen::Vector2d target((uv.x() - K.cx) / K.fx, (uv.y() - K.cy) / K.fy);
  return undistort(K.distortion, K.coeffs, target);
}

double equidistantMaxAngle(const std::array<double, 4>& k) {
  // Scan for the first turning point of θ_d, then bisect it; a monotone model keeps all of [0, π].
  constexpr int kSteps = 1000;
  double lo = 0.0;
  for (int i = 1; i <= kSteps; ++i) {
    const double th = M_PI * i / kSteps;
    if (!(dThetaD(k, th) > 0.0)) {
      double hi = th;
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi);
        (dThetaD(k, mid) > 0.0 ? lo : hi) = mid;
      }
      return lo;
    }
    lo = th;
  }
  return M_PI;
}

std::optional<Eigen::Vector2d> projectEquidistant(const CameraIntrinsics& K,
                                                  const Eigen::Vector3d& p, double theta_max,
                                                  Eigen::Matrix<double, 2, 3>* J) {
  const double x = p.x(), y = p.y(), z = p.z();
  const double r2 = x * x + y * y;
  const double r = std::sqrt(r2);
  if (!(r > 1e-12 * std::abs(z)) || !(r > 0.0)) return std::nullopt;  // on the axis: use the plane
  const double th = std::atan2(r, z);
  if (!(th < theta_max)) return std::nullopt;
  const double thd = thetaD(K.coeffs, th);
  const double s = thd / r;  // pixel offset / focal length = s * (x, y)
  if (J) {
    const double rho2 = r2 + z * z;
    const Eigen::Vector3d dr_dp(x / r, y / r, 0.0);
    const Eigen::Vector3d dth_dp(z * x / (r * rho2), z * y / (r * rho2), -r / rho2);
    const Eigen::Vector3d ds_dp = (dThetaD(K.coeffs, th) * dth_dp * r - thd * dr_dp) / r2;
    Eigen::Matrix<double, 2, 3> J_d;
    J_d << s, 0.0, 0.0, 0.0, s, 0.0;
    J_d += Eigen::Vector2d(x, y) * ds_dp.transpose();
    J->row(0) = K.fx * J_d.row(0);
    J->row(1) = K.fy * J_d.row(1);
  }
  return Eigen::Vector2d(K.fx * s * x + K.cx, K.fy * s * y + K.cy);
}

std::optional<Eigen::Vector3d> unprojectEquidistant(const CameraIntrinsics& K,
                                                    const Eigen::Vector2d& uv, double theta_max) {
  const Eigen::Vector2d m((uv.x() - K.cx) / K.fx, (uv.y() - K.cy) / K.fy);
  const double thd = m.norm();
  if (thd < 1e-10) return Eigen::Vector3d(m.x(), m.y(), 1.0).normalized();
  if (!(thd < thetaD(K.coeffs, theta_max))) return std::nullopt;
  // Newton on θ_d(θ) = thd inside the monotone bracket [0, theta_max], bisecting when it leaves.
  double lo = 0.0, hi = theta_max, th = std::min(thd, theta_max);
  for (int it = 0; it < 60; ++it) {
    const double f = thetaD(K.coeffs, th) - thd;
    if (std::abs(f) < 1e-15) break;
    (f > 0.0 ? hi : lo) = th;
    const double next = th - f / dThetaD(K.coeffs, th);
    th = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
  }
  const double sin_th = std::sin(th);
  return Eigen::Vector3d(sin_th * m.x() / thd, sin_th * m.y() / thd, std::cos(th));
}

}  // namespace dsvio::pinhole
