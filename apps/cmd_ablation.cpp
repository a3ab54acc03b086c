// `dsvio ablation`: what DS-VIO's additions are worth, measured. Renders 60 s sequences along each
// trajectory of a folder (../shared/data/trajectories) with several seeds (cached in the work
// folder, reused when present), adds the real MH_01_easy_0to10s clip twice (ground-truth and
// in-motion initialization), and runs every configuration on every sequence: smsckf, then dsvio
// with each attitude coupling {off, cascade, joint} × each clone policy {smsckf, keyframe}.
// Each frame is decoded once and fed to all configurations' pipeline::Odometry instances in one
// pass (feedSequence); each instance keeps its own timing. Simulated sequences start from the
// ground truth (the suite measures estimator accuracy, not initialization); the in-motion column
// uses each configuration's own initializer (smsckf: static, which cannot start on a moving clip;
// dsvio: dynamic). Markdown table on stdout, JSON with every figure in --output-json.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "core/log.hpp"
#include "core/text_file.hpp"
#include "frontend/stereo_tracker.hpp"
#include "io/euroc_dataset.hpp"
#include "run_report.hpp"
#include "sim/simulate.hpp"

namespace dsvio::app {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct AblationArgs {
  fs::path output_json;
  double duration_s = 60.0;
  int seeds = 3;
  fs::path trajectories;  // empty: ../shared/data/trajectories
  std::string real;       // empty: build/test_data/euroc/MH_01_easy_0to10s; "none": skip
  fs::path work = "out/ablation";
  int jobs = 1;
};

struct Configuration {
  std::string name;
  pipeline::AttitudeMode attitude;
  estimator::ClonePolicyKind clone_policy;
  bool baseline;  // smsckf: static init where the others start in motion
};

std::vector<Configuration> configurations() {
  std::vector<Configuration> c{
      {"smsckf", kSmsckfPreset.attitude, kSmsckfPreset.clone_policy, true}};
  for (auto a : {pipeline::AttitudeMode::kOff, pipeline::AttitudeMode::kCascade,
                 pipeline::AttitudeMode::kJoint}) {
    for (auto p : {estimator::ClonePolicyKind::kSmsckf, estimator::ClonePolicyKind::kKeyframe}) {
      c.push_back({"dsvio " + pipeline::toString(a) + "/" + toString(p), a, p, false});
    }
  }
  return c;
}

struct Sequence {
  std::string name;
  bool simulated = true;
  bool in_motion_init = false;  // the real clip's second column
  fs::path trajectory;          // simulated: the trajectory file
  std::uint64_t seed = 0;
  fs::path dir;  // the ASL folder
};

struct Cell {
  double ate_se3 = kNaN, ate_posyaw = kNaN, ms_per_frame = kNaN;
  size_t poses = 0;
  std::uint64_t resets = 0;
  double initialized_at_s = kNaN;
  std::string note;  // why there is no ATE
};

struct Column {
  std::string error;  // the sequence could not be made or opened
  size_t frames = 0;
  std::vector<Cell> cells;  // one per configuration
};

int fail(const std::string& message) {
  std::cerr << "dsvio: error: " << message << "\n";
  return 1;
}

// The repository root guessed from the executable (build*/apps/dsvio), else the working folder.
std::vector<fs::path> searchRoots() {
  std::vector<fs::path> roots;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (fs::path dir = exe.parent_path(); !dir.empty(); dir = dir.parent_path()) {
      roots.push_back(dir);
      if (dir == dir.root_path()) break;
    }
  }
  roots.push_back(fs::current_path(ec));
  return roots;
}

fs::path findUnderRoots(const fs::path& relative) {
  std::error_code ec;
  for (const fs::path& root : searchRoots()) {
    if (fs::exists(root / relative, ec)) return fs::weakly_canonical(root / relative, ec);
  }
  return {};
}

std::string jsonNumberText(double v, const char* format) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

Status makeSequence(const Sequence& s, double duration_s) {
  std::error_code ec;
  if (fs::exists(s.dir / "mav0", ec)) return Status::ok();  // cached (simulate writes DIR last)
  sim::SimConfig config;
  config.trajectory_file = s.trajectory;
  config.duration_s = duration_s;
  config.seed = s.seed;
  config.overwrite = true;
  logger()->info("ablation: rendering {}", s.dir.string());
  const auto summary = sim::simulate(config, s.dir);
  return summary ? Status::ok() : summary.error();
}

