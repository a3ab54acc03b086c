#include "sim/exposure.hpp"

#include <algorithm>
#include <cmath>

namespace dsvio::sim {
namespace {

constexpr double kMaxStepFactor = 4.0;  // per-frame AE change at most this factor either way
constexpr double kNearDepth_m = 1.0;    // depth of the translation blur estimate

}  // namespace

double ExposureSetting::product() const { return exposure_s / reference_exposure_s * gain; }

double AutoExposure::clampProduct(double p) const {
  const double lo = look_.min_exposure_s / look_.reference_exposure_s;
  const double hi = look_.max_exposure_s / look_.reference_exposure_s * look_.max_gain;
  return std::clamp(p, lo, hi);
}

void AutoExposure::settle(double mean_radiance) {
  product_ = mean_radiance > 0.0 ? clampProduct(look_.target_grey / (255.0 * mean_radiance))
                                 : clampProduct(1e30);
}

void AutoExposure::update(double measured_grey) {
  const double ratio = look_.target_grey / std::max(measured_grey, 0.5);
  if (std::abs(std::log(ratio)) <= std::log1p(look_.ae_tolerance)) return;  // within the band
  const double step =
      std::clamp(std::pow(ratio, look_.ae_rate), 1.0 / kMaxStepFactor, kMaxStepFactor);
  product_ = clampProduct(product_ * step);
}

ExposureSetting AutoExposure::setting() const {
  ExposureSetting s;
  s.reference_exposure_s = look_.reference_exposure_s;
  const double wanted_s = product_ * look_.reference_exposure_s;
  s.exposure_s = std::clamp(wanted_s, look_.min_exposure_s, look_.max_exposure_s);
  s.gain = std::clamp(wanted_s / s.exposure_s, 1.0, look_.max_gain);
  return s;
}

Subframes planSubframes(TimeNs t_ns, double exposure_s, double rotation_rad, double translation_m,
                        double focal_px, const SensorLook& look) {
  const double motion_px = focal_px * (std::abs(rotation_rad) + translation_m / kNearDepth_m);
  const int n = std::clamp(static_cast<int>(std::ceil(motion_px / look.max_blur_step_px)), 1,
                           std::max(1, look.max_subframes));
  Subframes s;
  s.weight = 1.0f / static_cast<float>(n);
  const double exposure_ns = exposure_s * 1e9;
  for (int i = 0; i < n; ++i) {
    const double offset = n == 1 ? 0.0 : exposure_ns * ((i + 0.5) / n - 0.5);
    s.t_ns.push_back(t_ns + static_cast<TimeNs>(std::llround(offset)));
  }
  return s;
}

}  // namespace dsvio::sim
