// Shared by `dsvio run` and `dsvio demo`: running the odometry over a EuRoC folder
// (runOdometryOnDataset, defined in cmd_run.cpp) and the pieces of its report: timing percentiles,
// peak RSS, the stderr progress line. Header-only helpers; the apps' CMake builds cmd_*.cpp only.
#pragma once

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "bag_input.hpp"
#include "core/status.hpp"
#include "core/timing_summary.hpp"
#include "eval/evaluate.hpp"
#include "io/stereo_sequence.hpp"
#include "pipeline/odometry.hpp"
#include "pipeline/run_config.hpp"
#include "pipeline/sequence_feed.hpp"
#include "suite/sequence_eval.hpp"

namespace dsvio::app {

inline nlohmann::ordered_json toJson(const TimingSummary& s) {
  return {{"count", s.count},
          {"mean", s.mean_ms},
          {"p50", s.p50_ms},
          {"p99", s.p99_ms},
          {"max", s.max_ms}};
}

// A "kB" line of /proc/self/status ("VmHWM:", "VmRSS:") in MB; 0 where /proc is absent.
inline double procStatusMb(const std::string& key) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind(key, 0) == 0) return std::strtod(line.c_str() + key.size(), nullptr) / 1024.0;
  }
  return 0.0;
}

// Peak resident set size so far (VmHWM) in MB.
inline double peakRssMb() { return procStatusMb("VmHWM:"); }

// User + system CPU time of the whole process so far (every thread), in s.
inline double processCpuSeconds() {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0) return 0.0;
  const auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * t.tv_usec; };
  return s(u.ru_utime) + s(u.ru_stime);
}

// Distinct shared objects (".so" files) mapped into this process; 0 where /proc is absent.
inline size_t mappedSharedLibraries() {
  std::ifstream maps("/proc/self/maps");
  std::set<std::string> libs;
  std::string line;
  while (std::getline(maps, line)) {
    const size_t slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    if (path.find(".so") != std::string::npos) libs.insert(path);
  }
  return libs.size();
}

// Progress on stderr: one carriage-return-updated line on a terminal, else a line per 10 %.
class ProgressLine {
 public:
  explicit ProgressLine(std::string label)
      : label_(std::move(label)),
        tty_(isatty(STDERR_FILENO) == 1),
        start_(std::chrono::steady_clock::now()) {}
  void update(size_t done, size_t total) {
    const int percent = static_cast<int>(100 * done / std::max<size_t>(total, 1));
    const bool changed = percent / 10 != last_decile_;
    if (!tty_ && !changed && done != total) return;
    if (tty_ && done != total && done % 5 != 0) return;  // a terminal update every 5 frames
    char line[160];
    std::snprintf(line, sizeof line, "%s: %zu/%zu frames (%d%%), %.1f frames/s", label_.c_str(),
                  done, total, percent, static_cast<double>(done) / std::max(seconds(), 1e-9));
    if (tty_) {
      std::cerr << "\r" << line << (done == total ? "\n" : "") << std::flush;
    } else if (changed || (done == total && !final_printed_)) {
      std::cerr << line << "\n";
    }
    if (done == total) final_printed_ = true;
    last_decile_ = percent / 10;
  }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::string label_;
  bool tty_;
  int last_decile_ = 0;
  bool final_printed_ = false;
  std::chrono::steady_clock::time_point start_;
};

struct RunOptions {
  std::filesystem::path dataset;        // EuRoC ASL folder, or
  BagInputOptions bag;                  // a ROS1 bag (bag.bag not empty)
  std::filesystem::path config;         // empty: built-in defaults (= config/euroc.yaml)
  std::filesystem::path calib;          // empty: the dataset's sensor.yaml files
  std::filesystem::path output;         // TUM trajectory; empty: none
  pipeline::EstimatorChoice estimator;  // --mode, --attitude, --clone-policy, --init, ...
  std::filesystem::path calib_log;      // --calib-log CSV; empty: none
  std::filesystem::path write_calib;    // --write-calib Kalibr camchain; empty: none
  std::string progress_label = "dsvio run";
  bool evaluate = true;                   // ATE against the dataset's ground truth when it has one
  size_t prefetch = 2;                    // stereo pairs decoded ahead on a second thread; 0: none
  std::filesystem::path frame_times;      // --frame-times CSV (per-frame stage times); empty: none
  std::filesystem::path imu_rate_output;  // --imu-rate-output TUM (poses at IMU rate); empty: none
  std::filesystem::path mcap_output;      // --mcap ROS 2 bag of the outputs; empty: none
  size_t mcap_image_every = 10;  // --mcap-image-every: a track image every N poses; 0: none
};

struct RunResult {
  size_t dataset_frames = 0;
  size_t decode_failures = 0;
  pipeline::OdometryStats odometry;
  estimator::EstimatorStats estimator;
  TimingSummary frontend, estimator_time, total, decode, decode_wait;  // wall time
  TimingSummary frontend_cpu, estimator_cpu, total_cpu;  // the frame thread's CPU time
  std::vector<std::pair<std::string, TimingSummary>> total_cpu_per_mode;  // frames of each mode
  double wall_s = 0;
  double process_cpu_s = 0;              // user + system, all threads
  size_t shared_libraries = 0;           // mapped at the end of the run
  double peak_rss_mb = 0;                // VmHWM at the end of the run
  double peak_rss_after_open_mb = 0;     // VmHWM once the dataset is opened (before processing)
  double rss_end_mb = 0;                 // VmRSS at the end
  std::vector<StampedPose> trajectory;   // every pose written
  size_t imu_rate_poses = 0;             // written to --imu-rate-output
  std::uint64_t mcap_messages = 0;       // written to --mcap
  estimator::CalibEstimate calibration;  // the final online-calibration estimate (or the prior)
  std::optional<eval::EvalResult> ate_se3, ate_posyaw;
  std::string eval_problem;     // why there is no ATE
  nlohmann::ordered_json json;  // the --json document
};

// Runs the pipeline over the dataset (or bag); errors (one line) for a bad dataset, config or
// calibration.
Expected<RunResult> runOdometryOnDataset(const RunOptions& options);

// The pipeline configuration of a run and where its values came from: built-in defaults, the
// --config file, the --mode preset and the explicit flags (pipeline/run_config.hpp).
Expected<pipeline::RunConfig> resolveRunConfig(const RunOptions& options);

// Feeding a sequence (pipeline/sequence_feed.hpp) and scoring a trajectory against its ground
// truth (suite/sequence_eval.hpp) are the library's; run, demo and ablation share them.
using pipeline::FeedResult;
using pipeline::OdometryRun;
using suite::evaluateTrajectory;
using TrajectoryScore = suite::TrajectoryScore;

// The ATE lines printed by run and demo ("ATE RMSE (se3): 0.034 m over 1180 poses ...").
std::string formatAteLines(const RunResult& result);

}  // namespace dsvio::app