Column runColumn(const Sequence& s, const std::vector<Configuration>& configs,
                 const std::string& label) {
  Column col;
  auto dataset = io::EurocDataset::open(s.dir);
  if (!dataset) {
    col.error = dataset.message();
    return col;
  }
  col.frames = dataset->size();
  std::vector<std::unique_ptr<OdometryRun>> runs;
  for (const Configuration& c : configs) {
    pipeline::OdometryConfig config;
    config.attitude.mode = c.attitude;
    config.msckf.clone_policy = c.clone_policy;
    config.init = pipeline::InitMode::kGroundTruth;
    if (s.in_motion_init) {
      config.init = c.baseline ? kSmsckfPreset.init : pipeline::InitMode::kDynamic;
    }
    std::vector<GroundTruthState> gt;
    if (config.init == pipeline::InitMode::kGroundTruth) gt = dataset->groundTruth();
    auto odometry = pipeline::Odometry::create(dataset->calibration(), config, std::move(gt));
    if (!odometry) {
      col.error = odometry.message();
      return col;
    }
    runs.push_back(std::make_unique<OdometryRun>(std::move(*odometry)));
  }
  std::vector<OdometryRun*> ptrs;
  for (auto& r : runs) ptrs.push_back(r.get());
  ProgressLine progress(label);
  const auto fed = feedSequence(*dataset, ptrs, &progress);
  if (!fed) {
    col.error = fed.message();
    return col;
  }
  for (const auto& run : runs) {
    Cell cell;
    const TimingSummary t = summarizeTimes(run->total_ms);
    cell.ms_per_frame = t.count > 0 ? t.mean_ms : kNaN;
    cell.poses = run->trajectory.size();
    const pipeline::OdometryStats& st = run->odometry.stats();
    cell.resets = st.resets;
    if (st.initialized_at_ns && st.first_frame_ns) {
      cell.initialized_at_s = nsToSec(*st.initialized_at_ns - *st.first_frame_ns);
    }
    const AteResult a = evaluateTrajectory(*dataset, run->trajectory);
    if (a.se3) {
      cell.ate_se3 = a.se3->report.ate_rmse_m;
      cell.ate_posyaw = a.posyaw->report.ate_rmse_m;
    } else {
      cell.note = a.problem.empty() ? st.last_init_message : a.problem;
    }
    col.cells.push_back(cell);
  }
  return col;
}

struct Summary {
  double mean_sim_se3 = kNaN;  // over the simulated columns with a value
  int sim_columns = 0;
  int worse_than_smsckf = 0;  // simulated columns with a larger se3 ATE than smsckf
  double worst_ratio = kNaN;  // max over simulated columns of ATE / smsckf's
  double mean_ms = kNaN;
};

std::vector<Summary> summarize(const std::vector<Sequence>& seqs, const std::vector<Column>& cols,
                               size_t n_configs) {
  std::vector<Summary> out(n_configs);
  for (size_t c = 0; c < n_configs; ++c) {
    double sum = 0, ms = 0;
    int n = 0, n_ms = 0;
    bool complete = true;
    for (size_t k = 0; k < seqs.size(); ++k) {
      if (!seqs[k].simulated) continue;
      if (!cols[k].error.empty() || cols[k].cells.size() != n_configs) continue;
      const Cell& cell = cols[k].cells[c];
      const Cell& base = cols[k].cells[0];
      if (std::isfinite(cell.ms_per_frame)) {
        ms += cell.ms_per_frame;
        ++n_ms;
      }
      if (!std::isfinite(cell.ate_se3)) {
        complete = false;
        continue;
      }
      sum += cell.ate_se3;
      ++n;
      if (std::isfinite(base.ate_se3) && base.ate_se3 > 0) {
        const double ratio = cell.ate_se3 / base.ate_se3;
        out[c].worst_ratio =
            std::isfinite(out[c].worst_ratio) ? std::max(out[c].worst_ratio, ratio) : ratio;
        if (cell.ate_se3 > base.ate_se3) ++out[c].worse_than_smsckf;
      }
    }
    out[c].sim_columns = n;
    if (n > 0 && complete) out[c].mean_sim_se3 = sum / n;
    if (n_ms > 0) out[c].mean_ms = ms / n_ms;
  }
  return out;
}

std::string markdown(const std::vector<Sequence>& seqs, const std::vector<Column>& cols,
                     const std::vector<Configuration>& configs,
                     const std::vector<Summary>& summary) {
  std::string md = "| configuration |";
  std::string rule = "|---|";
  for (const Sequence& s : seqs) {
    md += " " + s.name + " |";
    rule += "---|";
  }
  md += " mean sim ATE se3 | sim worse than smsckf | worst ratio | mean ms |\n";
  rule += "---|---|---|---|\n";
  md += rule;
  for (size_t c = 0; c < configs.size(); ++c) {
    md += "| " + configs[c].name + " |";
    for (size_t k = 0; k < seqs.size(); ++k) {
      if (!cols[k].error.empty() || c >= cols[k].cells.size()) {
        md += " error |";
        continue;
      }
      const Cell& cell = cols[k].cells[c];
      md += " " + jsonNumberText(cell.ate_se3, "%.4f") + " / " +
            jsonNumberText(cell.ate_posyaw, "%.4f") + " / " +
            jsonNumberText(cell.ms_per_frame, "%.2f") + " |";
    }
    const Summary& s = summary[c];
    md += " " + jsonNumberText(s.mean_sim_se3, "%.4f") + " | " +
          std::to_string(s.worse_than_smsckf) + "/" + std::to_string(s.sim_columns) + " | " +
          jsonNumberText(s.worst_ratio, "%.3f") + " | " + jsonNumberText(s.mean_ms, "%.2f") +
          " |\n";
  }
  return md;
}

