// The IMU noise meter against closed forms: white noise of a known continuous density on top of a
// smooth motion must come back as that density; the datasheet floor, gaps and the sliding window.
#include "estimator/noise/imu_noise_meter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimator/filter/propagator.hpp"
#include "estimator/msckf/msckf_estimator.hpp"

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

TEST(ImuNoiseMeter, PerAxisDensities) {
  ImuNoiseMeter meter(enabledConfig(10.0));
  Stream stream(3e-3, 0.05, 13);
  const Eigen::Vector3d scale(0.5, 2.0, 1.0);  // the vibration is not isotropic
  for (int k = 0; k <= 10 * 200; ++k) {
    ImuSample s = stream.at(k);
    ImuSample quiet =
        s;  // the same motion, noise scaled per axis: rebuild from the noise-free part
    for (int i = 0; i < 3; ++i) {
      const double t = k / kRateHz, f = 0.7 + 0.6 * i;
      const double w_true = 3.0 * std::sin(2.0 * M_PI * f * t + i);
      const double a_true = 10.0 * std::cos(2.0 * M_PI * f * t) + (i == 2 ? 9.81 : 0.0);
      quiet.w_radps[i] = w_true + scale[i] * (s.w_radps[i] - w_true);
      quiet.a_mps2[i] = a_true + scale[i] * (s.a_mps2[i] - a_true);
    }
    meter.add(quiet);
  }
  Eigen::Vector3d g, a;
  ASSERT_TRUE(meter.measuredPerAxis(&g, &a));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(g[i] / (scale[i] * 3e-3), 1.0, 0.06) << i;  // 2000 terms: ±2.2 % (1σ)
    EXPECT_NEAR(a[i] / (scale[i] * 0.05), 1.0, 0.06) << i;
  }
}

// Per-axis densities in the propagation: δθ takes them as they are, ṽ as R̂ᵀ diag(σ_a²) R̂; over a
// short interval at rest Q_d ≈ G Q_c Gᵀ h.
TEST(ImuNoiseMeter, PropagatorUsesPerAxisDensities) {
  ImuNoise noise;
  ImuPropagator prop(noise, 9.81);
  const Eigen::Vector3d sg(1e-3, 4e-3, 2e-3), sa(0.02, 0.08, 0.04);
  prop.setAxisDensities(sg, sa);
  ImuState x;
  x.q_GtoI = QuatJpl(0.0, 0.0, std::sin(0.3), std::cos(0.3));  // 0.6 rad about z
  const Eigen::Matrix3d R_GtoI = jplToRot(x.q_GtoI);
  ImuSample u0, u1;
  u0.t_ns = 0;
  u1.t_ns = secToNs(1e-4);
  u0.a_mps2 = u1.a_mps2 = R_GtoI * Eigen::Vector3d(0.0, 0.0, 9.81);
  const PropagationResult r = prop.propagate(x, u0, u1);
  const double h = 1e-4;
  const Eigen::Matrix3d Qv = r.Q.block<3, 3>(kOffV, kOffV) / h;
  const Eigen::Matrix3d want_v = R_GtoI.transpose() * sa.cwiseAbs2().asDiagonal() * R_GtoI;
  EXPECT_LT((Qv - want_v).norm(), 1e-3 * want_v.norm());
  EXPECT_GT(std::abs(want_v(0, 1)), 0.1 * want_v(0, 0));  // the rotation mixes the axes
  const Eigen::Vector3d Qth = r.Q.block<3, 3>(kOffTheta, kOffTheta).diagonal() / h;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(Qth[i] / (sg[i] * sg[i]), 1.0, 1e-3) << i;
  // Equal densities are the isotropic propagation, bit for bit.
  ImuPropagator iso(noise, 9.81), axes(noise, 9.81);
  axes.setAxisDensities(Eigen::Vector3d::Constant(noise.gyro_noise_density),
                        Eigen::Vector3d::Constant(noise.accel_noise_density));
  EXPECT_TRUE(iso.propagate(x, u0, u1).Q == axes.propagate(x, u0, u1).Q);
}

TEST(ImuNoiseMeter, TheEstimatorPropagatesWithTheMeasuredDensities) {
  MsckfConfig config;
  config.noise_from_data = enabledConfig(2.0);
  const RigModel rig;
  MsckfEstimator estimator(config, rig);
  ImuNoiseMeter reference(config.noise_from_data);
  Stream stream(3e-3, 0.05, 9);
  for (int k = 0; k < 600; ++k) {
    const ImuSample s = stream.at(k);
    estimator.observeImu(s);
    reference.add(s);
  }
  Eigen::Vector3d g, a;
  reference.effectivePerAxis(rig.imu_noise, &g, &a);
  EXPECT_GT(g.minCoeff(), 5.0 * rig.imu_noise.gyro_noise_density);
  const Mat15 D = estimator.propagationNoise(Eigen::Matrix3d::Identity());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(D(kOffTheta + i, kOffTheta + i), g[i] * g[i]);
    EXPECT_DOUBLE_EQ(D(kOffV + i, kOffV + i), a[i] * a[i]);
  }
}

}  // namespace
}  // namespace dsvio::estimator
