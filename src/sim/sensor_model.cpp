#include "sim/sensor_model.hpp"

#include <algorithm>
#include <cmath>

#include "sim/texture.hpp"

namespace dsvio::sim {
namespace {

constexpr double kKernelRadiusSigmas = 3.0;

}  // namespace

SensorModel::SensorModel(int width, int height, const CameraResponse& response,
                         const SensorLook& look)
    : width_(width), height_(height), response_(response), look_(look) {
  vignetting_.resize(static_cast<size_t>(width) * height);
  const double cx = 0.5 * (width - 1) + response.centre_dx_px;
  const double cy = 0.5 * (height - 1) + response.centre_dy_px;
  const double inv_r2 =
      1.0 / (0.25 * (static_cast<double>(width) * width + static_cast<double>(height) * height));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) * inv_r2;
      const double v = 1.0 + response.vignetting_r2 * r2 + response.vignetting_r4 * r2 * r2;
      vignetting_[static_cast<size_t>(y) * width + x] = static_cast<float>(std::max(v, 0.05));
    }
  }
  if (response.defocus_sigma_px > 0.0) {
    const int radius =
        std::max(1, static_cast<int>(std::ceil(kKernelRadiusSigmas * response.defocus_sigma_px)));
    double sum = 0.0;
    std::vector<double> taps;
    for (int k = 0; k <= radius; ++k) {
      const double w =
          std::exp(-0.5 * k * k / (response.defocus_sigma_px * response.defocus_sigma_px));
      taps.push_back(w);
      sum += k == 0 ? w : 2.0 * w;
    }
    for (double w : taps) kernel_.push_back(static_cast<float>(w / sum));
  }
}

double SensorModel::noiseSigma(double grey, double gain) const {
  return std::sqrt(look_.read_noise * look_.read_noise +
                   look_.shot_grey_per_electron * gain * std::max(grey, 0.0));
}

void SensorModel::defocus(std::vector<float>* image) const {
  if (kernel_.empty()) return;
  const int r = static_cast<int>(kernel_.size()) - 1;
  const int w = width_, h = height_;
  std::vector<float>& tmp = scratch_;
  tmp.resize(image->size());
  const float* in = image->data();
  // Horizontal pass into tmp (edges clamped), then vertical back into the image.
  for (int y = 0; y < h; ++y) {
    const float* row = in + static_cast<size_t>(y) * w;
    float* out = tmp.data() + static_cast<size_t>(y) * w;
    auto clamped = [&](int x) {
      float acc = kernel_[0] * row[x];
      for (int k = 1; k <= r; ++k) {
        acc += kernel_[static_cast<size_t>(k)] *
               (row[std::max(x - k, 0)] + row[std::min(x + k, w - 1)]);
      }
      out[x] = acc;
    };
    // The interior needs no clamping (same operations, in a loop the compiler can vectorize).
    const int x0 = std::min(r, w), x1 = std::max(x0, w - r);
    for (int x = 0; x < x0; ++x) clamped(x);
    for (int x = x0; x < x1; ++x) {
      float acc = kernel_[0] * row[x];
      for (int k = 1; k <= r; ++k)
        acc += kernel_[static_cast<size_t>(k)] * (row[x - k] + row[x + k]);
      out[x] = acc;
    }
    for (int x = x1; x < w; ++x) clamped(x);
  }
  float* dst = image->data();
  for (int y = 0; y < h; ++y) {
    float* out = dst + static_cast<size_t>(y) * w;
    const float* c = tmp.data() + static_cast<size_t>(y) * w;
    for (int x = 0; x < w; ++x) out[x] = kernel_[0] * c[x];
    for (int k = 1; k <= r; ++k) {
      const float* up = tmp.data() + static_cast<size_t>(std::max(y - k, 0)) * w;
      const float* dn = tmp.data() + static_cast<size_t>(std::min(y + k, h - 1)) * w;
      const float wk = kernel_[static_cast<size_t>(k)];
      for (int x = 0; x < w; ++x) out[x] += wk * (up[x] + dn[x]);
    }
  }
}

ImageU8 SensorModel::develop(std::vector<float>* radiance, const ExposureSetting& setting,
                             std::uint64_t noise_key, double noise_scale) const {
  defocus(radiance);
  ImageU8 img;
  img.width = width_;
  img.height = height_;
  const size_t n = static_cast<size_t>(width_) * height_;
  img.pixels.resize(n);
  const float scale = static_cast<float>(255.0 * setting.product() * response_.gain);
  const double ns2 = noise_scale * noise_scale;
  const float read2 = static_cast<float>(ns2 * look_.read_noise * look_.read_noise);
  const float shot = static_cast<float>(ns2 * look_.shot_grey_per_electron * setting.gain);
  const float black = static_cast<float>(response_.black_level);
  // Four 16-bit uniforms per pixel: their centred sum has variance 4/12 · 65536², scaled to σ.
  const float unit = static_cast<float>(std::sqrt(3.0) / 65536.0);
  const std::uint64_t key = hashMix(noise_key ^ 0x2545F4914F6CDD1Dull);
  const float* rad = radiance->data();
  for (size_t i = 0; i < n && i < radiance->size(); ++i) {
    const float signal = std::max(0.0f, scale * vignetting_[i] * rad[i]);
    const float sigma = std::sqrt(read2 + shot * signal);
    const std::uint64_t h = hashMix(key + i * 0x9E3779B97F4A7C15ull);
    const auto sum = static_cast<std::int32_t>((h & 0xFFFF) + ((h >> 16) & 0xFFFF) +
                                               ((h >> 32) & 0xFFFF) + (h >> 48));
    float value = signal + black + sigma * unit * static_cast<float>(sum - 131070);
    value = std::min(255.0f, std::max(0.0f, value));
    img.pixels[i] = static_cast<std::uint8_t>(static_cast<int>(value + 0.5f));
  }
  return img;
}

double meanGrey(const ImageU8& image) {
  if (image.pixels.empty()) return 0.0;
  std::uint64_t sum = 0;
  for (std::uint8_t p : image.pixels) sum += p;
  return static_cast<double>(sum) / static_cast<double>(image.pixels.size());
}

}  // namespace dsvio::sim
