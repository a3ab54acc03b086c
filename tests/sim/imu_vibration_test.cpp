// Airframe vibration of the synthetic IMU. Synthetic: one band adds the configured std of
// successive differences, its power sits at the band's centre, one seed gives the same samples.
// Against the real MH_01 clip: real_data_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "sim/imu_vibration.hpp"
#include "sim/simulate.hpp"

namespace dsvio::sim {
namespace {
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

}  // namespace
}  // namespace dsvio::sim
