// Photometric effects of the simulated cameras and the radiance -> 8-bit conversion: a per-camera
// gain/exposure factor (EuRoC V2_03's right camera is much brighter than the left), a global
// brightness change over time (ramp or step), optional motion blur (sub-frames averaged over the
// exposure) and additive, approximately Gaussian sensor noise from a counter-based hash, so that
// any frame can be generated on its own and the same seed gives the same bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::sim {

struct PhotometricConfig {
  double gain[2] = {1.0, 1.0};  // exposure × gain factor of cam0 / cam1
  enum class Brightness { kConstant, kRamp, kStep };
  Brightness brightness = Brightness::kConstant;
  double brightness_factor = 1.0;  // constant: the factor; ramp: reached at the end; step: after
  double step_at_s = 0.0;          // step time, seconds after the first frame
  double blur_exposure_s = 0.0;    // motion blur: exposure time (0 = none)
  int blur_samples = 0;            // sub-frames averaged with blur (0 = automatic)
  double noise_sigma = 2.0;        // sensor noise standard deviation [grey levels]
};

// Parses "key=value,key=value": gain0=F, gain1=F, brightness=F | ramp:F | step:F@T,
// blur=SECONDS, blur_samples=N, noise=SIGMA. An empty string is the default configuration.
Expected<PhotometricConfig> parsePhotometric(const std::string& text);

// The syntax above as help text for the command line.
std::string photometricHelp();

// Global brightness factor at t_s seconds after the first frame of a duration_s long sequence.
double brightnessFactor(const PhotometricConfig& config, double t_s, double duration_s);

// Sub-frames to average per image: 1 without blur, else blur_samples or one per millisecond of
// exposure (at least 2, at most 16).
int blurSubframes(const PhotometricConfig& config);

// 8-bit image from radiance: round(255 · scale · radiance + noise), clamped to [0, 255]. The noise
// (standard deviation noise_sigma grey levels; an Irwin–Hall sum of four uniforms, so it is
// bounded at ±3.5 σ) of pixel i is a hash of (noise_key, i).
ImageU8 radianceToImage(const std::vector<float>& radiance, int width, int height, double scale,
                        double noise_sigma, std::uint64_t noise_key);

}  // namespace dsvio::sim
