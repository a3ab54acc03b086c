// The IMU noise meter against closed forms: white noise of a known continuous density on top of a
// smooth motion must come back as that density; the datasheet floor, gaps and the sliding window.
#include "estimator/imu_noise_meter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimator/msckf_estimator.hpp"

namespace dsvio::estimator {
namespace {

constexpr double kRateHz = 200.0;

// A smooth motion (sinusoids of a MAV's bandwidth, rates of several rad/s and 10 m/s²) plus white
// noise of continuous densities sg, sa: per sample σ = density·√rate.
class Stream {
 public:
  Stream(double sg, double sa, unsigned seed, double motion = 1.0)
      : sg_(sg), sa_(sa), motion_(motion), rng_(seed) {}
  void setDensities(double sg, double sa) {
    sg_ = sg;
    sa_ = sa;
  }
  ImuSample at(int k) {
    const double t = k / kRateHz;
    ImuSample s;
    s.t_ns = secToNs(t);
    const double sq = std::sqrt(kRateHz);
    for (int i = 0; i < 3; ++i) {
      const double f = 0.7 + 0.6 * i;  // Hz
      s.w_radps[i] = motion_ * 3.0 * std::sin(2.0 * M_PI * f * t + i) + sg_ * sq * normal_(rng_);
      s.a_mps2[i] = motion_ * 10.0 * std::cos(2.0 * M_PI * f * t) + (i == 2 ? 9.81 : 0.0) +
                    sa_ * sq * normal_(rng_);
    }
    return s;
  }

 private:
  double sg_, sa_, motion_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

ImuNoiseMeterConfig enabledConfig(double window_s) {
  ImuNoiseMeterConfig c;
  c.enabled = true;
  c.window_s = window_s;
  return c;
}

TEST(ImuNoiseMeter, RecoversTheDensityUnderMotion) {
  const double sg = 3e-3, sa = 0.05;  // EuRoC V1_03-like: ~20x the ADIS16448 datasheet
  ImuNoiseMeter meter(enabledConfig(10.0));
  Stream stream(sg, sa, 7);
  // First differences would read the motion as noise: 3 rad/s at 1.9 Hz changes by 0.18 rad/s per
  // sample, against σ√2 = 0.06 rad/s of noise; so this test fails for a first-difference meter.
  for (int k = 0; k <= 10 * 200; ++k) meter.add(stream.at(k));
  double g = 0, a = 0;
  ASSERT_TRUE(meter.measured(&g, &a));
  // 2000 terms x 3 axes: σ within about ±1.3 % (1σ); 4 % is 3σ.
  EXPECT_NEAR(g / sg, 1.0, 0.04);
  EXPECT_NEAR(a / sa, 1.0, 0.04);
}

TEST(ImuNoiseMeter, NeverBelowTheDatasheetAndNothingBeforeMinSpan) {
  ImuNoise datasheet;  // ADIS16448
  ImuNoiseMeter meter(enabledConfig(2.0));
  // At rest: below the datasheet level even a gentle motion's s'' h² would dominate.
  Stream stream(0.3 * datasheet.gyro_noise_density, 0.3 * datasheet.accel_noise_density, 3, 0.0);
  for (int k = 0; k < 50; ++k) meter.add(stream.at(k));  // 0.25 s < min_span_s
  double g = 0, a = 0;
  EXPECT_FALSE(meter.measured(&g, &a));
  for (int k = 50; k < 400; ++k) meter.add(stream.at(k));
  ASSERT_TRUE(meter.measured(&g, &a));
  EXPECT_LT(g, 0.5 * datasheet.gyro_noise_density);
  const ImuNoise e = meter.effective(datasheet);
  EXPECT_EQ(e.gyro_noise_density, datasheet.gyro_noise_density);
  EXPECT_EQ(e.accel_noise_density, datasheet.accel_noise_density);
  EXPECT_EQ(e.gyro_random_walk, datasheet.gyro_random_walk);
  // Disabled: always the datasheet's.
  ImuNoiseMeter off;
  Stream loud(1e-2, 0.1, 3);
  for (int k = 0; k < 400; ++k) off.add(loud.at(k));
  EXPECT_EQ(off.effective(datasheet).gyro_noise_density, datasheet.gyro_noise_density);
}

TEST(ImuNoiseMeter, GapsAreNotNoise) {
  const double sg = 2e-3, sa = 0.03;
  ImuNoiseMeter meter(enabledConfig(20.0));
  Stream stream(sg, sa, 11);
  // Every 50th sample dropped: the motion over a double interval would otherwise leak in.
  for (int k = 0; k <= 20 * 200; ++k) {
    if (k % 50 == 25) continue;
    meter.add(stream.at(k));
  }
  double g = 0, a = 0;
  ASSERT_TRUE(meter.measured(&g, &a));
  EXPECT_NEAR(g / sg, 1.0, 0.04);
  EXPECT_NEAR(a / sa, 1.0, 0.04);
}

TEST(ImuNoiseMeter, FollowsALevelChangeWithinAWindow) {
  ImuNoiseMeter meter(enabledConfig(2.0));
  Stream stream(2e-4, 3e-3, 5, 0.1);  // datasheet-level noise under a gentle motion
  int k = 0;
  for (; k < 5 * 200; ++k) meter.add(stream.at(k));
  double g = 0, a = 0;
  ASSERT_TRUE(meter.measured(&g, &a));
  EXPECT_NEAR(g / 2e-4, 1.0, 0.1);
  stream.setDensities(4e-3, 0.06);  // the motors start
  for (; k < 7 * 200 + 2; ++k) meter.add(stream.at(k));
  ASSERT_TRUE(meter.measured(&g, &a));
  EXPECT_NEAR(g / 4e-3, 1.0, 0.1);  // 400 terms x 3 axes: ±3 % (1σ)
  EXPECT_NEAR(a / 0.06, 1.0, 0.1);
}

TEST(ImuNoiseMeter, TheEstimatorPropagatesWithTheMeasuredDensities) {
  MsckfConfig config;
  config.noise_from_data = enabledConfig(2.0);
  MsckfEstimator estimator(config);
  ImuNoiseMeter reference(config.noise_from_data);
  Stream stream(3e-3, 0.05, 9);
  for (int k = 0; k < 600; ++k) {
    const ImuSample s = stream.at(k);
    estimator.observeImu(s);
    reference.add(s);
  }
  const ImuNoise expected = reference.effective(config.imu_noise);
  EXPECT_GT(expected.gyro_noise_density, 5.0 * config.imu_noise.gyro_noise_density);
  EXPECT_EQ(estimator.propagationNoise().gyro_noise_density, expected.gyro_noise_density);
  EXPECT_EQ(estimator.propagationNoise().accel_noise_density, expected.accel_noise_density);
}

}  // namespace
}  // namespace dsvio::estimator
