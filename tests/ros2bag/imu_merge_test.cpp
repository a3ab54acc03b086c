// mergeGyroAccel on closed forms: linear accelerometer signals are reproduced exactly at the
// gyroscope's stamps, the gyroscope's values pass through, samples outside the accelerometer's
// span are dropped.
#include "ros2bag/imu_merge.hpp"

#include <gtest/gtest.h>

namespace dsvio::ros2 {
namespace {

Eigen::Vector3d linearAccel(TimeNs t_ns) {
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  return {0.5 + 2.0 * t_s, -1.0 * t_s, 9.81 - 0.25 * t_s};
}

std::vector<ImuSample> gyroAt(TimeNs first_ns, TimeNs step_ns, int n) {
  std::vector<ImuSample> g(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    g[static_cast<std::size_t>(k)].t_ns = first_ns + k * step_ns;
    g[static_cast<std::size_t>(k)].w_radps = Eigen::Vector3d(0.1 * k, -0.2, 0.3 + k);
    g[static_cast<std::size_t>(k)].a_mps2 = Eigen::Vector3d::Constant(1e9);  // not read
  }
  return g;
}

std::vector<ImuSample> accelAt(TimeNs first_ns, TimeNs step_ns, int n) {
  std::vector<ImuSample> a(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    a[static_cast<std::size_t>(k)].t_ns = first_ns + k * step_ns;
    a[static_cast<std::size_t>(k)].a_mps2 = linearAccel(a[static_cast<std::size_t>(k)].t_ns);
    a[static_cast<std::size_t>(k)].w_radps = Eigen::Vector3d::Constant(-1e9);  // not read
  }
  return a;
}

TEST(ImuMerge, LinearAccelerometerIsReproducedAtGyroStamps) {
  // Gyroscope at 200 Hz from 1 s, accelerometer at 63 Hz (no common grid) from 0.99 s.
  const auto gyro = gyroAt(1'000'000'000, 5'000'000, 400);
  const auto accel = accelAt(990'000'000, 15'873'015, 120);  // to 2.88 s
  const auto merged = mergeGyroAccel(gyro, accel);
  ASSERT_FALSE(merged.empty());
  std::size_t g = 0;
  for (const ImuSample& s : merged) {
    while (gyro[g].t_ns != s.t_ns) ++g;  // a subsequence of the gyroscope's stamps
    EXPECT_EQ(s.w_radps, gyro[g].w_radps);
    EXPECT_NEAR((s.a_mps2 - linearAccel(s.t_ns)).norm(), 0.0, 1e-12) << s.t_ns;
    EXPECT_GE(s.t_ns, accel.front().t_ns);
    EXPECT_LE(s.t_ns, accel.back().t_ns);
  }
  // Every gyroscope sample inside the span is kept.
  std::size_t inside = 0;
  for (const ImuSample& s : gyro) {
    if (s.t_ns >= accel.front().t_ns && s.t_ns <= accel.back().t_ns) ++inside;
  }
  EXPECT_EQ(merged.size(), inside);
  EXPECT_LT(merged.size(), gyro.size());  // the tail beyond the accelerometer's last sample
}

TEST(ImuMerge, SharedStampsTakeTheAccelerometerSampleItself) {
  // Accelerometer at 100 Hz on every second gyroscope stamp (200 Hz), a non-linear signal.
  auto accel = accelAt(0, 10'000'000, 11);
  for (std::size_t k = 0; k < accel.size(); ++k) accel[k].a_mps2.x() = static_cast<double>(k * k);
  const auto merged = mergeGyroAccel(gyroAt(0, 5'000'000, 25), accel);
  ASSERT_EQ(merged.size(), 21u);  // 0 .. 100 ms; 105 .. 120 ms are dropped
  for (std::size_t k = 0; k < merged.size(); ++k) {
    const double expected =
        k % 2 == 0 ? static_cast<double>((k / 2) * (k / 2))
                   : 0.5 * static_cast<double>((k / 2) * (k / 2) + (k / 2 + 1) * (k / 2 + 1));
    EXPECT_EQ(merged[k].a_mps2.x(), expected) << k;
  }
}

TEST(ImuMerge, GyroscopeStartingBeforeTheAccelerometerIsDroppedThere) {
  const auto merged = mergeGyroAccel(gyroAt(0, 5'000'000, 10), accelAt(20'000'000, 10'000'000, 3));
  ASSERT_EQ(merged.size(), 5u);  // 20, 25, 30, 35, 40 ms
  EXPECT_EQ(merged.front().t_ns, 20'000'000);
  EXPECT_EQ(merged.back().t_ns, 40'000'000);
}

TEST(ImuMerge, TooFewAccelerometerSamplesGiveNothing) {
  EXPECT_TRUE(mergeGyroAccel(gyroAt(0, 5'000'000, 10), {}).empty());
  EXPECT_TRUE(mergeGyroAccel(gyroAt(0, 5'000'000, 10), accelAt(0, 1, 1)).empty());
  EXPECT_TRUE(mergeGyroAccel({}, accelAt(0, 10, 5)).empty());
  EXPECT_TRUE(mergeGyroAccel(gyroAt(100, 5, 3), accelAt(0, 10, 5)).empty());  // all after
}

}  // namespace
}  // namespace dsvio::ros2
