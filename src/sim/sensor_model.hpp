// The sensor half of the realistic look (look.hpp): turns the radiance a camera integrated over its
// exposure into the 8-bit image a MT9V034 would give. In order, as light goes:
//   optics: Gaussian defocus (defocus_sigma_px), vignetting 1 + a r² + b r⁴ (r = 1 at the
//           image corner, about an optical centre off the image centre by a few pixels);
//   sensor: signal = 255 · exposure-gain product · response gain · radiance [grey levels], shot
//           noise of variance shot_grey_per_electron · gain · signal and read noise of variance
//           read_noise², black level, rounding, clipping to [0, 255].
// The noise of pixel i is a hash of (noise_key, i) (an Irwin–Hall sum of four uniforms, bounded
// at ±3.5 σ), so any frame can be made on its own and the same key gives the same bytes.
#pragma once

#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "sim/exposure.hpp"
#include "sim/look.hpp"

namespace dsvio::sim {

class SensorModel {
 public:
  SensorModel(int width, int height, const CameraResponse& response, const SensorLook& look);

  int width() const { return width_; }
  int height() const { return height_; }
  // Vignetting factor of pixel (x, y).
  float vignetting(int x, int y) const { return vignetting_[static_cast<size_t>(y) * width_ + x]; }
  // Noise standard deviation [grey levels] of a pixel whose noise-free signal is `grey`.
  double noiseSigma(double grey, double gain) const;

  // The image of `radiance` (width × height; modified: it is defocused in place), with the noise
  // standard deviations × noise_scale.
  ImageU8 develop(std::vector<float>* radiance, const ExposureSetting& setting,
                  std::uint64_t noise_key, double noise_scale = 1.0) const;

 private:
  void defocus(std::vector<float>* image) const;
  int width_, height_;
  CameraResponse response_;
  SensorLook look_;
  std::vector<float> vignetting_;
  std::vector<float> kernel_;  // normalized Gaussian taps, centre first
  mutable std::vector<float> scratch_;
};

// Mean grey level of an image (what the automatic exposure meters).
double meanGrey(const ImageU8& image);

}  // namespace dsvio::sim
