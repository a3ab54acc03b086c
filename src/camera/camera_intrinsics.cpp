#include "camera/camera_intrinsics.hpp"

#include <cmath>

namespace dsvio {

std::optional<ProjectionModel> parseProjectionModel(const std::string& name) {
  if (name == "pinhole") return ProjectionModel::kPinhole;
  if (name == "omni") return ProjectionModel::kOmni;
  if (name == "ds") return ProjectionModel::kDoubleSphere;
  if (name == "eucm") return ProjectionModel::kEucm;
  return std::nullopt;
}

std::string toString(ProjectionModel model) {
  switch (model) {
    case ProjectionModel::kOmni:
      return "omni";
    case ProjectionModel::kDoubleSphere:
      return "ds";
    case ProjectionModel::kEucm:
      return "eucm";
    case ProjectionModel::kPinhole:
      break;
  }
  return "pinhole";
}

int intrinsicsCount(ProjectionModel model) {
  switch (model) {
    case ProjectionModel::kOmni:
      return 5;
    case ProjectionModel::kDoubleSphere:
    case ProjectionModel::kEucm:
      return 6;
    case ProjectionModel::kPinhole:
      break;
  }
  return 4;
}

std::optional<DistortionModel> parseDistortionModel(const std::string& name) {
  if (name == "radtan" || name == "radial-tangential" || name == "plumb_bob") {
    return DistortionModel::kRadtan;
  }
  if (name == "equidistant" || name == "fisheye") return DistortionModel::kEquidistant;
  if (name == "fov") return DistortionModel::kFov;
  if (name == "none") return DistortionModel::kNone;
  return std::nullopt;
}

std::string toString(DistortionModel model) {
  switch (model) {
    case DistortionModel::kRadtan:
      return "radtan";
    case DistortionModel::kEquidistant:
      return "equidistant";
    case DistortionModel::kFov:
      return "fov";
    case DistortionModel::kNone:
      break;
  }
  return "none";
}

std::array<double, 6> kalibrIntrinsics(const CameraIntrinsics& K, int* count) {
  std::array<double, 6> v{};
  int n = 0;
  switch (K.projection) {
    case ProjectionModel::kOmni:
      v[n++] = K.xi;
      break;
    case ProjectionModel::kDoubleSphere:
      v[n++] = K.xi;
      v[n++] = K.alpha;
      break;
    case ProjectionModel::kEucm:
      v[n++] = K.alpha;
      v[n++] = K.beta;
      break;
    case ProjectionModel::kPinhole:
      break;
  }
  for (double f : {K.fx, K.fy, K.cx, K.cy}) v[n++] = f;
  if (count) *count = n;
  return v;
}

void setKalibrIntrinsics(CameraIntrinsics& K, const double* v) {
  switch (K.projection) {
    case ProjectionModel::kOmni:
      K.xi = *v++;
      break;
    case ProjectionModel::kDoubleSphere:
      K.xi = *v++;
      K.alpha = *v++;
      break;
    case ProjectionModel::kEucm:
      K.alpha = *v++;
      K.beta = *v++;
      break;
    case ProjectionModel::kPinhole:
      break;
  }
  K.fx = v[0], K.fy = v[1], K.cx = v[2], K.cy = v[3];
}

namespace {

Status validateFamily(const CameraIntrinsics& K, const std::string& where) {
  const std::string family = toString(K.projection);
  const bool no_distortion = K.distortion == DistortionModel::kNone;
  switch (K.projection) {
    case ProjectionModel::kPinhole:
      return Status::ok();
    case ProjectionModel::kOmni:
      if (!(K.xi >= 0.0)) return makeError(where, "omni xi must be >= 0");
      if (!no_distortion && K.distortion != DistortionModel::kRadtan) {
        return makeError(
            where, "omni camera takes distortion radtan or none, not " + toString(K.distortion));
      }
      return Status::ok();
    case ProjectionModel::kDoubleSphere:
      if (!(K.alpha >= 0.0 && K.alpha <= 1.0))
        return makeError(where, "ds alpha must be in [0, 1]");
      if (!(K.xi > -1.0 && K.xi < 1.0)) return makeError(where, "ds xi must be in (-1, 1)");
      break;
    case ProjectionModel::kEucm:
      if (!(K.alpha >= 0.0 && K.alpha <= 1.0)) {
        return makeError(where, "eucm alpha must be in [0, 1]");
      }
      if (!(K.beta > 0.0)) return makeError(where, "eucm beta must be positive");
      break;
  }
  if (!no_distortion) {
    return makeError(where,
                     family + " camera takes distortion none, not " + toString(K.distortion));
  }
  return Status::ok();
}

}  // namespace

Status validate(const CameraIntrinsics& K, const std::string& where) {
  if (K.width <= 0 || K.height <= 0) {
    return makeError(where, "camera resolution " + std::to_string(K.width) + "x" +
                                std::to_string(K.height) + " is not positive");
  }
  for (double v : {K.fx, K.fy, K.cx, K.cy, K.coeffs[0], K.coeffs[1], K.coeffs[2], K.coeffs[3], K.xi,
                   K.alpha, K.beta}) {
    if (!std::isfinite(v)) return makeError(where, "camera intrinsics or distortion not finite");
  }
  if (K.fx <= 0 || K.fy <= 0) return makeError(where, "focal lengths must be positive");
  if (K.cx < 0 || K.cx > K.width || K.cy < 0 || K.cy > K.height) {
    return makeError(where, "principal point lies outside the image");
  }
  if (K.distortion == DistortionModel::kFov && !(K.coeffs[0] >= 0.0 && K.coeffs[0] < M_PI)) {
    return makeError(where, "fov distortion w must be in [0, pi)");
  }
  return validateFamily(K, where);
}

}  // namespace dsvio
