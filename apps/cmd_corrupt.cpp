// `dsvio corrupt`: a faulted copy of a EuRoC ASL folder for robustness tests (dropped frames, IMU
// gaps and bad rows, dark or corrupt images, truncated files). The work is
// faults::corruptDataset(); this file parses options, prints a summary on stdout and, with --json,
// what was injected and what a reader of the copy should count.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "core/text_file.hpp"
#include "core/time.hpp"
#include "faults/faults_filter.hpp"

namespace dsvio::app {
namespace {

struct CorruptArgs {
  std::filesystem::path dataset, output, json;
  std::string faults;
  std::uint64_t seed = 0;
  bool overwrite = false;
};

int fail(const std::string& message) {
  std::cerr << "dsvio: error: " << message << "\n";
  return 1;
}

nlohmann::ordered_json reportJson(const CorruptArgs& a, const faults::CorruptionReport& r) {
  nlohmann::ordered_json injected = nlohmann::ordered_json::array();
  for (const faults::InjectedFault& f : r.faults) {
    nlohmann::ordered_json stamps = nlohmann::ordered_json::array();
    for (TimeNs t : f.stamps_ns) stamps.push_back(t);
    injected.push_back({{"fault", f.spec.text},
                        {"kind", faults::toString(f.spec.kind)},
                        {"start_s", f.spec.start_s},
                        {"duration_s", f.spec.duration_s ? *f.spec.duration_s : 0.0},
                        {"value", f.spec.value},
                        {"count", f.count},
                        {"unit", f.unit},
                        {"stamps_ns", stamps}});
  }
  const faults::ExpectedCounts& e = r.expected;
  nlohmann::ordered_json j;
  j["input"] = r.input_mav0.string();
  j["output"] = a.output.string();
  j["spec"] = a.faults;
  j["seed"] = a.seed;
  j["first_frame_ns"] = r.first_frame_ns;
  j["stereo_frames_in"] = r.stereo_frames_in;
  j["imu_rows_in"] = r.imu_rows_in;
  j["faults"] = injected;
  j["expected"] = {{"stereo_frames", e.stereo_frames},
                   {"frames_removed", e.frames_removed},
                   {"cam0_only", e.cam0_only},
                   {"missing_image_files", e.missing_image_files},
                   {"imu_rows", e.imu_rows},
                   {"imu_non_finite", e.imu_non_finite},
                   {"imu_out_of_order", e.imu_out_of_order},
                   {"frames_undecodable", e.frames_undecodable},
                   {"frames_black", e.frames_black},
                   {"frames_saturated", e.frames_saturated},
                   {"frames_brightness", e.frames_brightness},
                   {"frames_jittered", e.frames_jittered},
                   {"truncated_csv", e.truncated_csv}};
  j["expected_note"] =
      "counted on the written files with the pipeline's rules: an IMU row is refused when not "
      "finite, else when not after the last accepted row; frames_undecodable are stereo frames "
      "with a truncated or corrupt PNG";
  return j;
}

int runCorrupt(const CorruptArgs& a) {
  auto specs = faults::parseFaultSpec(a.faults);
  if (!specs) return fail(specs.message());
  faults::CorruptOptions o;
  o.input = a.dataset;
  o.output = a.output;
  o.faults = std::move(*specs);
  o.seed = a.seed;
  o.overwrite = a.overwrite;
  auto report = faults::corruptDataset(o);
  if (!report) return fail(report.message());
  if (!a.json.empty()) {
    const Status st = writeFileAtomically(a.json, reportJson(a, *report).dump(2) + "\n");
    if (!st) return fail(st.message());
  }
  for (const faults::InjectedFault& f : report->faults) {
    std::printf("%-24s %zu %s\n", f.spec.text.c_str(), f.count, f.unit.c_str());
  }
  const faults::ExpectedCounts& e = report->expected;
  std::printf(
      "%s: %zu of %zu stereo frames left, %zu IMU rows (%zu not finite, %zu out of order), %zu "
      "frames with an undecodable PNG%s%s\n",
      a.output.string().c_str(), e.stereo_frames, report->stereo_frames_in, e.imu_rows,
      e.imu_non_finite, e.imu_out_of_order, e.frames_undecodable,
      e.truncated_csv.empty() ? "" : ", truncated ", e.truncated_csv.c_str());
  return 0;
}

}  // namespace

void addCorruptCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<CorruptArgs>();
  CLI::App* cmd = app.add_subcommand(
      "corrupt",
      "Copy a EuRoC ASL folder with faults injected (dropped frames, IMU gaps, NaN and "
      "out-of-order IMU rows, dark, saturated or corrupt images, truncated files).");
  cmd->footer("--faults " + faults::faultSpecHelp() +
              "Output: OUT.partial while writing, renamed to OUT when complete; untouched files "
              "are hard links to the input. OUT/faults.txt records the SPEC and seed.\n"
              "--json FILE: every fault with the stamps it hit, and the counts a reader of OUT "
              "should see (frames left, IMU rows refused as not finite / out of order, frames "
              "with an undecodable PNG).\n"
              "Example: dsvio corrupt --dataset seq --output seq_faulted "
              "--faults drop_frames@5:1,imu_gap@8:0.3 --seed 1 --json injected.json");
  cmd->add_option("--dataset,-d", args->dataset, "EuRoC ASL folder (holding mav0/)")->required();
  cmd->add_option("--output,-o", args->output, "Output folder OUT (must not exist)")->required();
  cmd->add_option("--faults", args->faults, "Faults to inject: SPEC (see below)")->required();
  cmd->add_option("--seed", args->seed, "Seed of the random choices (default 0)");
  cmd->add_option("--json", args->json, "Write what was injected as JSON to FILE");
  cmd->add_flag("--overwrite", args->overwrite,
                "Replace an existing OUT once the copy is complete");
  cmd->callback([args, &action] { action = [args] { return runCorrupt(*args); }; });
}

}  // namespace dsvio::app
