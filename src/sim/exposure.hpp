// Exposure of the realistic look (look.hpp): automatic exposure and gain per camera, and the
// sub-frames that integrate an image over its exposure time along the trajectory (motion blur).
//
// Brightness model: a pixel of radiance L (about [0, 1] for lit surfaces) reads
// 255 · L · (exposure / reference_exposure) · gain grey levels before vignetting and noise, so the
// automatic exposure works on one number, the exposure-gain product P = exposure / reference ·
// gain. It is a controller in log P on the previous frame's mean grey level, as a real sensor's
// AEC/AGC: it lags a frame, it is fooled by saturated lamps, it spends exposure before gain (long
// exposures blur, high gains are noisy), and it has a dead band: within ae_tolerance of the target
// nothing changes, outside it one frame corrects ae_rate of the error, so brightness steps from
// one frame to the next as on real cameras (brightness constancy, which KLT assumes, breaks).
#pragma once

#include <vector>

#include "core/time.hpp"
#include "sim/look.hpp"

namespace dsvio::sim {

struct ExposureSetting {
  double exposure_s = 0.0;
  double gain = 1.0;
  double product() const;  // exposure / reference · gain (set by AutoExposure)
  double reference_exposure_s = 1.0;
};

class AutoExposure {
 public:
  explicit AutoExposure(const SensorLook& look) : look_(look) {}
  // Sets the product that maps a mean radiance to the target at once (the camera ran before the
  // sequence started); mean_radiance <= 0 leaves the longest exposure at the highest gain.
  void settle(double mean_radiance);
  // Corrects by the frame just taken, whose mean grey level was measured_grey (0..255).
  void update(double measured_grey);
  ExposureSetting setting() const;
  double product() const { return product_; }

 private:
  double clampProduct(double p) const;
  SensorLook look_;
  double product_ = 1.0;
};

// Times and weights of the sub-frames of one exposure centred at t_ns: the exposure interval cut
// into n equal parts, each rendered at its midpoint (weight 1/n). n is the image motion over the
// exposure (rotation at focal_px, translation at a 1 m depth) over max_blur_step_px, rounded up,
// within [1, max_subframes].
struct Subframes {
  std::vector<TimeNs> t_ns;
  float weight = 1.0f;
};
Subframes planSubframes(TimeNs t_ns, double exposure_s, double rotation_rad, double translation_m,
                        double focal_px, const SensorLook& look);

}  // namespace dsvio::sim
