#include "sim/calibration_error.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "camera/camera_model.hpp"
#include "core/rotation.hpp"
#include "sim/texture.hpp"

namespace dsvio::sim {
namespace {

// Ranges of the Kalibr-like errors (written - true); magnitudes uniform in [lo, hi].
struct Range {
  double lo, hi;
};
constexpr Range kPixelErrorPx = {0.04, 0.1};  // fx, fy, cx, cy at full resolution
constexpr Range kRadialError = {5e-5, 2e-4};
constexpr Range kTangentialError = {5e-6, 2e-5};
constexpr Range kStereoDeg = {0.008, 0.018}, kStereoMm = {0.05, 0.15};
constexpr Range kCamImuDeg = {0.05, 0.1}, kCamImuMm = {0.5, 1.0};

// Uniform doubles and directions from raw 64-bit draws (no library distribution, whose algorithm
// may change between standard libraries: the same seed gives the same rig everywhere).
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  double magnitude(Range r) { return r.lo + (r.hi - r.lo) * uniform(); }
  double signedMagnitude(Range r) { return (uniform() < 0.5 ? -1.0 : 1.0) * magnitude(r); }
  Eigen::Vector3d direction() {
    const double z = 2.0 * uniform() - 1.0;
    const double phi = 2.0 * M_PI * uniform();
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    return Eigen::Vector3d(s * std::cos(phi), s * std::sin(phi), z);
  }

 private:
  std::mt19937_64 rng_;
};

// A rigid error of the given size: rotation `deg` about a drawn axis, translation `mm` along a
// drawn direction.
Eigen::Isometry3d drawError(Draw& draw, double deg, double mm) {
  const Eigen::Vector3d axis = draw.direction();
  const Eigen::Vector3d dir = draw.direction();
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = expSO3(deg * kDegToRad * axis);
  D.translation() = 1e-3 * mm * dir;
  return D;
}

double angleDeg(const Eigen::Matrix3d& R) { return logSO3(R).norm() / kDegToRad; }

// Pixel differences between the true and the written model of one camera: each pixel of a grid
// unprojected with the truth and projected with the written intrinsics.
void reprojectionDifference(const CameraIntrinsics& truth, const CameraIntrinsics& written,
                            double* rms_px, double* max_px) {
  const CameraModel t(truth), w(written);
  double sum = 0.0, mx = 0.0;
  int n = 0;
  for (int iy = 0; iy <= 8; ++iy) {
    for (int ix = 0; ix <= 8; ++ix) {
      const Eigen::Vector2d uv((truth.width - 1) * ix / 8.0, (truth.height - 1) * iy / 8.0);
      std::optional<Eigen::Vector2d> back;
      if (truth.projection == ProjectionModel::kPinhole) {
        const auto xy = t.pixelToNormalized(uv);
        if (xy) back = w.normalizedToPixel(*xy);
      } else if (const auto b = t.unproject(uv)) {
        back = w.project(*b);  // wide models: corners beyond the normalized plane too
      }
      if (!back) continue;
      const double d = (*back - uv).norm();
      sum += d * d;
      mx = std::max(mx, d);
      ++n;
    }
  }
  *rms_px = n > 0 ? std::sqrt(sum / n) : 0.0;
  *max_px = mx;
}

std::string intrinsicsLine(const char* name, const CameraIntrinsics& K) {
  char buf[320];
  std::snprintf(buf, sizeof buf, "%s: fx=%.9g fy=%.9g cx=%.9g cy=%.9g d=%.9g,%.9g,%.9g,%.9g\n",
                name, K.fx, K.fy, K.cx, K.cy, K.coeffs[0], K.coeffs[1], K.coeffs[2], K.coeffs[3]);
  if (K.projection == ProjectionModel::kPinhole) return buf;
  std::string line(buf);
  line.pop_back();
  char model[160];
  std::snprintf(model, sizeof model, " model=%s xi=%.9g alpha=%.9g beta=%.9g\n",
                toString(K.projection).c_str(), K.xi, K.alpha, K.beta);
  return line + model;
}

std::string poseLine(const char* name, const Eigen::Isometry3d& T) {
  std::string s = name;
  s += ":";
  char buf[40];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      std::snprintf(buf, sizeof buf, " %.12g", T(r, c));
      s += buf;
    }
  }
  return s + "\n";
}

}  // namespace

Status parseDegMm(const std::string& text, const std::string& flag, const std::string& example,
                  double* deg, double* mm) {
  const std::size_t comma = text.find(',');
  const auto number = [](const std::string& s, double* v) {
    char* end = nullptr;
    *v = std::strtod(s.c_str(), &end);
    return !s.empty() && end == s.c_str() + s.size() && std::isfinite(*v) && *v >= 0.0;
  };
  if (comma == std::string::npos || !number(text.substr(0, comma), deg) ||
      !number(text.substr(comma + 1), mm)) {
    return makeError(flag, "'" + text + "' is not DEG,MM (two numbers >= 0, e.g. " + example + ")");
  }
  return Status::ok();
}

Status parseExtrinsicError(const std::string& text, double* deg, double* mm) {
  return parseDegMm(text, "--extrinsic-error", "0.5,2", deg, mm);
}

