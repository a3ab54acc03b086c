// Cost of the stage-2 MSCKF: one IMU propagation with a full 20-clone window, and one
// processFrame (augmentation, ~150 tracked features, update, pruning) on synthetic measurements.
// Also stage 1 (AttitudeFilter) per frame, and each coupling's per-frame IMU work.
// The synthetic world is the estimator tests' support code (compiled in here, not a library).
//
//   ninja -C build estimator_bench && ./build/bench/estimator_bench
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <vector>

#include "estimator/attitude/attitude_filter.hpp"
#include "estimator/attitude/gravity_update.hpp"
#include "estimator/msckf/msckf_estimator.hpp"
#include "pipeline/attitude_coupling.hpp"
#include "sim_world.hpp"

namespace dsvio::estimator {
namespace {

const test::SimData& sim() {
  static const test::SimData data = [] {
    test::SimConfig c;
    c.duration_s = 40.0;
    c.max_features = 150;
    c.seed = 7;
    return test::simulate(c);
  }();
  return data;
}

MsckfConfig benchConfig() {
  MsckfConfig c;
  c.feature_sigma_px = sim().config.pixel_sigma_px;
  c.max_clones = 20;
  return c;
}

RigModel benchRig() {
  RigModel r;
  r.imu_noise = sim().config.imu_noise;
  r.T_C0toI = sim().T_C0toI;
  r.T_C0toC1 = sim().T_C0toC1;
  r.focal_px = sim().config.focal_px;
  return r;
}

Mat15 initialCovariance() {
  Vec15 s;
  s << 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.01, 0.01, 0.01;
  return s.cwiseAbs2().asDiagonal();
}

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// Runs the estimator over the sequence and times (thread CPU time, robust to a loaded machine)
// either every processFrame or every propagate once the window is full. Counters: mean, p50 and
// p99 per call in ms.
void run(benchmark::State& state, bool time_frames) {
  const test::SimData& s = sim();
  std::vector<double> ms;
  double features = 0, clones = 0;
  for (auto _ : state) {
    MsckfEstimator est(benchConfig(), benchRig());
    const ImuState x = test::truthImuState(s, 0);
    (void)est.initialize(x.t_ns, x.q_GtoI, x.b_g, x.v_IinG, x.b_a, x.p_IinG, initialCovariance());
    size_t f = 0;
    for (size_t k = 0; k < s.imu.size(); ++k) {
      const bool warm = f > 40;  // a full window
      const double t0 = threadCpuMs();
      (void)est.propagate(s.imu[k]);
      if (!time_frames && warm) ms.push_back(threadCpuMs() - t0);
      if (f < s.frames.size() && s.frames[f].t_ns == s.imu[k].t_ns) {
        const double t1 = threadCpuMs();
        (void)est.processFrame(s.frames[f]);
        if (time_frames && warm) {
          ms.push_back(threadCpuMs() - t1);
          features += s.frames[f].features.size();
          clones += est.state().clones().size();
        }
        ++f;
      }
    }
  }
  std::sort(ms.begin(), ms.end());
  double sum = 0;
  for (double v : ms) sum += v;
  const auto pct = [&](double p) { return ms[static_cast<size_t>(p * (ms.size() - 1))]; };
  state.counters["mean_ms"] = sum / ms.size();
  state.counters["p50_ms"] = pct(0.5);
  state.counters["p99_ms"] = pct(0.99);
  if (time_frames) {
    state.counters["features_per_frame"] = features / ms.size();
    state.counters["clones"] = clones / ms.size();
  }
}

void BM_ProcessFrame(benchmark::State& state) { run(state, true); }
void BM_PropagateImu(benchmark::State& state) { run(state, false); }

// Stage 1 (AttitudeFilter): gyro propagation + gated gravity update, per frame = 10 IMU samples
// (200 Hz IMU, 20 Hz camera), on the synthetic world's IMU stream.
void BM_AttitudeFilterFrame(benchmark::State& state) {
  test::SimConfig sc;
  sc.duration_s = 10.0;
  const test::SimData sim = test::simulate(sc);
  AttitudeFilterConfig cfg;
  cfg.imu_noise = sc.imu_noise;
  AttitudeFilter f(cfg);
  const ImuState x0 = test::truthImuState(sim, 0);
  (void)f.initialize(x0.t_ns, x0.q_GtoI, x0.b_g, 1e-4 * Mat6::Identity());
  size_t k = 0;
  for (auto _ : state) {
    for (int i = 0; i < 10; ++i) {
      ImuSample s = sim.imu[k++ % sim.imu.size()];  // replayed at 200 Hz past the filter time
      s.t_ns = f.timeNs() + 5'000'000;
      benchmark::DoNotOptimize(f.processImu(s).isOk());
    }
  }
}

// An estimator run along the simulation until its window holds 20 clones; *next_imu is the index
// of the first IMU sample not yet propagated.
MsckfEstimator fullWindowEstimator(const test::SimData& s, size_t* next_imu) {
  MsckfEstimator est(benchConfig(), benchRig());
  const ImuState x0 = test::truthImuState(s, 0);
  (void)est.initialize(x0.t_ns, x0.q_GtoI, x0.b_g, x0.v_IinG, x0.b_a, x0.p_IinG,
                       initialCovariance());
  size_t k = 1, f = 0;
  while (est.state().clones().size() < 20 && k < s.imu.size()) {
    (void)est.propagate(s.imu[k]);
    while (f < s.frames.size() && s.frames[f].t_ns <= s.imu[k].t_ns) {
      (void)est.processFrame(s.frames[f++]);
    }
    ++k;
  }
  *next_imu = k;
  return est;
}

// Joint coupling: one gravity update inside stage 2 with a full window (20 clones, 135 states);
// a frame costs 10 of these at 200 Hz / 20 Hz.
void BM_JointGravityUpdate(benchmark::State& state) {
  const test::SimData& s = sim();
  size_t k = 0;
  MsckfEstimator est = fullWindowEstimator(s, &k);
  const ImuSample& sample = s.imu[k - 1];
  const double s2 = sensorVarianceFor(s.config.imu_noise, s.config.imu_rate_hz);
  const auto m = jointGravityMeasurement(est.imuState(), sample.a_mps2, 9.81, s2, {});
  // The same measurement applied repeatedly: the cost does not depend on the values.
  for (auto _ : state) {
    benchmark::DoNotOptimize(est.applyUpdate({est.state().imuVariable()}, m->H, m->r, m->R).isOk());
  }
  state.counters["states"] = est.state().dim();
}

// One frame's IMU work (10 samples at 200 Hz / 20 Hz) with a full window, with each coupling's
// hooks as pipeline::Odometry calls them: stage-2 propagation, then AttitudeCoupling::afterImu per
// sample and afterFrame once (cascade: stage 1 + orientation override + write-back; joint: the
// gravity update inside stage 2 on every sample). The difference to `off` is what the coupling
// adds per frame.
void BM_CouplingFrame(benchmark::State& state) {
  const auto mode = static_cast<pipeline::AttitudeMode>(state.range(0));
  const test::SimData& s = sim();
  size_t k = 0;
  MsckfEstimator est = fullWindowEstimator(s, &k);
  pipeline::AttitudeCouplingConfig cc;
  cc.mode = mode;
  pipeline::AttitudeCoupling coupling(cc, s.config.imu_noise, 9.81);
  coupling.onInitialized(est);
  for (auto _ : state) {
    for (int i = 0; i < 10; ++i) {
      ImuSample u = s.imu[k++ % s.imu.size()];  // replayed past the filter time
      u.t_ns = est.timeNs() + 5'000'000;
      benchmark::DoNotOptimize(est.propagate(u).isOk());
      coupling.afterImu(est, u);
    }
    coupling.afterFrame(est);
  }
  state.SetLabel(pipeline::toString(mode));
  state.counters["states"] = est.state().dim();
}

BENCHMARK(BM_CouplingFrame)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ProcessFrame)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_JointGravityUpdate)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AttitudeFilterFrame)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PropagateImu)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace dsvio::estimator
