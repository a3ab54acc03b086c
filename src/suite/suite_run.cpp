#include "suite/suite_run.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <thread>

#include "core/log.hpp"
#include "core/time.hpp"
#include "io/euroc_dataset.hpp"
#include "io/trajectory_io.hpp"
#include "pipeline/presets.hpp"
#include "suite/sequence_eval.hpp"

namespace dsvio::suite {

namespace fs = std::filesystem;

namespace {

// The ATE figures of `a` into `cell` (or the reason there are none).
void scoreInto(const TrajectoryScore& a, Cell* cell) {
  if (!a.se3) {
    cell->note = a.problem;
    return;
  }
  const eval::EvalReport& r = a.se3->report;
  cell->ate_se3 = r.ate_rmse_m;
  cell->ate_posyaw = a.posyaw->report.ate_rmse_m;
  cell->ate_max_m = r.ate_max_m;
  cell->rot_rmse_deg = r.rot_rmse_deg;
  cell->tilt_rmse_deg = r.tilt_rmse_deg;
  for (const eval::RpeSegment& s : r.rpe) {
    if (s.segment_m == kRpeSegmentM && s.count > 0) cell->rpe_m = s.trans_rmse_m;
  }
}

Column runColumn(const SuiteSequence& s, const std::vector<SuiteConfiguration>& configs,
                 const std::vector<const std::vector<StampedPose>*>& estimates,
                 const pipeline::FeedProgress& progress) {
  Column col;
  auto dataset = io::EurocDataset::open(s.dir);
  if (!dataset) {
    col.error = dataset.message();
    return col;
  }
  col.frames = dataset->size();
  const std::vector<double> segments{kRpeSegmentM};
  std::vector<std::unique_ptr<pipeline::OdometryRun>> runs;
  for (const SuiteConfiguration& c : configs) {
    pipeline::OdometryConfig config = c.config;
    if (s.init == SuiteInit::kGroundTruth) config.init = pipeline::InitMode::kGroundTruth;
    std::vector<GroundTruthState> gt;
    if (config.init == pipeline::InitMode::kGroundTruth) gt = dataset->groundTruth();
    auto odometry = pipeline::Odometry::create(dataset->calibration(), config, std::move(gt));
    if (!odometry) {
      col.error = odometry.message();
      return col;
    }
    runs.push_back(std::make_unique<pipeline::OdometryRun>(std::move(*odometry)));
  }
  if (!runs.empty()) {
    std::vector<pipeline::OdometryRun*> ptrs;
    for (auto& r : runs) ptrs.push_back(r.get());
    const auto fed = pipeline::feedSequence(*dataset, ptrs, progress);
    if (!fed) {
      col.error = fed.message();
      return col;
    }
  }
  for (const auto& run : runs) {
    Cell cell;
    cell.ms = summarizeTimes(run->total_ms);
    cell.cpu_ms = summarizeTimes(run->total_cpu_ms);
    cell.poses = run->trajectory.size();
    if (col.frames > 0) {
      cell.poses_fraction = static_cast<double>(cell.poses) / static_cast<double>(col.frames);
    }
    const pipeline::OdometryStats& st = run->odometry.stats();
    cell.resets = st.resets;
    if (st.initialized_at_ns && st.first_frame_ns) {
      cell.initialized_at_s = nsToSec(*st.initialized_at_ns - *st.first_frame_ns);
    }
    if (st.first_init_method) cell.init_method = pipeline::toString(*st.first_init_method);
    scoreInto(evaluateTrajectory(*dataset, run->trajectory, segments), &cell);
    if (!std::isfinite(cell.ate_se3) && cell.poses < eval::kMinPosesForAlignment &&
        !st.last_init_message.empty()) {
      cell.note = st.last_init_message;  // it never started: say why
    }
    cell.diverged = std::isfinite(cell.ate_max_m) && cell.ate_max_m > kDivergedErrorM;
    col.cells.push_back(cell);
  }
  const std::vector<StampedPose> gt = dataset->allGroundTruthPoses();
  for (const std::vector<StampedPose>* est : estimates) {
    Cell cell;
    if (est == nullptr) {
      cell.note = "no trajectory for " + s.key;
    } else {
      cell.poses = est->size();
      scoreInto(evaluateTrajectory(*est, gt, segments), &cell);
      cell.diverged = std::isfinite(cell.ate_max_m) && cell.ate_max_m > kDivergedErrorM;
    }
    col.estimates.push_back(cell);
  }
  return col;
}

}  // namespace

std::string gridName(pipeline::AttitudeMode attitude, estimator::ClonePolicyKind clone_policy) {
  return "dsvio " + pipeline::toString(attitude) + "/" + pipeline::toString(clone_policy);
}

std::vector<SuiteConfiguration> ablationConfigurations(const pipeline::OdometryConfig& baseline,
                                                       const pipeline::OdometryConfig& dsvio) {
  std::vector<SuiteConfiguration> c{{"smsckf", baseline, true}};
  for (auto a : {pipeline::AttitudeMode::kOff, pipeline::AttitudeMode::kCascade,
                 pipeline::AttitudeMode::kJoint}) {
    for (auto p : {estimator::ClonePolicyKind::kSmsckf, estimator::ClonePolicyKind::kKeyframe}) {
      SuiteConfiguration s{gridName(a, p), dsvio, false};
      s.config.attitude.mode = a;
      s.config.msckf.clone_policy = p;
      c.push_back(s);
    }
  }
  return c;
}

std::vector<SuiteConfiguration> ablationConfigurations() {
  return ablationConfigurations(pipeline::presetConfig(pipeline::Preset::kSmsckf),
                                pipeline::presetConfig(pipeline::Preset::kDsvio));
}

std::string dsvioPresetName() {
  const pipeline::OdometryConfig dsvio = pipeline::presetConfig(pipeline::Preset::kDsvio);
  return gridName(dsvio.attitude.mode, dsvio.msckf.clone_policy);
}

Expected<std::vector<SuiteConfiguration>> selectConfigurations(
    const std::vector<SuiteConfiguration>& all, const std::vector<std::string>& names) {
  std::vector<SuiteConfiguration> out;
  for (const std::string& name : names) {
    const std::string n = name == "dsvio" ? dsvioPresetName() : name;
    const auto it = std::find_if(all.begin(), all.end(),
                                 [&](const SuiteConfiguration& c) { return c.name == n; });
    if (it == all.end()) {
      std::string known;
      for (const auto& c : all) known += (known.empty() ? "" : ", ") + c.name;
      return makeError("--configs", "unknown configuration '" + n + "' (known: " + known + ")");
    }
    for (const auto& o : out) {
      if (o.name == n) return makeError("--configs", "'" + n + "' given twice");
    }
    out.push_back(*it);
  }
  return out;
}

Expected<EstimateTrajectories> loadEstimates(const std::vector<EstimateSource>& sources,
                                             const std::vector<SuiteSequence>& sequences) {
  EstimateTrajectories out;
  for (const EstimateSource& src : sources) {
    std::error_code ec;
    if (!fs::is_directory(src.dir, ec)) {
      return makeError(src.dir.string(), "--estimates " + src.name + ": not a folder");
    }
    std::vector<std::vector<StampedPose>> per_sequence(sequences.size());
    size_t found = 0;
    for (size_t k = 0; k < sequences.size(); ++k) {
      for (const char* ext : {".txt", ".tum"}) {
        const fs::path file = src.dir / (sequences[k].key + ext);
        if (!fs::is_regular_file(file, ec)) continue;
        auto poses = io::readTrajectory(file);
        if (!poses) return poses.error();
        if (poses->empty()) return makeError(file.string(), "no poses");
        per_sequence[k] = std::move(*poses);
        ++found;
        break;
      }
    }
    if (found == 0 && !sequences.empty()) {
      return makeError(src.dir.string(),
                       "--estimates " + src.name + ": no trajectory named after a sequence (e.g. " +
                           (src.dir / (sequences[0].key + ".txt")).string() + ")");
    }
    out.push_back(std::move(per_sequence));
  }
  return out;
}

Expected<SuiteResult> runSuite(const SuiteOptions& options) {
  auto estimates = loadEstimates(options.estimates, options.sequences);
  if (!estimates) return estimates.error();
  SuiteResult result;
  result.sequences = options.sequences;
  result.configurations = options.configurations;
  result.estimates = options.estimates;
  result.columns.resize(options.sequences.size());

  std::atomic<size_t> next{0};
  std::mutex log_mutex;
  const auto worker = [&] {
    for (size_t k = next++; k < options.sequences.size(); k = next++) {
      const SuiteSequence& s = options.sequences[k];
      const Status made = prepareSequence(s);
      if (!made) {
        result.columns[k].error = made.message();
        std::lock_guard<std::mutex> lock(log_mutex);
        logger()->warn("ablation: {}: {}", s.name, made.message());
        continue;
      }
      std::vector<const std::vector<StampedPose>*> est;
      for (const auto& per_sequence : *estimates) {
        est.push_back(per_sequence[k].empty() ? nullptr : &per_sequence[k]);
      }
      const pipeline::FeedProgress progress =
          options.progress ? options.progress(k, s) : pipeline::FeedProgress{};
      result.columns[k] = runColumn(s, options.configurations, est, progress);
      if (!result.columns[k].error.empty()) {
        std::lock_guard<std::mutex> lock(log_mutex);
        logger()->warn("ablation: {}: {}", s.name, result.columns[k].error);
      }
    }
  };
  const int n_threads =
      std::max(1, std::min<int>(options.jobs, static_cast<int>(options.sequences.size())));
  std::vector<std::thread> threads;
  for (int i = 1; i < n_threads; ++i) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  return result;
}

}  // namespace dsvio::suite
