// The image-noise meter: the closed form on synthetic residuals, its window and bounds,
// and in the filter on the simulated world, whose pixel noise is known.
#include "estimator/noise/feature_noise_meter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "sim_runner.hpp"

namespace dsvio::estimator {
namespace {

// rᵀr of `rows` white residuals of standard deviation sigma.
double squaredResidual(std::mt19937_64& rng, double sigma, int rows) {
  std::normal_distribution<double> n(0.0, sigma);
  double s = 0.0;
  for (int i = 0; i < rows; ++i) {
    const double x = n(rng);
    s += x * x;
  }
  return s;
}

// Frames of `features` features of 17 rows each (a track over 5 clones: 4·5 - 3).
void feed(FeatureNoiseMeter* m, std::mt19937_64& rng, double sigma, int frames, int features) {
  for (int f = 0; f < frames; ++f) {
    for (int i = 0; i < features; ++i) m->addFeature(squaredResidual(rng, sigma, 17), 17);
    m->endFrame();
  }
}

FeatureNoiseMeterConfig enabledConfig() {
  FeatureNoiseMeterConfig c;
  c.enabled = true;
  return c;
}

TEST(FeatureNoiseMeter, MeasuresTheWhiteNoiseOfItsResiduals) {
  const FeatureNoiseMeterConfig c = enabledConfig();
  FeatureNoiseMeter m(c, 1.0);
  std::mt19937_64 rng(3);
  feed(&m, rng, 0.5, 60, 30);
  ASSERT_TRUE(m.measuring());
  // 40 frames × 30 features × 17 rows: σ² to ±√(2/20400) ≈ 1 % (1σ).
  EXPECT_NEAR(m.sigma(), 0.5, 0.5 * 0.02);
}

TEST(FeatureNoiseMeter, KeepsTheConfiguredSigmaUntilItHasEnoughRows) {
  FeatureNoiseMeterConfig c = enabledConfig();
  c.min_rows = 300;
  FeatureNoiseMeter m(c, 1.0);
  std::mt19937_64 rng(4);
  feed(&m, rng, 0.5, 1, 17);  // 289 rows
  EXPECT_FALSE(m.measuring());
  EXPECT_EQ(m.sigma2(), 1.0);
  feed(&m, rng, 0.5, 1, 1);  // 306
  EXPECT_TRUE(m.measuring());
  EXPECT_NEAR(m.sigma(), 0.5, 0.05);
}

TEST(FeatureNoiseMeter, FollowsAChangeWithinItsWindow) {
  FeatureNoiseMeterConfig c = enabledConfig();
  c.window_frames = 10;
  FeatureNoiseMeter m(c, 1.0);
  std::mt19937_64 rng(5);
  feed(&m, rng, 0.4, 20, 30);
  EXPECT_NEAR(m.sigma(), 0.4, 0.4 * 0.03);
  feed(&m, rng, 0.8, 5, 30);  // half the window: σ² the mean of both
  EXPECT_NEAR(m.sigma(), std::sqrt(0.5 * (0.16 + 0.64)), 0.03);
  feed(&m, rng, 0.8, 5, 30);  // the old frames have left
  EXPECT_NEAR(m.sigma(), 0.8, 0.8 * 0.03);
  // Frames without features leave the window as it is.
  for (int f = 0; f < 50; ++f) m.endFrame();
  EXPECT_NEAR(m.sigma(), 0.8, 0.8 * 0.03);
}

TEST(FeatureNoiseMeter, StaysWithinItsBoundsAndIgnoresBadInput) {
  FeatureNoiseMeterConfig c = enabledConfig();
  c.min_ratio = 0.25;
  c.max_ratio = 2.0;
  std::mt19937_64 rng(6);
  FeatureNoiseMeter low(c, 1.0), high(c, 1.0);
  feed(&low, rng, 0.01, 20, 30);
  feed(&high, rng, 30.0, 20, 30);
  EXPECT_DOUBLE_EQ(low.sigma(), 0.25);
  EXPECT_DOUBLE_EQ(high.sigma(), 2.0);
  FeatureNoiseMeter m(c, 1.0);
  feed(&m, rng, 0.5, 20, 30);
  const double before = m.sigma2();
  m.addFeature(std::numeric_limits<double>::quiet_NaN(), 17);
  m.addFeature(std::numeric_limits<double>::infinity(), 17);
  m.addFeature(-1.0, 17);
  m.addFeature(1.0, 0);
  m.endFrame();
  EXPECT_EQ(m.sigma2(), before);
}

TEST(FeatureNoiseMeter, DisabledKeepsTheConfiguredSigma) {
  FeatureNoiseMeter m(FeatureNoiseMeterConfig{}, 0.7);
  std::mt19937_64 rng(7);
  feed(&m, rng, 0.1, 50, 30);
  EXPECT_FALSE(m.measuring());
  EXPECT_DOUBLE_EQ(m.sigma(), 0.7);
}

// In the filter on the simulated world (0.5 px pixel noise, 20 s): configured at 1 px, the meter
// finds the noise from above (its σ also holds the clones' error, so it bounds the noise from
// above), and the run is at least as accurate as the one weighing with the wrong 1 px.
TEST(FeatureNoiseMeter, FindsTheSimulatedPixelNoiseInTheFilter) {
  test::SimConfig sc;
  sc.duration_s = 12.0;
  sc.seed = 11;
  const test::SimData sim = test::simulate(sc);
  MsckfConfig wrong = test::configFor(sim);
  wrong.feature_sigma_px = 1.0;
  MsckfConfig measured = wrong;
  measured.feature_noise_from_data.enabled = true;
  const test::RunResult a = test::runOnSim(sim, wrong, test::smallInitialCovariance(), 0);
  const test::RunResult b = test::runOnSim(sim, measured, test::smallInitialCovariance(), 0);
  ASSERT_EQ(a.failed_frames, 0);
  ASSERT_EQ(b.failed_frames, 0);
  EXPECT_DOUBLE_EQ(a.stats.feature_sigma * sc.focal_px, 1.0);
  const double sigma_px = b.stats.feature_sigma * sc.focal_px;
  EXPECT_GE(sigma_px, 0.5 * 0.95);
  EXPECT_LE(sigma_px, 0.5 * 1.3);
  EXPECT_LE(b.ate_rmse_m, a.ate_rmse_m * 1.02);
}

}  // namespace
}  // namespace dsvio::estimator