Expected<RigTruth> drawRigTruth(const StereoRigCalibration& nominal,
                                const CalibrationErrorConfig& c) {
  if (!(std::isfinite(c.extrinsic_error_deg) && std::isfinite(c.extrinsic_error_mm) &&
        c.extrinsic_error_deg >= 0.0 && c.extrinsic_error_mm >= 0.0 && c.extrinsic_error_deg < 90 &&
        c.pixel_scale > 0.0 && std::isfinite(c.pixel_scale))) {
    return makeError("calibration error", "sizes must be finite and not negative");
  }
  RigTruth out;
  out.written = nominal;
  out.written.timeshift_cam_imu_ns = 0;
  out.truth = out.written;
  out.truth.timeshift_cam_imu_ns = c.timeshift_ns;

  Draw draw(hashMix(c.seed ^ 0xCA11B8A7E5ull));
  // Draws happen in a fixed order whatever is enabled, so one seed gives one set of errors.
  double d_intr[2][8];
  for (auto& cam : d_intr) {
    for (int k = 0; k < 4; ++k) cam[k] = c.pixel_scale * draw.signedMagnitude(kPixelErrorPx);
    for (int k = 4; k < 6; ++k) cam[k] = draw.signedMagnitude(kRadialError);
    for (int k = 6; k < 8; ++k) cam[k] = draw.signedMagnitude(kTangentialError);
  }
  const double stereo_deg = draw.magnitude(kStereoDeg), stereo_mm = draw.magnitude(kStereoMm);
  const Eigen::Isometry3d S_drawn = drawError(draw, stereo_deg, stereo_mm);
  const double ci_deg = draw.magnitude(kCamImuDeg), ci_mm = draw.magnitude(kCamImuMm);
  const Eigen::Isometry3d D_drawn = drawError(draw, ci_deg, ci_mm);
  const Eigen::Isometry3d D_fault = drawError(draw, c.extrinsic_error_deg, c.extrinsic_error_mm);

  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d S = c.kalibr_errors ? S_drawn : I;  // stereo: written = S * true (C1)
  const Eigen::Isometry3d D =                                 // cam-IMU: written = true * D (C0)
      c.extrinsic_error_set ? D_fault : (c.kalibr_errors ? D_drawn : I);
  if (c.kalibr_errors) {
    CameraIntrinsics* K[2] = {&out.truth.cam0, &out.truth.cam1};
    for (int cam = 0; cam < 2; ++cam) {
      K[cam]->fx -= d_intr[cam][0];
      K[cam]->fy -= d_intr[cam][1];
      K[cam]->cx -= d_intr[cam][2];
      K[cam]->cy -= d_intr[cam][3];
      if (K[cam]->distortion != DistortionModel::kNone) {
        for (int k = 0; k < 4; ++k) K[cam]->coeffs[k] -= d_intr[cam][4 + k];
      }
    }
  }
  // T_C0toI_t = T_C0toI_w D^-1 and T_C0toC1_t = S^-1 T_C0toC1_w give
  // T_C1toI_t = (T_C0toI_w D^-1 T_C0toI_w^-1) T_C1toI_w S; identities are skipped so that an
  // exact rig stays bit-identical.
  const Eigen::Isometry3d T_C0toC1_w = out.written.T_C0toC1();
  const bool has_D = !D.isApprox(I, 0.0), has_S = !S.isApprox(I, 0.0);
  if (has_D) {
    out.truth.T_C0toI = out.written.T_C0toI * D.inverse();
    out.truth.T_C1toI =
        out.written.T_C0toI * D.inverse() * out.written.T_C0toI.inverse() * out.written.T_C1toI;
  }
  if (has_S) out.truth.T_C1toI = out.truth.T_C1toI * S;
  DSVIO_RETURN_IF_ERROR(validate(out.truth, "simulator true rig"));

  // Notes: sizes as measured between the two rigs (not as drawn), so they check the algebra too.
  const Eigen::Isometry3d E_ci0 = out.truth.T_C0toI.inverse() * out.written.T_C0toI;
  const Eigen::Isometry3d E_ci1 = out.truth.T_C1toI.inverse() * out.written.T_C1toI;
  const Eigen::Isometry3d E_st = T_C0toC1_w * out.truth.T_C0toC1().inverse();
  double rms[2], mx[2];
  reprojectionDifference(out.truth.cam0, out.written.cam0, &rms[0], &mx[0]);
  reprojectionDifference(out.truth.cam1, out.written.cam1, &rms[1], &mx[1]);
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "calibration: %s%s\n"
                "calibration_error_cam0_px: rms=%.4f max=%.4f (true pixel -> written model)\n"
                "calibration_error_cam1_px: rms=%.4f max=%.4f\n"
                "calibration_error_stereo: rotation_deg=%.5f translation_mm=%.4f\n"
                "calibration_error_cam0_imu: rotation_deg=%.5f translation_mm=%.4f\n"
                "calibration_error_cam1_imu: rotation_deg=%.5f translation_mm=%.4f\n"
                "timeshift_cam_imu_true_ms: %.6f (written: 0)\n",
                c.kalibr_errors ? "kalibr-like errors drawn from the seed (written - true)"
                                : "exact (--clean)",
                c.extrinsic_error_set ? "; camera-IMU fault from --extrinsic-error" : "", rms[0],
                mx[0], rms[1], mx[1], angleDeg(E_st.linear()), 1e3 * E_st.translation().norm(),
                angleDeg(E_ci0.linear()), 1e3 * E_ci0.translation().norm(),
                angleDeg(E_ci1.linear()), 1e3 * E_ci1.translation().norm(),
                nsToSec(c.timeshift_ns) * 1e3);
  out.notes = buf;
  out.notes += intrinsicsLine("true_cam0", out.truth.cam0);
  out.notes += intrinsicsLine("true_cam1", out.truth.cam1);
  out.notes += poseLine("true_T_C0toI", out.truth.T_C0toI);
  out.notes += poseLine("true_T_C1toI", out.truth.T_C1toI);
  return out;
}

}  // namespace dsvio::sim
