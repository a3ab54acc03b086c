#include "sim/photometric.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "sim/texture.hpp"

namespace dsvio::sim {
namespace {

const char* kWhere = "--photometric";

// Strict number parsing: the whole text must be a finite number.
bool parseNumber(const std::string& text, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

Status badValue(const std::string& key, const std::string& value, const std::string& expected) {
  return makeError(kWhere, "bad value '" + value + "' for " + key + " (expected " + expected + ")");
}

Status parseBrightness(const std::string& value, PhotometricConfig* c) {
  const std::string expected = "F, ramp:F or step:F@SECONDS with 0 < F <= 10";
  double f = 0.0;
  if (value.rfind("ramp:", 0) == 0) {
    c->brightness = PhotometricConfig::Brightness::kRamp;
    if (!parseNumber(value.substr(5), &f)) return badValue("brightness", value, expected);
  } else if (value.rfind("step:", 0) == 0) {
    c->brightness = PhotometricConfig::Brightness::kStep;
    const std::string rest = value.substr(5);
    const size_t at = rest.find('@');
    if (at == std::string::npos || !parseNumber(rest.substr(0, at), &f) ||
        !parseNumber(rest.substr(at + 1), &c->step_at_s) || c->step_at_s < 0.0) {
      return badValue("brightness", value, expected);
    }
  } else {
    c->brightness = PhotometricConfig::Brightness::kConstant;
    if (!parseNumber(value, &f)) return badValue("brightness", value, expected);
  }
  if (!(f > 0.0 && f <= 10.0)) return badValue("brightness", value, expected);
  c->brightness_factor = f;
  return Status::ok();
}

Status parseEntry(const std::string& key, const std::string& value, PhotometricConfig* c) {
  double x = 0.0;
  if (key == "gain0" || key == "gain1") {
    if (!parseNumber(value, &x) || !(x > 0.0 && x <= 20.0)) {
      return badValue(key, value, "a factor in (0, 20]");
    }
    c->gain[key == "gain0" ? 0 : 1] = x;
  } else if (key == "brightness") {
    return parseBrightness(value, c);
  } else if (key == "blur") {
    if (!parseNumber(value, &x) || !(x >= 0.0 && x <= 0.05)) {
      return badValue(key, value, "an exposure in [0, 0.05] s");
    }
    c->blur_exposure_s = x;
  } else if (key == "blur_samples") {
    if (!parseNumber(value, &x) || x != std::floor(x) || !(x >= 1 && x <= 64)) {
      return badValue(key, value, "an integer in [1, 64]");
    }
    c->blur_samples = static_cast<int>(x);
  } else if (key == "noise") {
    if (!parseNumber(value, &x) || !(x >= 0.0 && x <= 50.0)) {
      return badValue(key, value, "a standard deviation in [0, 50] grey levels");
    }
    c->noise_sigma = x;
  } else {
    return makeError(kWhere, "unknown option '" + key +
                                 "' (known: gain0, gain1, brightness, blur, blur_samples, noise)");
  }
  return Status::ok();
}

}  // namespace

Expected<PhotometricConfig> parsePhotometric(const std::string& text) {
  PhotometricConfig c;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      return makeError(kWhere, "'" + item + "' is not of the form key=value");
    }
    DSVIO_RETURN_IF_ERROR(parseEntry(item.substr(0, eq), item.substr(eq + 1), &c));
  }
  return c;
}

std::string photometricHelp() {
  return "Comma-separated key=value list:\n"
         "  gain0=F, gain1=F   exposure x gain factor of the left / right camera (default 1;\n"
         "                     gain1=1.6 mimics EuRoC V2_03's over-exposed right camera)\n"
         "  brightness=F       global brightness factor; ramp:F goes linearly from 1 to F over\n"
         "                     the sequence; step:F@T switches to F at T seconds\n"
         "  blur=S             motion blur: average sub-frames over an exposure of S seconds\n"
         "                     (realistic look: a fixed exposure; automatic gain only)\n"
         "  blur_samples=N     sub-frames per image with blur (default: one per ms, 2..16;\n"
         "                     realistic look: as the motion over the exposure needs, 1..6)\n"
         "  noise=SIGMA        sensor noise standard deviation in grey levels (default 2;\n"
         "                     realistic look: shot and read noise scaled by SIGMA / 2)\n"
         "  e.g. gain1=1.6,brightness=ramp:0.6,blur=0.005";
}

double brightnessFactor(const PhotometricConfig& c, double t_s, double duration_s) {
  switch (c.brightness) {
    case PhotometricConfig::Brightness::kConstant:
      return c.brightness_factor;
    case PhotometricConfig::Brightness::kRamp: {
      const double s = duration_s > 0.0 ? std::clamp(t_s / duration_s, 0.0, 1.0) : 0.0;
      return 1.0 + (c.brightness_factor - 1.0) * s;
    }
    case PhotometricConfig::Brightness::kStep:
      return t_s >= c.step_at_s ? c.brightness_factor : 1.0;
  }
  return 1.0;
}

int blurSubframes(const PhotometricConfig& c) {
  if (!(c.blur_exposure_s > 0.0)) return 1;
  if (c.blur_samples > 0) return c.blur_samples;
  return std::clamp(static_cast<int>(std::ceil(c.blur_exposure_s * 1000.0)), 2, 16);
}

ImageU8 radianceToImage(const std::vector<float>& radiance, int width, int height, double scale,
                        double noise_sigma, std::uint64_t noise_key) {
  ImageU8 img;
  img.width = width;
  img.height = height;
  const size_t n = static_cast<size_t>(width) * height;
  img.pixels.resize(n);
  const float gain = static_cast<float>(255.0 * scale);
  // Four 16-bit uniforms per pixel: their centred sum has variance 4/12, scaled to sigma.
  const float noise_scale = static_cast<float>(noise_sigma * std::sqrt(3.0) / 65536.0);
  const std::uint64_t key = hashMix(noise_key ^ 0xA0761D6478BD642Full);
  for (size_t i = 0; i < n && i < radiance.size(); ++i) {
    float value = gain * radiance[i];
    if (noise_sigma > 0.0) {
      const std::uint64_t h = hashMix(key + i * 0x9E3779B97F4A7C15ull);
      const auto sum = static_cast<std::int32_t>((h & 0xFFFF) + ((h >> 16) & 0xFFFF) +
                                                 ((h >> 32) & 0xFFFF) + (h >> 48));
      value += noise_scale * static_cast<float>(sum - 131070);
    }
    value = std::min(255.0f, std::max(0.0f, value));
    img.pixels[i] = static_cast<std::uint8_t>(static_cast<int>(value + 0.5f));
  }
  return img;
}

}  // namespace dsvio::sim
