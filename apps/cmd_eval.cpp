// `dsvio eval`: accuracy of an estimated trajectory against ground truth (ATE, RPE), as a table on
// stdout and optionally a JSON file and an SVG plot. File reading is io's, all figures are eval's.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "core/text_file.hpp"
#include "eval/evaluate.hpp"
#include "eval/svg_plot.hpp"
#include "io/trajectory_io.hpp"

namespace dsvio::app {
namespace {

struct EvalArgs {
  std::filesystem::path groundtruth;
  std::filesystem::path estimate;
  std::string align = "se3";
  double tolerance_ms = 5.0;
  int n_to_align = 0;
  std::filesystem::path json;
  std::filesystem::path plot;
};

int fail(const std::string& message) {
  std::cerr << "dsvio: error: " << message << "\n";
  return 1;
}

Expected<std::vector<StampedPose>> readPoses(const std::filesystem::path& path) {
  auto poses = io::readTrajectory(path);
  if (poses && poses->empty()) return makeError(path.string(), "no poses in trajectory file");
  return poses;
}

int runEval(const EvalArgs& args) {
  const auto gt = readPoses(args.groundtruth);
  if (!gt) return fail(gt.message());
  const auto est = readPoses(args.estimate);
  if (!est) return fail(est.message());

  eval::EvalOptions options;
  options.association.tolerance_ns = secToNs(args.tolerance_ms * 1e-3);
  options.alignment.mode = *eval::parseAlignMode(args.align);  // CLI11 checked the name
  options.alignment.n_to_align = args.n_to_align;
  const auto result = eval::evaluate(*est, *gt, options);
  // Association and alignment concern both files: name them.
  if (!result) {
    return fail(
        makeError(args.estimate.string() + " vs " + args.groundtruth.string(), result.message())
            .message);
  }

  const eval::EvalReport& report = result->report;
  if (!args.plot.empty()) {
    char title[512];
    std::snprintf(title, sizeof(title), "%s vs %s  (align %s, ATE RMSE %.3f m)",
                  args.estimate.filename().string().c_str(),
                  args.groundtruth.filename().string().c_str(), args.align.c_str(),
                  report.ate_rmse_m);
    const Status st = eval::writeSvgPlot(args.plot, result->aligned, {title});
    if (!st) return fail(st.message());
  }
  if (!args.json.empty()) {
    const Status st = writeFileAtomically(args.json, report.toJson().dump(2) + "\n");
    if (!st) return fail(st.message());
  }
  std::cout << eval::formatReportTable(report);
  return 0;
}

}  // namespace

void addEvalCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Accuracy of an estimated trajectory against ground truth: ATE (after alignment) and RPE "
      "over 1/2/5/10 m segments (fractions of the path when it is shorter).");
  cmd->footer(
      "Ground truth: EuRoC CSV (8 or 17 columns, ns) or TUM; estimate: TUM (or EuRoC CSV).\n"
      "Ground truth is interpolated at each estimate stamp (linear position, slerp rotation).\n"
      "Example: dsvio eval --groundtruth mav0/state_groundtruth_estimate0/data.csv \\\n"
      "           --estimate traj.txt --align posyaw --json eval.json --plot eval.svg");
  cmd->add_option("--groundtruth,-g", args->groundtruth, "Ground-truth trajectory file")
      ->required();
  cmd->add_option("--estimate,-e", args->estimate, "Estimated trajectory file (TUM)")->required();
  cmd->add_option("--align", args->align,
                  "Alignment of the estimate before ATE: se3 (rigid), posyaw (position + yaw, "
                  "the 4 unobservable VIO directions), sim3 (with scale), none")
      ->check(CLI::IsMember({"se3", "posyaw", "sim3", "none"}))
      ->capture_default_str();
  cmd->add_option("--tolerance-ms", args->tolerance_ms,
                  "Max time [ms] between an estimate stamp and the ground-truth poses used for it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--n-to-align", args->n_to_align,
                  "Fit the alignment on the first N matched poses only (0: all)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--json", args->json, "Write the figures as JSON to FILE (only on success)");
  cmd->add_option("--plot", args->plot,
                  "Write an SVG plot (top view, position error over time) to FILE.svg");
  cmd->callback([args, &action] { action = [args] { return runEval(*args); }; });
}

}  // namespace dsvio::app
