// The numbers that describe one camera, as a Kalibr camchain holds them: resolution, projection
// family (pinhole, omni/Mei, double sphere, extended unified) with its parameters, focal lengths
// and principal point, and the distortion the pinhole and omni families apply on their normalized
// plane. CameraModel (camera_model.hpp) projects and unprojects through them.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "camera/distortion.hpp"
#include "core/status.hpp"

namespace dsvio {

// Kalibr's camera_model: pinhole, omni (Mei: xi), ds (double sphere: xi, alpha), eucm (extended
// unified: alpha, beta).
enum class ProjectionModel { kPinhole, kOmni, kDoubleSphere, kEucm };

std::optional<ProjectionModel> parseProjectionModel(const std::string& name);
std::string toString(ProjectionModel model);  // Kalibr's spelling: "pinhole", "omni", "ds", "eucm"
// Number of Kalibr `intrinsics` values: 4 (fx fy cx cy) plus the family's own parameters.
int intrinsicsCount(ProjectionModel model);

// "radtan"/"radial-tangential"/"plumb_bob" -> kRadtan, "equidistant"/"fisheye" -> kEquidistant,
// "fov" -> kFov, "none" -> kNone.
std::optional<DistortionModel> parseDistortionModel(const std::string& name);
std::string toString(DistortionModel model);  // Kalibr's spelling: "radtan", "equidistant", ...

struct CameraIntrinsics {
  int width = 0;   // [px]
  int height = 0;  // [px]
  double fx = 0, fy = 0, cx = 0, cy = 0;
  DistortionModel distortion = DistortionModel::kNone;
  std::array<double, 4> coeffs{};  // radtan: k1 k2 p1 p2; equidistant: k1..k4; fov: w
  ProjectionModel projection = ProjectionModel::kPinhole;
  double xi = 0.0;     // omni, ds: the unit sphere's offset along the axis
  double alpha = 0.0;  // ds, eucm: weight of the second sphere / the ellipsoid
  double beta = 1.0;   // eucm: the ellipsoid's shape (1 = a sphere, the unified model)
};

// Kalibr's `intrinsics` list of the family: [xi] [alpha] [beta] fx fy cx cy in Kalibr's order.
std::array<double, 6> kalibrIntrinsics(const CameraIntrinsics& K, int* count);
// Sets the family's parameters and fx fy cx cy from Kalibr's list (of intrinsicsCount values).
void setKalibrIntrinsics(CameraIntrinsics& K, const double* values);

// Checks finiteness, positive size and focal lengths, principal point inside the image, the
// family's parameter ranges and a distortion the family supports (ds, eucm: none; omni: radtan or
// none).
Status validate(const CameraIntrinsics& intrinsics, const std::string& where);

}  // namespace dsvio
