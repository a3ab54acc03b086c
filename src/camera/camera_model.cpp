#include "camera/camera_model.hpp"

#include <algorithm>
#include <cmath>

#include "camera/double_sphere_camera.hpp"
#include "camera/eucm_camera.hpp"
#include "camera/omni_camera.hpp"
#include "camera/pinhole_camera.hpp"

namespace dsvio {
namespace {

// Largest angle from the axis of the valid region z > -w |p|: acos(-w).
double angleOfBound(double w) { return std::acos(std::clamp(-w, -1.0, 1.0)); }

}  // namespace

CameraModel::CameraModel(const CameraIntrinsics& intrinsics) : K_(intrinsics) {
  switch (K_.projection) {
    case ProjectionModel::kPinhole:
      if (K_.distortion == DistortionModel::kEquidistant) {
        max_angle_rad_ = pinhole::equidistantMaxAngle(K_.coeffs);
      }
      break;
    case ProjectionModel::kOmni:
      max_angle_rad_ = angleOfBound(K_.xi <= 1.0 ? K_.xi : 1.0 / K_.xi);
      break;
    case ProjectionModel::kDoubleSphere: {
      const double a = K_.alpha, xi = K_.xi;
      const double w1 = a <= 0.5 ? a / (1.0 - a) : (1.0 - a) / a;
      max_angle_rad_ = angleOfBound((w1 + xi) / std::sqrt(2.0 * w1 * xi + xi * xi + 1.0));
      break;
    }
    case ProjectionModel::kEucm: {
      // z > -w rho with rho = sqrt(beta r² + z²): at angle θ, cos θ > -w sqrt(beta sin²θ + cos²θ).
      const double a = K_.alpha;
      const double w = a <= 0.5 ? a / (1.0 - a) : (1.0 - a) / a;
      const double c2 = w * w * K_.beta / (1.0 + w * w * (K_.beta - 1.0));  // cos²θ at the bound
      max_angle_rad_ = std::acos(-std::sqrt(std::clamp(c2, 0.0, 1.0)));
      break;
    }
  }
}

bool CameraModel::wideEquidistant() const {
  return K_.projection == ProjectionModel::kPinhole &&
         K_.distortion == DistortionModel::kEquidistant;
}

Eigen::Vector2d CameraModel::normalizedToPixel(const Eigen::Vector2d& xy,
                                               Eigen::Matrix2d* J_uv_wrt_xy) const {
  if (K_.projection == ProjectionModel::kPinhole) {
    return pinhole::normalizedToPixel(K_, xy, J_uv_wrt_xy);
  }
  // The wide families hold every point with z > 0, so (x, y, 1) always projects.
  Eigen::Matrix<double, 2, 3> J;
  const auto uv = project(Eigen::Vector3d(xy.x(), xy.y(), 1.0), J_uv_wrt_xy ? &J : nullptr);
  if (J_uv_wrt_xy) *J_uv_wrt_xy = J.leftCols<2>();
  return *uv;
}

std::optional<Eigen::Vector2d> CameraModel::pixelToNormalized(const Eigen::Vector2d& uv) const {
  if (K_.projection == ProjectionModel::kPinhole) {
    const auto xy = pinhole::pixelToNormalized(K_, uv);
    // z of the bearing (x, y, 1) / |(x, y, 1)|, compared squared.
    if (xy && wideEquidistant() && 1.0 < kMinPlaneZ * kMinPlaneZ * (1.0 + xy->squaredNorm())) {
      return std::nullopt;
    }
    return xy;
  }
  const auto b = unproject(uv);
  if (!b || !(b->z() >= kMinPlaneZ)) return std::nullopt;
  return Eigen::Vector2d(b->x() / b->z(), b->y() / b->z());
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p_inC,
                                                    Eigen::Matrix<double, 2, 3>* J_uv_wrt_p,
                                                    double min_depth) const {
  switch (K_.projection) {
    case ProjectionModel::kOmni:
      return omni::project(K_, p_inC, J_uv_wrt_p);
    case ProjectionModel::kDoubleSphere:
      return double_sphere::project(K_, p_inC, J_uv_wrt_p);
    case ProjectionModel::kEucm:
      return eucm::project(K_, p_inC, J_uv_wrt_p);
    case ProjectionModel::kPinhole:
      break;
  }
  const double z = p_inC.z();
  if (!(z > min_depth)) {
    // A fisheye keeps points at and beyond 90° on the angle from the axis.
    if (!wideEquidistant()) return std::nullopt;
    return pinhole::projectEquidistant(K_, p_inC, max_angle_rad_, J_uv_wrt_p);
  }
  const Eigen::Vector2d xy(p_inC.x() / z, p_inC.y() / z);
  Eigen::Matrix2d J_uv_xy;
  const Eigen::Vector2d uv = normalizedToPixel(xy, J_uv_wrt_p ? &J_uv_xy : nullptr);
  if (J_uv_wrt_p) {
    Eigen::Matrix<double, 2, 3> J_xy_p;
    J_xy_p << 1.0 / z, 0.0, -xy.x() / z, 0.0, 1.0 / z, -xy.y() / z;
    *J_uv_wrt_p = J_uv_xy * J_xy_p;
  }
  return uv;
}

std::optional<Eigen::Vector3d> CameraModel::unproject(const Eigen::Vector2d& uv) const {
  switch (K_.projection) {
    case ProjectionModel::kOmni:
      return omni::unproject(K_, uv);
    case ProjectionModel::kDoubleSphere:
      return double_sphere::unproject(K_, uv);
    case ProjectionModel::kEucm:
      return eucm::unproject(K_, uv);
    case ProjectionModel::kPinhole:
      break;
  }
  if (wideEquidistant()) return pinhole::unprojectEquidistant(K_, uv, max_angle_rad_);
  const auto xy = pinhole::pixelToNormalized(K_, uv);
  if (!xy) return std::nullopt;
  return Eigen::Vector3d(xy->x(), xy->y(), 1.0).normalized();
}

std::optional<Eigen::Vector3d> CameraModel::pixelToRay(const Eigen::Vector2d& uv) const {
  // A pinhole lens on its normalized plane (exactly (x, y, 1); a wide pinhole's rays beyond 60°
  // as unit bearings), the wide lenses as unit bearings.
  if (K_.projection == ProjectionModel::kPinhole && !wideEquidistant()) {
    const auto xy = pinhole::pixelToNormalized(K_, uv);
    if (!xy) return std::nullopt;
    return rayFromDirection(Eigen::Vector3d(xy->x(), xy->y(), 1.0));
  }
  return unproject(uv);
}

bool CameraModel::inFieldOfView(const Eigen::Vector3d& p) const {
  switch (K_.projection) {
    case ProjectionModel::kOmni:
      return omni::inFieldOfView(K_, p);
    case ProjectionModel::kDoubleSphere:
      return double_sphere::inFieldOfView(K_, p);
    case ProjectionModel::kEucm:
      return eucm::inFieldOfView(K_, p);
    case ProjectionModel::kPinhole:
      break;
  }
  if (wideEquidistant()) return std::atan2(std::hypot(p.x(), p.y()), p.z()) < max_angle_rad_;
  return p.z() > 0.0;
}

bool CameraModel::inImage(const Eigen::Vector2d& uv, double border_px) const {
  return uv.x() >= border_px && uv.y() >= border_px && uv.x() <= K_.width - 1 - border_px &&
         uv.y() <= K_.height - 1 - border_px;
}

}  // namespace dsvio
