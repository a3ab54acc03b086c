// The sequences of an evaluation suite (`dsvio ablation`) and their rendering cache.
//
// Three kinds of sequence:
//   - simulated: rendered along a trajectory file (TUM/EuRoC) for `duration_s` with one seed;
//   - replay: a EuRoC sensor set without images (like ../shared/data/euroc_sensors/*) rendered
//     along its ground truth with its real IMU and camera stamps (sim/replay.hpp, what
//     `dsvio sim --replay` does), whole;
//   - recorded: a EuRoC ASL folder that holds images (a real recording, or a replay rendered
//     before), used as it is.
// Rendered kinds go to a folder under the work folder named after what makes them (trajectory,
// duration, seed / sensor set, seed) and are reused when that folder exists: simulate() writes
// DIR.partial and renames it when complete, so an existing DIR is a finished render.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/status.hpp"

namespace dsvio::suite {

enum class SequenceKind { kSimulated, kReplay, kRecorded };
std::string toString(SequenceKind kind);  // "simulated", "replay", "recorded"

// How the configurations start on a sequence: from its ground truth (estimator accuracy alone),
// or each with its own initializer (SuiteConfiguration::own_init).
enum class SuiteInit { kGroundTruth, kOwn };
std::string toString(SuiteInit init);  // "groundtruth", "own"

struct SuiteSequence {
  std::string name;  // the table's label
  std::string key;   // what other systems' trajectory files are named after (DIR/<key>.txt)
  SequenceKind kind = SequenceKind::kSimulated;
  SuiteInit init = SuiteInit::kGroundTruth;
  std::filesystem::path source;  // the trajectory file, the sensor set or the recorded folder
  std::uint64_t seed = 0;        // of the render
  double duration_s = 0.0;       // of a simulated render
  std::filesystem::path dir;     // the ASL folder the suite runs on
};

// Simulated sequences: each trajectory file × seeds 0..seeds-1, `duration_s` each, cached in
// `work`. Named "<stem>_s<seed>".
std::vector<SuiteSequence> simulatedSequences(
    const std::vector<std::filesystem::path>& trajectories, int seeds, double duration_s,
    const std::filesystem::path& work);

// One sequence per sub-folder of `replay_dir` that holds mav0/ (sorted by name; names ending in
// ".partial" and hidden ones skipped): recorded where it holds images (mav0/cam0/data/ not
// empty), else a replay rendered with `seed` into work/<name>_replay_seed<seed>. Named after the
// sub-folder. Errors: not a folder, or no sensor set in it.
Expected<std::vector<SuiteSequence>> replaySequences(const std::filesystem::path& replay_dir,
                                                     std::uint64_t seed, SuiteInit init,
                                                     const std::filesystem::path& work);

// True when `dir`/mav0/cam0/data holds at least one file.
bool holdsImages(const std::filesystem::path& dir);

// Renders a simulated or replay sequence into its `dir` unless it is there already (a recorded
// one needs nothing). Errors: those of sim::simulate (one line naming the file).
Status prepareSequence(const SuiteSequence& sequence);

}  // namespace dsvio::suite