json cellJson(const Cell& c) {
  json j = {{"ate_se3_m", number(c.ate_se3)},
            {"ate_posyaw_m", number(c.ate_posyaw)},
            {"ms_per_frame", number(c.ms_per_frame)},
            {"poses", c.poses},
            {"resets", c.resets},
            {"initialized_at_s", number(c.initialized_at_s)}};
  if (!c.note.empty()) j["note"] = c.note;
  return j;
}

int runAblation(const AblationArgs& args) {
  if (!(args.duration_s >= 1.0 && args.duration_s <= 3600.0)) {
    return fail("--duration must be between 1 and 3600 s");
  }
  if (args.seeds < 1 || args.jobs < 1) return fail("--seeds and --jobs must be at least 1");
  fs::path traj_dir = args.trajectories;
  if (traj_dir.empty()) traj_dir = findUnderRoots("../shared/data/trajectories");
  std::vector<fs::path> trajectories;
  std::error_code ec;
  if (!traj_dir.empty() && fs::is_directory(traj_dir, ec)) {
    for (const auto& e : fs::directory_iterator(traj_dir, ec)) {
      if (e.is_regular_file()) trajectories.push_back(e.path());
    }
  } else if (!args.trajectories.empty()) {
    return fail(args.trajectories.string() + ": not a folder");
  }
  std::sort(trajectories.begin(), trajectories.end());
  fs::path real = args.real;
  if (args.real.empty()) real = findUnderRoots("test_data/euroc/MH_01_easy_0to10s");
  if (args.real.empty() && real.empty()) {
    real = findUnderRoots("build/test_data/euroc/MH_01_easy_0to10s");
  }
  if (args.real == "none") real.clear();
  if (!real.empty() && !fs::exists(real, ec)) return fail(real.string() + ": no such folder");
  if (trajectories.empty() && real.empty()) return fail("no trajectories and no real sequence");
  fs::create_directories(args.work, ec);
  if (ec) return fail(args.work.string() + ": cannot create folder: " + ec.message());

  std::vector<Sequence> seqs;
  char dur[32];
  std::snprintf(dur, sizeof dur, "%gs", args.duration_s);
  for (const fs::path& t : trajectories) {
    for (int seed = 0; seed < args.seeds; ++seed) {
      Sequence s;
      s.name = t.stem().string() + "_s" + std::to_string(seed);
      s.trajectory = t;
      s.seed = static_cast<std::uint64_t>(seed);
      s.dir = args.work / (t.stem().string() + "_" + dur + "_seed" + std::to_string(seed));
      seqs.push_back(s);
    }
  }
  if (!real.empty()) {
    Sequence gt{real.filename().string() + " (gt init)", false, false, {}, 0, real};
    Sequence dyn{real.filename().string() + " (in-motion init)", false, true, {}, 0, real};
    seqs.push_back(gt);
    seqs.push_back(dyn);
  }
  const std::vector<Configuration> configs = configurations();
  frontend::setOpenCvThreads(1);

  std::vector<Column> cols(seqs.size());
  std::atomic<size_t> next{0};
  std::mutex log_mutex;
  const auto worker = [&] {
    for (size_t k = next++; k < seqs.size(); k = next++) {
      const Sequence& s = seqs[k];
      const std::string label = "dsvio ablation [" + std::to_string(k + 1) + "/" +
                                std::to_string(seqs.size()) + "] " + s.name;
      if (s.simulated) {
        const Status st = makeSequence(s, args.duration_s);
        if (!st) {
          cols[k].error = st.message();
          std::lock_guard<std::mutex> lock(log_mutex);
          logger()->warn("ablation: {}: {}", s.name, st.message());
          continue;
        }
      }
      cols[k] = runColumn(s, configs, label);
      if (!cols[k].error.empty()) {
        std::lock_guard<std::mutex> lock(log_mutex);
        logger()->warn("ablation: {}: {}", s.name, cols[k].error);
      }
    }
  };
  const int n_threads = std::min<int>(args.jobs, static_cast<int>(seqs.size()));
  std::vector<std::thread> threads;
  for (int i = 1; i < n_threads; ++i) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();

  const std::vector<Summary> summary = summarize(seqs, cols, configs.size());
  std::string md =
      "Cells: ATE RMSE se3 [m] / ATE RMSE posyaw [m] / mean frontend+estimator ms per frame.\n"
      "Simulated columns start from the ground truth; the in-motion column uses static init for "
      "smsckf and dynamic init for dsvio.\n\n";
  md += markdown(seqs, cols, configs, summary);
  std::cout << md << std::flush;

  if (!args.output_json.empty()) {
    json j;
    j["duration_s"] = args.duration_s;
    j["seeds"] = args.seeds;
    j["jobs"] = args.jobs;
    j["init_note"] =
        "simulated sequences and the real '(gt init)' column start from the ground truth; the "
        "'(in-motion init)' column uses static init for smsckf and dynamic init for the dsvio rows";
    j["timing_note"] =
        "mean wall time per frame of frontend + estimator, image decode excluded (decoded once "
        "for all configurations); with --jobs > 1 runs share the cores";
    j["dsvio_preset"] = {{"attitude", pipeline::toString(kDsvioPreset.attitude)},
                         {"clone_policy", toString(kDsvioPreset.clone_policy)},
                         {"init", pipeline::toString(kDsvioPreset.init)}};
    json cj = json::array();
    for (size_t c = 0; c < configs.size(); ++c) {
      const Summary& s = summary[c];
      cj.push_back({{"name", configs[c].name},
                    {"attitude", pipeline::toString(configs[c].attitude)},
                    {"clone_policy", toString(configs[c].clone_policy)},
                    {"mean_sim_ate_se3_m", number(s.mean_sim_se3)},
                    {"sim_sequences", s.sim_columns},
                    {"sim_worse_than_smsckf", s.worse_than_smsckf},
                    {"worst_ratio_to_smsckf", number(s.worst_ratio)},
                    {"mean_ms_per_frame", number(s.mean_ms)}});
    }
    j["configurations"] = cj;
    json sj = json::array();
    for (size_t k = 0; k < seqs.size(); ++k) {
      json col = {{"name", seqs[k].name},
                  {"kind", seqs[k].simulated ? "simulated" : "real"},
                  {"path", seqs[k].dir.string()},
                  {"frames", cols[k].frames}};
      if (seqs[k].simulated) {
        col["trajectory"] = seqs[k].trajectory.string();
        col["seed"] = seqs[k].seed;
      }
      if (!cols[k].error.empty()) col["error"] = cols[k].error;
      json cells = json::object();
      for (size_t c = 0; c < cols[k].cells.size(); ++c) {
        cells[configs[c].name] = cellJson(cols[k].cells[c]);
      }
      col["results"] = cells;
      sj.push_back(col);
    }
    j["sequences"] = sj;
    j["markdown"] = md;
    const Status st = writeFileAtomically(args.output_json, j.dump(2) + "\n");
    if (!st) return fail(st.message());
  }
  return 0;
}

}  // namespace

void addAblationCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<AblationArgs>();
  CLI::App* cmd = app.add_subcommand(
      "ablation", "Measure DS-VIO's additions: every coupling x clone policy on a suite.");
  cmd->footer(
      "Renders DURATION s along each trajectory in --trajectories (default\n"
      "../shared/data/trajectories) with SEEDS seeds into --work (reused when present), adds the\n"
      "real --real clip (default build/test_data/euroc/MH_01_easy_0to10s; 'none' skips it) with\n"
      "ground-truth and with in-motion initialization, and runs smsckf and dsvio with each\n"
      "attitude coupling {off, cascade, joint} x clone policy {smsckf, keyframe} on each, all\n"
      "configurations fed from one decode of each frame. Simulated runs start from the ground\n"
      "truth (estimator accuracy). Markdown table on stdout (ATE se3 / posyaw [m] / ms per frame,\n"
      "plus the mean over the simulated suite and how many sequences are worse than smsckf);\n"
      "--output-json gets every figure. Progress on stderr.");
  cmd->add_option("--output-json", args->output_json, "Write all figures as JSON to FILE");
  cmd->add_option("--duration", args->duration_s, "Seconds per simulated sequence")
      ->capture_default_str();
  cmd->add_option("--seeds", args->seeds, "Seeds per trajectory")->capture_default_str();
  cmd->add_option("--trajectories", args->trajectories, "Folder of TUM/EuRoC trajectory files");
  cmd->add_option("--real", args->real, "Real EuRoC clip folder, or 'none'");
  cmd->add_option("--work", args->work, "Folder for the rendered sequences (cache)")
      ->capture_default_str();
  cmd->add_option("--jobs,-j", args->jobs, "Sequences processed in parallel")
      ->capture_default_str();
  cmd->callback([args, &action] { action = [args] { return runAblation(*args); }; });
}

}  // namespace dsvio::app
