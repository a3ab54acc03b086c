// `dsvio ablation`: what DS-VIO's additions are worth, measured, and how dsvio compares with
// other systems. The suite (sequences, rendering cache, configurations, running, tables) is the
// library's (src/suite); this file turns flags into a suite, prints its tables and writes its JSON.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "core/text_file.hpp"
#include "frontend/stereo_tracker.hpp"
#include "run_report.hpp"
#include "suite/suite_report.hpp"
#include "suite/suite_run.hpp"
#include "suite/suite_sequences.hpp"

namespace dsvio::app {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

struct AblationArgs {
  fs::path output_json;
  double duration_s = 60.0;
  int seeds = 3;
  fs::path trajectories;  // empty: ../shared/data/trajectories (none with --replay-dir)
  std::string real;       // empty: build/test_data/euroc/MH_01_easy_0to10s; "none": skip
  fs::path replay_dir;
  std::uint64_t replay_seed = 1;
  std::string replay_init = "own";
  std::vector<std::string> estimates;  // NAME=DIR
  std::string configs = "all";
  bool details = false;
  fs::path work = "out/ablation";
  int jobs = 1;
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

std::vector<std::string> splitComma(const std::string& text) {
  std::vector<std::string> out;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t comma = text.find(',', pos);
    const size_t end = comma == std::string::npos ? text.size() : comma;
    if (end > pos) out.push_back(text.substr(pos, end - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

// --configs: "all", "none", or names; "dsvio" is the --mode dsvio preset's row.
Expected<std::vector<suite::SuiteConfiguration>> chooseConfigurations(const std::string& list) {
  const auto all = suite::ablationConfigurations();
  if (list == "all") return all;
  if (list == "none") return std::vector<suite::SuiteConfiguration>{};
  return suite::selectConfigurations(all, splitComma(list));
}

Expected<std::vector<suite::EstimateSource>> parseEstimates(const std::vector<std::string>& args) {
  std::vector<suite::EstimateSource> out;
  for (const std::string& a : args) {
    const size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == a.size()) {
      return makeError("--estimates", "'" + a + "' is not NAME=DIR");
    }
    suite::EstimateSource s{a.substr(0, eq), a.substr(eq + 1)};
    for (const auto& o : out) {
      if (o.name == s.name) return makeError("--estimates", "name '" + s.name + "' given twice");
    }
    out.push_back(s);
  }
  return out;
}

Expected<std::vector<suite::SuiteSequence>> chooseSequences(const AblationArgs& args) {
  const bool replays = !args.replay_dir.empty();
  std::vector<suite::SuiteSequence> seqs;
  std::error_code ec;
  fs::path traj_dir = args.trajectories;
  if (traj_dir.empty() && !replays) traj_dir = findUnderRoots("../shared/data/trajectories");
  std::vector<fs::path> trajectories;
  if (!traj_dir.empty() && fs::is_directory(traj_dir, ec)) {
    for (const auto& e : fs::directory_iterator(traj_dir, ec)) {
      if (e.is_regular_file()) trajectories.push_back(e.path());
    }
  } else if (!args.trajectories.empty()) {
    return makeError(args.trajectories.string(), "not a folder");
  }
  std::sort(trajectories.begin(), trajectories.end());
  seqs = suite::simulatedSequences(trajectories, args.seeds, args.duration_s, args.work);

  if (replays) {
    auto init = args.replay_init == "own" ? suite::SuiteInit::kOwn : suite::SuiteInit::kGroundTruth;
    auto r = suite::replaySequences(args.replay_dir, args.replay_seed, init, args.work);
    if (!r) return r.error();
    seqs.insert(seqs.end(), r->begin(), r->end());
  }

  fs::path real = args.real;
  if (args.real.empty() && !replays) {
    real = findUnderRoots("test_data/euroc/MH_01_easy_0to10s");
    if (real.empty()) real = findUnderRoots("build/test_data/euroc/MH_01_easy_0to10s");
  }
  if (args.real == "none") real.clear();
  if (!real.empty()) {
    if (!fs::exists(real, ec)) return makeError(real.string(), "no such folder");
    const std::string name = real.filename().string();
    suite::SuiteSequence gt;
    gt.name = name + " (gt init)";
    gt.key = name;
    gt.kind = suite::SequenceKind::kRecorded;
    gt.init = suite::SuiteInit::kGroundTruth;
    gt.source = gt.dir = real;
    suite::SuiteSequence own = gt;
    own.name = name + " (in-motion init)";
    own.init = suite::SuiteInit::kOwn;
    seqs.push_back(gt);
    seqs.push_back(own);
  }
  if (seqs.empty()) return makeError("ablation", "no trajectories, replays or real sequence");
  return seqs;
}

int runAblation(const AblationArgs& args) {
  if (!(args.duration_s >= 1.0 && args.duration_s <= 3600.0)) {
    return fail("--duration must be between 1 and 3600 s");
  }
  if (args.seeds < 1 || args.jobs < 1) return fail("--seeds and --jobs must be at least 1");
  auto configs = chooseConfigurations(args.configs);
  if (!configs) return fail(configs.message());
  auto estimates = parseEstimates(args.estimates);
  if (!estimates) return fail(estimates.message());
  if (configs->empty() && estimates->empty()) return fail("--configs none and no --estimates");
  auto seqs = chooseSequences(args);
  if (!seqs) return fail(seqs.message());

  frontend::setOpenCvThreads(1);
  suite::SuiteOptions options;
  options.sequences = std::move(*seqs);
  options.configurations = std::move(*configs);
  options.estimates = std::move(*estimates);
  options.jobs = args.jobs;
  const size_t n = options.sequences.size();
  options.progress = [n](size_t k, const suite::SuiteSequence& s) -> pipeline::FeedProgress {
    auto line = std::make_shared<ProgressLine>("dsvio ablation [" + std::to_string(k + 1) + "/" +
                                               std::to_string(n) + "] " + s.name);
    return [line](size_t done, size_t total) { line->update(done, total); };
  };
  auto result = suite::runSuite(options);
  if (!result) return fail(result.message());

  const std::vector<suite::ConfigurationSummary> summary = suite::summarize(*result);
  std::string md;
  if (!result->configurations.empty()) {
    md +=
        "Cells: ATE RMSE se3 [m] / ATE RMSE posyaw [m] / mean frontend+estimator ms per frame.\n"
        "Simulated columns start from the ground truth; the in-motion column and replays (unless "
        "--replay-init groundtruth) start each configuration by itself (smsckf: static init; "
        "dsvio: its preset's).\n\n";
    md += suite::ablationTable(*result, summary);
    md += "\n";
  }
  md += "ATE RMSE se3 [m] per sequence and system:\n\n" +
        suite::paperTable(*result, suite::AteMetric::kSe3) +
        "\nATE RMSE posyaw [m] per sequence and system:\n\n" +
        suite::paperTable(*result, suite::AteMetric::kPosYaw);
  if (args.details) md += "\nPer run:\n\n" + suite::detailsTable(*result);
  std::cout << md << std::flush;

  if (!args.output_json.empty()) {
    json j;
    j["duration_s"] = args.duration_s;
    j["seeds"] = args.seeds;
    j["jobs"] = args.jobs;
    j["init_note"] =
        "simulated sequences and the real '(gt init)' column start from the ground truth; the "
        "'(in-motion init)' column and replays (unless --replay-init groundtruth) start each "
        "configuration with its own initializer";
    j["timing_note"] =
        "wall time per frame of frontend + estimator, image decode excluded (decoded once for all "
        "configurations); with --jobs > 1 runs share the cores";
    const pipeline::OdometryConfig dsvio = pipeline::presetConfig(pipeline::Preset::kDsvio);
    j["dsvio_preset"] = {{"attitude", pipeline::toString(dsvio.attitude.mode)},
                         {"clone_policy", pipeline::toString(dsvio.msckf.clone_policy)},
                         {"init", pipeline::toString(dsvio.init)}};
    j.update(suite::suiteJson(*result, summary));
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
      "ablation",
      "Measure DS-VIO's additions on a suite (every coupling x clone policy), beside other "
      "systems' trajectories.");
  cmd->footer(
      "Suite: DURATION s rendered along each trajectory in --trajectories (default\n"
      "../shared/data/trajectories) with SEEDS seeds, and the real --real clip (default\n"
      "build/test_data/euroc/MH_01_easy_0to10s; 'none' skips it) with ground-truth and with\n"
      "in-motion initialization. --replay-dir DIR adds one sequence per sub-folder of DIR that\n"
      "holds a EuRoC sensor set (mav0/): replayed whole like `dsvio sim --replay` (real IMU and\n"
      "stamps, seed --replay-seed) or, when it holds images already, used as it is; with it the\n"
      "default trajectories and real clip are left out (give them explicitly to keep them).\n"
      "Renders are cached in --work and reused. Configurations (--configs): smsckf and dsvio with\n"
      "each attitude coupling {off, cascade, joint} x clone policy {smsckf, keyframe}, all fed\n"
      "from one decode of each frame. --estimates NAME=DIR (repeatable) adds another system:\n"
      "DIR/<sequence>.txt (TUM or EuRoC CSV, named after the sequence: the replay sub-folder,\n"
      "e.g. V2_01_easy.txt), scored by the same evaluation as `dsvio eval`.\n"
      "Output (stdout): the ablation table (ATE se3 / posyaw [m] / ms per frame per\n"
      "configuration and sequence, mean over the simulated suite, sequences worse than smsckf),\n"
      "then ATE se3 and posyaw per sequence and system (the papers' table); --details adds a row\n"
      "per run (RPE over 10 m, rotation RMSE, ms mean/p99, init time, poses, resets,\n"
      "divergence). --output-json gets every figure. Progress on stderr.\n"
      "Example: dsvio ablation --replay-dir ../shared/data/euroc_sensors --configs dsvio\n"
      "  --estimates openvins=ov_out --details --output-json suite.json");
  cmd->add_option("--output-json", args->output_json, "Write all figures as JSON to FILE");
  cmd->add_option("--duration", args->duration_s, "Seconds per simulated sequence")
      ->capture_default_str();
  cmd->add_option("--seeds", args->seeds, "Seeds per trajectory")->capture_default_str();
  cmd->add_option("--trajectories", args->trajectories, "Folder of TUM/EuRoC trajectory files");
  cmd->add_option("--real", args->real, "Real EuRoC clip folder, or 'none'");
  cmd->add_option("--replay-dir", args->replay_dir,
                  "Folder of EuRoC sensor sets (one per sub-folder) to replay as the suite");
  cmd->add_option("--replay-seed", args->replay_seed, "Seed of the replays' renders")
      ->capture_default_str();
  cmd->add_option("--replay-init", args->replay_init,
                  "own (each configuration's initializer) or groundtruth")
      ->check(CLI::IsMember({"own", "groundtruth"}))
      ->capture_default_str();
  cmd->add_option("--estimates", args->estimates,
                  "NAME=DIR: another system's TUM trajectories named after the sequences "
                  "(repeatable)");
  cmd->add_option("--configs", args->configs,
                  "all, none, or a comma list of configuration names ('dsvio': the --mode dsvio "
                  "preset's)")
      ->capture_default_str();
  cmd->add_flag("--details", args->details, "Also print a table row per run");
  cmd->add_option("--work", args->work, "Folder for the rendered sequences (cache)")
      ->capture_default_str();
  cmd->add_option("--jobs,-j", args->jobs, "Sequences processed in parallel")
      ->capture_default_str();
  cmd->callback([args, &action] { action = [args] { return runAblation(*args); }; });
}

}  // namespace dsvio::app
