// Simulator motion half: spline evaluation, IMU synthesis of a 60 s sequence, spline fits.
// Run: build/bench/sim_motion_bench (set DSVIO_SHARED_DATA_DIR for the EuRoC MH_01 fit).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "io/trajectory_io.hpp"
#include "sim/imu_synth.hpp"
#include "sim/profiles.hpp"
#include "sim/trajectory.hpp"

namespace {

using dsvio::TimeNs;
using dsvio::sim::Trajectory;

Trajectory mavTrajectory(double duration_s) {
  return std::move(Trajectory::fit(*dsvio::sim::makeProfile("mav", duration_s, 1), 0.1)).value();
}

void BM_SplineEvaluate(benchmark::State& state) {
  const Trajectory traj = mavTrajectory(60.0);
  const TimeNs span = traj.endNs() - traj.startNs();
  TimeNs t = traj.startNs();
  for (auto _ : state) {
    benchmark::DoNotOptimize(traj.evaluate(t));
    t += 1'234'567;  // walk through all segments
    if (t > traj.endNs()) t -= span;
  }
}
BENCHMARK(BM_SplineEvaluate);

void BM_SynthesizeImu60s(benchmark::State& state) {
  const Trajectory traj = mavTrajectory(62.0);
  dsvio::sim::ImuSynthConfig config;
  config.seed = 7;
  const TimeNs t0 = traj.startNs() + 1'000'000'000, t1 = t0 + 60'000'000'000;
  for (auto _ : state) {
    auto imu = dsvio::sim::synthesizeImu(traj, t0, t1, config);
    benchmark::DoNotOptimize(imu);
  }
  state.SetItemsProcessed(state.iterations() * 12001);  // samples
}
BENCHMARK(BM_SynthesizeImu60s)->Unit(benchmark::kMillisecond);

void BM_FitProfile60s(benchmark::State& state) {
  const auto poses = dsvio::sim::makeProfile("aggressive", 60.0, 1);
  for (auto _ : state) {
    auto traj = Trajectory::fit(*poses, 0.1);
    benchmark::DoNotOptimize(traj);
  }
}
BENCHMARK(BM_FitProfile60s)->Unit(benchmark::kMillisecond);

void BM_FitEurocMH01(benchmark::State& state) {
  const char* root = std::getenv("DSVIO_SHARED_DATA_DIR");
  const std::filesystem::path file =
      std::filesystem::path(root ? root : "../shared/data") / "trajectories/euroc_MH_01_easy.txt";
  const auto poses = dsvio::io::readTum(file);
  if (!poses.isOk()) {
    state.SkipWithError(poses.message().c_str());
    return;
  }
  for (auto _ : state) {
    auto traj = Trajectory::fit(*poses, 0.1);
    benchmark::DoNotOptimize(traj);
  }
}
BENCHMARK(BM_FitEurocMH01)->Unit(benchmark::kMillisecond);

}  // namespace
