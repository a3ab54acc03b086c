// `dsvio demo`: the main job on a built-in default. Simulates a rendered stereo + IMU sequence
// (60 s along the real EuRoC MH_01 path when ../shared/data is there, else the built-in `mav`
// profile), runs the odometry on it with --init groundtruth, evaluates against the simulator's
// exact ground truth and says where the trajectory, plot and statistics are.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "core/text_file.hpp"
#include "eval/svg_plot.hpp"
#include "run_report.hpp"
#include "sim/simulate.hpp"

namespace dsvio::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTrajectoryName = "trajectories/euroc_MH_01_easy.txt";

struct DemoArgs {
  fs::path output = "out/demo";
  double duration_s = 60.0;
  std::uint64_t seed = 0;
  std::string mode = "dsvio";
};

int fail(const std::string& message) {
  std::cerr << "dsvio: error: " << message << "\n";
  return 1;
}

// The shared data folder: $DSVIO_SHARED_DATA_DIR, else `../shared/data` beside an ancestor of the
// executable's folder (the repository root when the binary is in build/apps), else beside the
// working directory.
std::optional<fs::path> findTrajectory() {
  if (const char* env = std::getenv("DSVIO_SHARED_DATA_DIR")) {
    const fs::path p = fs::path(env) / kTrajectoryName;
    return fs::exists(p) ? std::optional<fs::path>(p) : std::nullopt;
  }
  std::vector<fs::path> roots;
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    exe[n] = '\0';
    for (fs::path dir = fs::path(exe).parent_path(); !dir.empty(); dir = dir.parent_path()) {
      roots.push_back(dir);
      if (dir == dir.root_path()) break;
    }
  }
  std::error_code ec;
  roots.push_back(fs::current_path(ec));
  for (const fs::path& root : roots) {
    const fs::path p = root / ".." / "shared" / "data" / kTrajectoryName;
    if (fs::exists(p, ec)) return fs::weakly_canonical(p, ec);
  }
  return std::nullopt;
}

int runDemo(const DemoArgs& args) {
  if (!(args.duration_s >= 1.0 && args.duration_s <= 3600.0)) {
    return fail("--duration must be between 1 and 3600 s");
  }
  sim::SimConfig sim;
  sim.duration_s = args.duration_s;
  sim.seed = args.seed;
  sim.overwrite = true;
  const auto trajectory = findTrajectory();
  std::string motion;
  if (trajectory) {
    sim.trajectory_file = *trajectory;
    motion = "along " + trajectory->string();
  } else {
    sim.profile = "mav";
    motion = "with the built-in 'mav' profile (../shared/data not found)";
  }
  const fs::path sequence = args.output / "sequence";
  std::error_code ec;
  fs::create_directories(args.output, ec);
  if (ec) return fail(args.output.string() + ": cannot create folder: " + ec.message());
  std::printf("dsvio demo: simulating %.0f s %s (seed %llu)\n", args.duration_s, motion.c_str(),
              static_cast<unsigned long long>(args.seed));
  std::fflush(stdout);
  ProgressLine sim_progress("dsvio demo: simulate");
  const auto summary = sim::simulate(
      sim, sequence, [&](size_t done, size_t total) { sim_progress.update(done, total); });
  if (!summary) return fail(summary.message());

  RunOptions run;
  run.dataset = sequence;
  run.output = args.output / "trajectory.txt";
  run.estimator.mode = *pipeline::parsePreset(args.mode);  // checked by the flag
  run.estimator.init = pipeline::InitMode::kGroundTruth;
  run.progress_label = "dsvio demo: run";
  std::printf("dsvio demo: running the VIO (--mode %s, --init groundtruth) on %zu frames\n",
              args.mode.c_str(), summary->frames);
  std::fflush(stdout);
  auto result = runOdometryOnDataset(run);
  if (!result) return fail(result.message());
  if (!result->ate_se3) return fail("evaluation failed: " + result->eval_problem);

  const fs::path plot = args.output / "plot.svg";
  const fs::path stats = args.output / "stats.json";
  char title[256];
  std::snprintf(title, sizeof title, "dsvio demo: %.0f s rendered, ATE RMSE %.4f m (se3)",
                args.duration_s, result->ate_se3->report.ate_rmse_m);
  if (const Status st = eval::writeSvgPlot(plot, result->ate_se3->aligned, {title}); !st) {
    return fail(st.message());
  }
  result->json["simulation"] = {{"motion", motion},
                                {"duration_s", summary->duration_s},
                                {"seed", args.seed},
                                {"sequence", sequence.string()}};
  if (const Status st = writeFileAtomically(stats, result->json.dump(2) + "\n"); !st) {
    return fail(st.message());
  }

  std::cout << formatAteLines(*result);
  std::printf(
      "per frame [ms]: frontend + estimator mean %.2f, p99 %.2f (image decode %.2f, not "
      "included); peak RSS %.0f MB\n",
      result->total.mean_ms, result->total.p99_ms, result->decode.mean_ms, result->peak_rss_mb);
  std::printf("trajectory: %s\nplot:       %s\nstats:      %s\nsequence:   %s\n",
              run.output.string().c_str(), plot.string().c_str(), stats.string().c_str(),
              sequence.string().c_str());
  return 0;
}

}  // namespace

void addDemoCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "The main job on a built-in default: simulate a sequence, run the VIO on it, evaluate.");
  cmd->footer(
      "Simulates DURATION s of rendered stereo + IMU along ../shared/data/" +
      std::string(kTrajectoryName) +
      "\n(found from $DSVIO_SHARED_DATA_DIR or beside the repository; else the built-in 'mav'\n"
      "profile) into DIR/sequence, runs `dsvio run --init groundtruth` on it and evaluates\n"
      "against the exact ground truth. Writes DIR/trajectory.txt (TUM), DIR/plot.svg and\n"
      "DIR/stats.json (run statistics, timing, ATE). Same seed, same sequence and trajectory.");
  cmd->add_option("--output,-o", args->output, "Output folder DIR")->capture_default_str();
  cmd->add_option("--duration", args->duration_s, "Seconds to simulate")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the simulation")->capture_default_str();
  cmd->add_option("--mode", args->mode, "Estimator preset: smsckf or dsvio (as dsvio run)")
      ->check(CLI::IsMember({"smsckf", "dsvio"}))
      ->capture_default_str();
  cmd->callback([args, &action] { action = [args] { return runDemo(*args); }; });
}

}  // namespace dsvio::app
