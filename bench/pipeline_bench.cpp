// Cost per frame of pipeline::Odometry (frontend + estimator, image decode excluded: the images are
// decoded before timing). Two inputs: a rendered 10 s sequence along the real MH_01 path (or the
// `mav` profile without ../shared/data), made once into the temp folder, and the real
// MH_01_easy_0to10s subset when DSVIO_EUROC_DIR points at the unpacked subsets.
// Counters: frame_time (wall per frame), frontend_ms / estimator_ms (means of the last iteration).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "frontend/klt.hpp"
#include "io/euroc_dataset.hpp"
#include "pipeline/odometry.hpp"
#include "sim/simulate.hpp"

namespace {

namespace fs = std::filesystem;
using namespace dsvio;

struct Loaded {
  StereoRigCalibration rig;
  std::vector<ImuSample> imu;
  std::vector<StereoImages> frames;
  std::vector<GroundTruthState> ground_truth;
  std::string problem;
};

Loaded load(const fs::path& dir) {
  Loaded l;
  auto ds = io::EurocDataset::open(dir);
  if (!ds) {
    l.problem = ds.message();
    return l;
  }
  l.rig = ds->calibration();
  l.imu = ds->imu();
  l.ground_truth = ds->groundTruth();
  for (size_t k = 0; k < ds->size(); ++k) {
    auto im = ds->loadStereo(k);
    if (!im) {
      l.problem = im.message();
      return l;
    }
    l.frames.push_back(std::move(*im));
  }
  return l;
}

const Loaded& rendered() {
  static const Loaded data = [] {
    const fs::path out = fs::temp_directory_path() / "dsvio_pipeline_bench_seq";
    sim::SimConfig cfg;
    cfg.duration_s = 10.0;
    cfg.overwrite = true;
    const char* shared = std::getenv("DSVIO_SHARED_DATA_DIR");
    const fs::path traj = fs::path(shared != nullptr ? shared : "../shared/data") /
                          "trajectories/euroc_MH_01_easy.txt";
    if (fs::exists(traj)) cfg.trajectory_file = traj;
    const auto summary = sim::simulate(cfg, out);
    if (!summary) {
      Loaded l;
      l.problem = summary.message();
      return l;
    }
    return load(out);
  }();
  return data;
}

const Loaded& realMh01() {
  static const Loaded data = [] {
    const char* dir = std::getenv("DSVIO_EUROC_DIR");
    if (dir == nullptr) {
      Loaded l;
      l.problem = "set DSVIO_EUROC_DIR to the unpacked subsets (e.g. build/test_data/euroc)";
      return l;
    }
    return load(fs::path(dir) / "MH_01_easy_0to10s");
  }();
  return data;
}

void runOdometry(benchmark::State& state, const Loaded& data) {
  if (!data.problem.empty()) {
    state.SkipWithError(data.problem.c_str());
    return;
  }
  frontend::setOpenCvThreads(1);  // single-core figures
  pipeline::OdometryConfig config;
  config.init = pipeline::InitMode::kGroundTruth;
  double frontend_ms = 0, estimator_ms = 0;
  for (auto _ : state) {
    auto odo = pipeline::Odometry::create(data.rig, config, data.ground_truth);
    if (!odo) {
      state.SkipWithError(odo.message().c_str());
      return;
    }
    size_t next = 0;
    frontend_ms = estimator_ms = 0;
    for (const StereoImages& f : data.frames) {
      const TimeNs t = f.t_ns + data.rig.timeshift_cam_imu_ns;
      for (; next < data.imu.size() && data.imu[next].t_ns <= t; ++next) {
        (void)odo->pushImu(data.imu[next]);
      }
      (void)odo->pushFrame(f);  // copies the images, as a live source would hand them over
      for (const auto& o : odo->takeOutputs()) {
        frontend_ms += o.frontend_ms;
        estimator_ms += o.estimator_ms;
      }
    }
    for (; next < data.imu.size(); ++next) (void)odo->pushImu(data.imu[next]);
    odo->finish();
    for (const auto& o : odo->takeOutputs()) {
      frontend_ms += o.frontend_ms;
      estimator_ms += o.estimator_ms;
    }
  }
  const double n = static_cast<double>(data.frames.size());
  state.counters["frame_time"] = benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["frontend_ms"] = frontend_ms / n;
  state.counters["estimator_ms"] = estimator_ms / n;
}

void BM_OdometryRenderedMh01Path(benchmark::State& state) { runOdometry(state, rendered()); }
void BM_OdometryRealMh01(benchmark::State& state) { runOdometry(state, realMh01()); }

BENCHMARK(BM_OdometryRenderedMh01Path)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_OdometryRealMh01)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
