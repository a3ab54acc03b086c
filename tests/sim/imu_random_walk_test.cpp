// The synthesized IMU biases random-walk at the configured density: the variance of their
// increments grows linearly with the lag (1000 s of samples, four seeds).
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/fit_or_die.hpp"
#include "sim/imu_dead_reckoning.hpp"
#include "sim/imu_synth.hpp"

namespace dsvio::sim {
namespace {
using dsvio::test::fitOrDie;
using dsvio::test::synthOrDie;

TEST(ImuSynth, BiasRandomWalkVarianceGrowsLinearly) {
  // A still pose over 1000 s (10 Hz poses, 0.5 s knots), white noise off.
  std::vector<StampedPose> poses(10001);
  for (size_t k = 0; k < poses.size(); ++k) poses[k].t_ns = static_cast<TimeNs>(k) * 100'000'000;
  const Trajectory traj = fitOrDie(poses, 0.5);
  ImuSynthConfig c;
  c.noise.gyro_noise_density = 0.0;
  c.noise.accel_noise_density = 0.0;
  const ImuNoise ref;
  for (double lag_s : {0.5, 2.0, 8.0}) {
    const size_t lag = static_cast<size_t>(lag_s * 200.0);
    double sum_g = 0, sum_a = 0, count = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      c.seed = seed;
      const SynthesizedImu imu = synthOrDie(traj, traj.startNs(), traj.endNs(), c);
      for (size_t k = 0; k + lag < imu.b_g.size(); k += lag) {
        sum_g += (imu.b_g[k + lag] - imu.b_g[k]).squaredNorm();
        sum_a += (imu.b_a[k + lag] - imu.b_a[k]).squaredNorm();
        count += 3;
      }
    }
    // Var[b(t + L) - b(t)] = σ_rw² L per axis.
    EXPECT_NEAR(sum_g / count / (ref.gyro_random_walk * ref.gyro_random_walk * lag_s), 1.0, 0.15)
        << "lag " << lag_s;
    EXPECT_NEAR(sum_a / count / (ref.accel_random_walk * ref.accel_random_walk * lag_s), 1.0, 0.15)
        << "lag " << lag_s;
  }
}

}  // namespace
}  // namespace dsvio::sim
