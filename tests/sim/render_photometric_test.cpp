// Photometric options: the --photometric syntax, brightness schedules, blur sub-frames, and the
// radiance -> 8-bit conversion (gain, rounding, clamping, noise statistics and determinism).
#include <gtest/gtest.h>

#include <cmath>

#include "sim/photometric.hpp"

namespace dsvio::sim {
namespace {

TEST(Photometric, ParsesTheDocumentedSyntax) {
  auto c = parsePhotometric("gain1=1.6,brightness=ramp:0.6,blur=0.005");
  ASSERT_TRUE(c.isOk()) << c.message();
  EXPECT_DOUBLE_EQ(c->gain[0], 1.0);
  EXPECT_DOUBLE_EQ(c->gain[1], 1.6);
  EXPECT_EQ(c->brightness, PhotometricConfig::Brightness::kRamp);
  EXPECT_DOUBLE_EQ(c->brightness_factor, 0.6);
  EXPECT_DOUBLE_EQ(c->blur_exposure_s, 0.005);
  EXPECT_EQ(blurSubframes(*c), 5);
  auto d = parsePhotometric("brightness=step:0.5@2.5,noise=0,blur_samples=3,blur=0.01,gain0=2");
  ASSERT_TRUE(d.isOk()) << d.message();
  EXPECT_EQ(d->brightness, PhotometricConfig::Brightness::kStep);
  EXPECT_DOUBLE_EQ(d->step_at_s, 2.5);
  EXPECT_DOUBLE_EQ(d->noise_sigma, 0.0);
  EXPECT_EQ(blurSubframes(*d), 3);
  EXPECT_DOUBLE_EQ(d->gain[0], 2.0);
  EXPECT_TRUE(parsePhotometric("").isOk());
  EXPECT_EQ(blurSubframes(*parsePhotometric("")), 1);
}

TEST(Photometric, RejectsBadOptionsWithOneLineErrors) {
  for (const char* bad : {"gain2=1", "gain1", "gain1=abc", "gain1=-1", "brightness=ramp:",
                          "brightness=step:0.5", "blur=1", "blur_samples=2.5", "noise=-3", "=4"}) {
    const auto r = parsePhotometric(bad);
    ASSERT_FALSE(r.isOk()) << bad;
    EXPECT_EQ(r.message().find('\n'), std::string::npos);
    EXPECT_EQ(r.message().rfind("--photometric", 0), 0u) << r.message();
  }
}

TEST(Photometric, BrightnessSchedules) {
  PhotometricConfig c;
  EXPECT_DOUBLE_EQ(brightnessFactor(c, 3.0, 10.0), 1.0);
  c.brightness = PhotometricConfig::Brightness::kRamp;
  c.brightness_factor = 0.6;
  EXPECT_DOUBLE_EQ(brightnessFactor(c, 0.0, 10.0), 1.0);
  EXPECT_DOUBLE_EQ(brightnessFactor(c, 5.0, 10.0), 0.8);
  EXPECT_DOUBLE_EQ(brightnessFactor(c, 10.0, 10.0), 0.6);
  c.brightness = PhotometricConfig::Brightness::kStep;
  c.step_at_s = 2.0;
  EXPECT_DOUBLE_EQ(brightnessFactor(c, 1.999, 10.0), 1.0);
  EXPECT_DOUBLE_EQ(brightnessFactor(c, 2.0, 10.0), 0.6);
}

TEST(Photometric, ConversionAppliesGainRoundsAndClamps) {
  const std::vector<float> radiance = {0.0f, 0.1f, 0.5f, 0.9f, 1.5f, -0.2f};
  const ImageU8 img = radianceToImage(radiance, 6, 1, 1.6, 0.0, 0);
  const int expected[] = {0, 41, 204, 255, 255, 0};  // round(255 · 1.6 · r), clamped
  for (int i = 0; i < 6; ++i) EXPECT_EQ(img.pixels[static_cast<size_t>(i)], expected[i]) << i;
}

TEST(Photometric, NoiseHasTheRequestedSpreadAndIsDeterministic) {
  const int w = 400, h = 300;
  const std::vector<float> grey(static_cast<size_t>(w) * h, 0.5f);
  const double sigma = 3.0;
  const ImageU8 a = radianceToImage(grey, w, h, 1.0, sigma, 42);
  const ImageU8 b = radianceToImage(grey, w, h, 1.0, sigma, 42);
  const ImageU8 c = radianceToImage(grey, w, h, 1.0, sigma, 43);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_NE(a.pixels, c.pixels);
  double sum = 0.0, sum2 = 0.0;
  for (std::uint8_t p : a.pixels) {
    const double d = p - 127.5;
    sum += d;
    sum2 += d * d;
  }
  const double n = static_cast<double>(a.pixels.size());
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.05);
  // Rounding adds 1/12 grey level² of variance.
  EXPECT_NEAR(std::sqrt(var), std::sqrt(sigma * sigma + 1.0 / 12.0), 0.05);
}

}  // namespace
}  // namespace dsvio::sim
