#include "camera/camera_model.hpp"

#include <Eigen/LU>
#include <cmath>

namespace dsvio {

std::optional<DistortionModel> parseDistortionModel(const std::string& name) {
  if (name == "radtan" || name == "radial-tangential" || name == "plumb_bob") {
    return DistortionModel::kRadtan;
  }
  if (name == "equidistant" || name == "fisheye") return DistortionModel::kEquidistant;
  if (name == "none") return DistortionModel::kNone;
  return std::nullopt;
}

std::string toString(DistortionModel model) {
  switch (model) {
    case DistortionModel::kRadtan:
      return "radtan";
    case DistortionModel::kEquidistant:
      return "equidistant";
    case DistortionModel::kNone:
      break;
  }
  return "none";
}

Status validate(const CameraIntrinsics& K, const std::string& where) {
  if (K.width <= 0 || K.height <= 0) {
    return makeError(where, "camera resolution " + std::to_string(K.width) + "x" +
                                std::to_string(K.height) + " is not positive");
  }
  for (double v : {K.fx, K.fy, K.cx, K.cy, K.coeffs[0], K.coeffs[1], K.coeffs[2], K.coeffs[3]}) {
    if (!std::isfinite(v)) return makeError(where, "camera intrinsics or distortion not finite");
  }
  if (K.fx <= 0 || K.fy <= 0) return makeError(where, "focal lengths must be positive");
  if (K.cx < 0 || K.cx > K.width || K.cy < 0 || K.cy > K.height) {
    return makeError(where, "principal point lies outside the image");
  }
  return Status::ok();
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& xy, Eigen::Matrix2d* J) const {
  const double x = xy.x(), y = xy.y();
  const auto& c = K_.coeffs;
  switch (K_.distortion) {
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
  }
  return xy;
}

Eigen::Vector2d CameraModel::normalizedToPixel(const Eigen::Vector2d& xy,
                                               Eigen::Matrix2d* J_uv_wrt_xy) const {
  Eigen::Matrix2d J_d;
  const Eigen::Vector2d d = distort(xy, J_uv_wrt_xy ? &J_d : nullptr);
  if (J_uv_wrt_xy) {
    J_uv_wrt_xy->row(0) = K_.fx * J_d.row(0);
    J_uv_wrt_xy->row(1) = K_.fy * J_d.row(1);
  }
  return {K_.fx * d.x() + K_.cx, K_.fy * d.y() + K_.cy};
}

std::optional<Eigen::Vector2d> CameraModel::pixelToNormalized(const Eigen::Vector2d& uv) const {
  const Eigen::Vector2d target((uv.x() - K_.cx) / K_.fx, (uv.y() - K_.cy) / K_.fy);
  if (K_.distortion == DistortionModel::kNone) return target;
  Eigen::Vector2d xy = target;
  for (int it = 0; it < 30; ++it) {
    Eigen::Matrix2d J;
    const Eigen::Vector2d r = distort(xy, &J) - target;
    if (r.squaredNorm() < 1e-24) return xy;
    if (std::abs(J.determinant()) < 1e-12) return std::nullopt;
    xy -= J.inverse() * r;
    if (!xy.allFinite()) return std::nullopt;
  }
  if ((distort(xy, nullptr) - target).norm() < 1e-9) return xy;
  return std::nullopt;
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p_inC,
                                                    Eigen::Matrix<double, 2, 3>* J_uv_wrt_p,
                                                    double min_depth) const {
  const double z = p_inC.z();
  if (!(z > min_depth)) return std::nullopt;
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
  const auto xy = pixelToNormalized(uv);
  if (!xy) return std::nullopt;
  return Eigen::Vector3d(xy->x(), xy->y(), 1.0).normalized();
}

bool CameraModel::inImage(const Eigen::Vector2d& uv, double border_px) const {
  return uv.x() >= border_px && uv.y() >= border_px && uv.x() <= K_.width - 1 - border_px &&
         uv.y() <= K_.height - 1 - border_px;
}

}  // namespace dsvio
