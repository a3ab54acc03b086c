// Frontend speed on one core (OpenCV threads = 1), image decoding excluded: the whole tracker per
// frame over a real or simulated EuRoC sequence, and its main stages on one real frame pair.
//
// Data: $DSVIO_BENCH_DATASET (a EuRoC ASL folder), else test_data/euroc/MH_01_easy_0to10s below the
// current directory (run from the build folder after the tests unpacked it). Per-frame mean, p50
// and p99 [ms] are reported as counters, wall clock and CPU (CPU is what one core spends; wall
// includes waiting for a core when the machine is busy).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <opencv2/core.hpp>

#include "frontend/grid_detector.hpp"
#include "frontend/image_view.hpp"
#include "frontend/klt.hpp"
#include "frontend/photometric.hpp"
#include "frontend/stereo_tracker.hpp"
#include "io/euroc_dataset.hpp"

namespace {

using namespace dsvio;

struct Sequence {
  StereoRigCalibration rig;
  std::vector<StereoImages> frames;
  std::vector<std::vector<ImuSample>> imu;  // per frame: samples since the previous one
  std::string error;
};

const Sequence& sequence() {
  static const Sequence seq = [] {
    Sequence s;
    const char* env = std::getenv("DSVIO_BENCH_DATASET");
    const std::filesystem::path dir =
        env ? std::filesystem::path(env)
            : std::filesystem::path("test_data/euroc/MH_01_easy_0to10s");
    const auto ds = io::EurocDataset::open(dir);
    if (!ds) {
      s.error = ds.message() + " (set DSVIO_BENCH_DATASET)";
      return s;
    }
    s.rig = ds->calibration();
    size_t next = 0;
    const size_t n = std::min<size_t>(ds->size(), 400);
    for (size_t i = 0; i < n; ++i) {
      auto images = ds->loadStereo(i);
      if (!images) {
        s.error = images.message();
        return s;
      }
      std::vector<ImuSample> batch;
      while (next < ds->imu().size()) {
        batch.push_back(ds->imu()[next]);
        if (ds->imu()[next++].t_ns >= images->t_ns) break;
      }
      s.frames.push_back(std::move(*images));
      s.imu.push_back(std::move(batch));
    }
    return s;
  }();
  return seq;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

void BM_TrackSequence(benchmark::State& state) {
  frontend::setOpenCvThreads(1);
  const Sequence& seq = sequence();
  if (!seq.error.empty()) {
    state.SkipWithError(seq.error.c_str());
    return;
  }
  std::vector<double> wall_ms, cpu_ms;
  for (auto _ : state) {
    auto tracker = frontend::StereoTracker::create(seq.rig, frontend::TrackerConfig{});
    for (size_t i = 0; i < seq.frames.size(); ++i) {
      const std::clock_t c0 = std::clock();
      const auto t0 = std::chrono::steady_clock::now();
      auto m = tracker->track(seq.frames[i], seq.imu[i]);
      const auto t1 = std::chrono::steady_clock::now();
      const std::clock_t c1 = std::clock();
      benchmark::DoNotOptimize(m);
      wall_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      cpu_ms.push_back(1e3 * static_cast<double>(c1 - c0) / CLOCKS_PER_SEC);
    }
  }
  auto mean = [](const std::vector<double>& v) {
    double sum = 0.0;
    for (double t : v) sum += t;
    return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
  };
  state.counters["frames"] = static_cast<double>(seq.frames.size());
  state.counters["wall_mean_ms"] = mean(wall_ms);
  state.counters["wall_p50_ms"] = quantile(wall_ms, 0.5);
  state.counters["wall_p99_ms"] = quantile(wall_ms, 0.99);
  state.counters["cpu_mean_ms"] = mean(cpu_ms);
  state.counters["cpu_p99_ms"] = quantile(cpu_ms, 0.99);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(seq.frames.size()));
}
BENCHMARK(BM_TrackSequence)->Unit(benchmark::kMillisecond)->Iterations(3);

// ---- Stages on the first stereo pair ----------------------------------------------------------

bool firstPair(benchmark::State& state, cv::Mat& left, cv::Mat& right) {
  frontend::setOpenCvThreads(1);
  const Sequence& seq = sequence();
  if (!seq.error.empty() || seq.frames.size() < 2) {
    state.SkipWithError(seq.error.empty() ? "sequence too short" : seq.error.c_str());
    return false;
  }
  left = frontend::asMat(seq.frames[0].left);
  right = frontend::asMat(seq.frames[0].right);
  return true;
}

void BM_Preprocess(benchmark::State& state) {
  cv::Mat left, right, l, r;
  if (!firstPair(state, left, right)) return;
  const frontend::TrackerConfig config;
  for (auto _ : state) {
    frontend::preprocessStereo(left, right, config, l, r);
    benchmark::DoNotOptimize(r.data);
  }
}
BENCHMARK(BM_Preprocess)->Unit(benchmark::kMicrosecond);

void BM_Pyramids(benchmark::State& state) {
  cv::Mat left, right;
  if (!firstPair(state, left, right)) return;
  const frontend::TrackerConfig config;
  for (auto _ : state) {
    auto a = frontend::buildPyramid(left, config, true);
    auto b = frontend::buildPyramid(right, config, false);
    benchmark::DoNotOptimize(a.data());
    benchmark::DoNotOptimize(b.data());
  }
}
BENCHMARK(BM_Pyramids)->Unit(benchmark::kMicrosecond);

void BM_DetectFullGrid(benchmark::State& state) {
  cv::Mat left, right;
  if (!firstPair(state, left, right)) return;
  frontend::TrackerConfig config;
  config.detector =
      state.range(0) ? frontend::DetectorType::kFast : frontend::DetectorType::kShiTomasi;
  for (auto _ : state) benchmark::DoNotOptimize(frontend::detectOnGrid(left, {}, config));
}
BENCHMARK(BM_DetectFullGrid)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

// Stereo KLT of 200 corners from a zero-disparity guess (the worst case of new features).
void BM_StereoKlt200(benchmark::State& state) {
  cv::Mat left, right;
  if (!firstPair(state, left, right)) return;
  const frontend::TrackerConfig config;
  const auto corners = frontend::detectOnGrid(left, {}, config);
  std::vector<cv::Point2f> from;
  for (const auto& c : corners) from.push_back(c.pt);
  const auto lp = frontend::buildPyramid(left, config, true);
  const auto rp = frontend::buildPyramid(right, config, false);
  std::vector<std::uint8_t> ok;
  for (auto _ : state) {
    std::vector<cv::Point2f> to = from;
    frontend::trackKlt(lp, rp, from, to, ok, config, left.size(), static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(to.data());
  }
  state.counters["points"] = static_cast<double>(from.size());
}
BENCHMARK(BM_StereoKlt200)->Arg(0)->Arg(1)->Arg(3)->Unit(benchmark::kMicrosecond);

}  // namespace
