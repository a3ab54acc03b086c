#include "camera/distortion.hpp"

#include <Eigen/LU>
#include <cmath>

namespace dsvio {

int distortionCoeffCount(DistortionModel model) {
  switch (model) {
    case DistortionModel::kRadtan:
    case DistortionModel::kEquidistant:
      return 4;
    case DistortionModel::kFov:
      return 1;
    case DistortionModel::kNone:
      break;
  }
  return 0;
}

namespace {

// Devernay-Faugeras: r_d = atan(2 r tan(w/2)) / w. Below these limits the scale is taken at its
// limit, as Kalibr does, so w -> 0 is no distortion and r -> 0 is smooth.
constexpr double kFovSmallW2 = 1e-5;
constexpr double kFovSmallR2 = 1e-10;

Eigen::Vector2d distortFov(double w, const Eigen::Vector2d& xy, Eigen::Matrix2d* J) {
  if (w * w < kFovSmallW2) {
    if (J) J->setIdentity();
    return xy;
  }
  const double t2 = 2.0 * std::tan(0.5 * w);
  const double r2 = xy.squaredNorm();
  if (r2 < kFovSmallR2) {  // scale -> t2/w, its derivative in r -> 0
    const double s = t2 / w;
    if (J) *J = s * Eigen::Matrix2d::Identity();
    return s * xy;
  }
  const double r = std::sqrt(r2);
  const double a = std::atan(t2 * r);
  const double s = a / (w * r);
  if (J) {
    const double da_dr = t2 / (1.0 + t2 * t2 * r2);
    const double ds_dr = (da_dr * r - a) / (w * r2);
    *J = s * Eigen::Matrix2d::Identity() + (ds_dr / r) * xy * xy.transpose();
  }
  return s * xy;
}

std::optional<Eigen::Vector2d> undistortFov(double w, const Eigen::Vector2d& xy_d) {
  if (w * w < kFovSmallW2) return xy_d;
  const double t2 = 2.0 * std::tan(0.5 * w);
  const double rd = xy_d.norm();
  if (rd * rd < kFovSmallR2) return Eigen::Vector2d((w / t2) * xy_d);
  if (!(rd * w < 0.5 * M_PI)) return std::nullopt;  // beyond the model's 90° of distorted angle
  const double ru = std::tan(rd * w) / t2;
  return Eigen::Vector2d((ru / rd) * xy_d);
}

}  // namespace

Eigen::Vector2d distort(DistortionModel model, const std::array<double, 4>& c,
                        const Eigen::Vector2d& xy, Eigen::Matrix2d* J) {
  const double x = xy.x(), y = xy.y();
  switch (model) {
    case DistortionModel::kNone:
      if (J) J->setIdentity();
      return xy;
    case DistortionModel::kRadtan: {
      const double k1 = c[0], k2 = c[1], p1 = c[2], p2 = c[3];
      const double r2 = x * x + y * y;
      const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
      const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
      const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
      if (J) {
        const double dradial_dr2 = k1 + 2.0 * k2 * r2;  // d(radial)/d(r²)
        (*J)(0, 0) = radial + 2.0 * x * x * dradial_dr2 + 2.0 * p1 * y + 6.0 * p2 * x;
        (*J)(0, 1) = 2.0 * x * y * dradial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
        (*J)(1, 0) = (*J)(0, 1);
        (*J)(1, 1) = radial + 2.0 * y * y * dradial_dr2 + 6.0 * p1 * y + 2.0 * p2 * x;
      }
      return {xd, yd};
    }
    case DistortionModel::kEquidistant: {
      const double r = std::hypot(x, y);
      if (r < 1e-10) {  // scale -> 1 and its derivative -> 0 at the optical axis
        if (J) J->setIdentity();
        return xy;
      }
      const double th = std::atan(r);
      const double th2 = th * th;
      const double poly = 1.0 + th2 * (c[0] + th2 * (c[1] + th2 * (c[2] + th2 * c[3])));
      const double thd = th * poly;
      const double scale = thd / r;
      if (J) {
        const double dthd_dth =
            1.0 + th2 * (3.0 * c[0] + th2 * (5.0 * c[1] + th2 * (7.0 * c[2] + th2 * 9.0 * c[3])));
        const double dthd_dr = dthd_dth / (1.0 + r * r);
        const double dscale_dr = (dthd_dr * r - thd) / (r * r);
        const Eigen::Vector2d dr_dxy(x / r, y / r);
        *J = scale * Eigen::Matrix2d::Identity() + dscale_dr * xy * dr_dxy.transpose();
      }
      return scale * xy;
    }
    case DistortionModel::kFov:
      return distortFov(c[0], xy, J);
  }
  return xy;
}

std::optional<Eigen::Vector2d> undistort(DistortionModel model, const std::array<double, 4>& c,
                                         const Eigen::Vector2d& target) {
  if (model == DistortionModel::kNone) return target;
  if (model == DistortionModel::kFov) return undistortFov(c[0], target);
  Eigen::Vector2d xy = target;
  for (int it = 0; it < 30; ++it) {
    Eigen::Matrix2d J;
    const Eigen::Vector2d r = distort(model, c, xy, &J) - target;
    if (r.squaredNorm() < 1e-24) return xy;
    if (std::abs(J.determinant()) < 1e-12) return std::nullopt;
    xy -= J.inverse() * r;
    if (!xy.allFinite()) return std::nullopt;
  }
  if ((distort(model, c, xy, nullptr) - target).norm() < 1e-9) return xy;
  return std::nullopt;
}

}  // namespace dsvio
