// Airframe vibration of the synthetic IMU. Synthetic: one band adds the configured std of
// successive differences, its power sits at the band's centre, one seed gives the same samples.
// Real (skipped without ../shared/data): `dsvio sim --trajectory` along the real MH_01 clip's
// ground truth gives a sample-to-sample std per axis within 1.5x of the real IMU's over the same
// window (without vibration the accelerometer's is 2x too small).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>

#include "common/test_data.hpp"
#include "io/trajectory_io.hpp"
#include "sim/imu_vibration.hpp"
#include "sim/simulate.hpp"

namespace dsvio::sim {
namespace {
namespace fs = std::filesystem;

std::vector<ImuSample> zeros(std::size_t n) {
  std::vector<ImuSample> imu(n);
  for (std::size_t k = 0; k < n; ++k) {
    imu[k].t_ns = static_cast<TimeNs>(k) * 5'000'000;
    imu[k].w_radps.setZero();
    imu[k].a_mps2.setZero();
  }
  return imu;
}

double power(const std::vector<ImuSample>& imu, double f_hz, double rate_hz) {
  std::complex<double> s = 0.0;
  for (std::size_t k = 0; k < imu.size(); ++k) {
    s += imu[k].a_mps2.x() * std::polar(1.0, -2.0 * M_PI * f_hz * k / rate_hz);
  }
  return std::norm(s);
}

TEST(ImuVibration, OneBandAddsItsDifferenceStdAtItsFrequency) {
  ImuVibrationConfig c;
  VibrationBand b;
  b.centre_hz = 40.0;
  b.bandwidth_hz = 5.0;
  b.gyro_diff_std = Eigen::Vector3d(0.01, 0.02, 0.03);
  b.accel_diff_std = Eigen::Vector3d(0.1, 0.2, 0.3);
  c.bands = {b};
  c.seed = 3;
  std::vector<ImuSample> imu = zeros(40000);
  ASSERT_TRUE(addVibration(c, 200.0, &imu).isOk());
  const auto s = successiveDifferenceStd(imu);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(s[k], b.gyro_diff_std[k], 0.05 * b.gyro_diff_std[k]) << k;
    EXPECT_NEAR(s[3 + k], b.accel_diff_std[k], 0.05 * b.accel_diff_std[k]) << k;
  }
  // Averaged power around the centre against far from it.
  double at = 0.0, off = 0.0;
  for (double d = -2.0; d <= 2.0; d += 0.5) {
    at += power(imu, 40.0 + d, 200.0);
    off += power(imu, 10.0 + d, 200.0) + power(imu, 80.0 + d, 200.0);
  }
  EXPECT_GT(at, 20.0 * off);

  std::vector<ImuSample> again = zeros(40000);
  ASSERT_TRUE(addVibration(c, 200.0, &again).isOk());
  EXPECT_EQ(again[1234].a_mps2, imu[1234].a_mps2);
  c.bands[0].centre_hz = 120.0;  // above Nyquist
  EXPECT_FALSE(addVibration(c, 200.0, &again).isOk());
}

TEST(ImuVibration, SyntheticImuMatchesTheRealMh01ClipSampleToSample) {
  const auto shared = test::sharedDataDir();
  const fs::path clip = shared ? *shared / "euroc/MH_01_easy_0to10s/mav0" : fs::path();
  if (!shared || !fs::exists(clip / "imu0/data.csv")) {
    GTEST_SKIP() << "../shared/data/euroc/MH_01_easy_0to10s absent";
  }
  auto real = io::readEurocImu(clip / "imu0/data.csv");
  ASSERT_TRUE(real.isOk()) << real.message();
  const fs::path root = test::scratchDir("vibration_mh01");
  SimConfig c;
  c.trajectory_file = clip / "state_groundtruth_estimate0/data.csv";
  c.resolution_scale = 0.1;
  c.seed = 1;
  auto summary = simulate(c, root / "sim");
  ASSERT_TRUE(summary.isOk()) << summary.message();
  auto synth = io::readEurocImu(root / "sim/mav0/imu0/data.csv");
  ASSERT_TRUE(synth.isOk()) << synth.message();
  // The same window of the real IMU as the synthetic one covers.
  std::size_t lo = 0, hi = real->size();
  while (lo < hi && (*real)[lo].t_ns < synth->front().t_ns) ++lo;
  while (hi > lo && (*real)[hi - 1].t_ns > synth->back().t_ns) --hi;
  ASSERT_GT(hi - lo, 1500u);
  const auto r = successiveDifferenceStd(*real, lo, hi);
  const auto s = successiveDifferenceStd(*synth);
  const char* names[] = {"gyro x", "gyro y", "gyro z", "accel x", "accel y", "accel z"};
  for (int k = 0; k < 6; ++k) {
    EXPECT_LT(s[k], 1.5 * r[k]) << names[k] << ": synthetic " << s[k] << " real " << r[k];
    EXPECT_GT(s[k], r[k] / 1.5) << names[k] << ": synthetic " << s[k] << " real " << r[k];
    std::printf("%s: synthetic %.4f real %.4f\n", names[k], s[k], r[k]);
  }
}

}  // namespace
}  // namespace dsvio::sim
