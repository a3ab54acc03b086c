// Running an evaluation suite: every configuration on every sequence (suite_sequences.hpp), each
// frame decoded once and fed to all configurations (pipeline/sequence_feed.hpp), and other
// systems' trajectories (TUM files named after the sequences) scored by the same evaluation
// (sequence_eval.hpp), so that they become columns beside ours.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/timing_summary.hpp"
#include "core/types.hpp"
#include "pipeline/odometry_config.hpp"
#include "pipeline/sequence_feed.hpp"
#include "suite/suite_sequences.hpp"

namespace dsvio::suite {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// RPE is reported over this segment length (the EuRoC papers' longest common one).
constexpr double kRpeSegmentM = 10.0;
// A run counts as diverged where its se3-aligned position error exceeds this anywhere.
constexpr double kDivergedErrorM = 1.0;

struct SuiteConfiguration {
  std::string name;
  pipeline::OdometryConfig config;  // its init is the configuration's own start
  bool baseline = false;            // the reference other rows are compared with
};

// The ablation grid: `baseline` as "smsckf", then `dsvio` with each attitude coupling {off,
// cascade, joint} × clone policy {smsckf, keyframe}, named "dsvio <coupling>/<policy>".
std::vector<SuiteConfiguration> ablationConfigurations(const pipeline::OdometryConfig& baseline,
                                                       const pipeline::OdometryConfig& dsvio);
// The grid over the presets (pipeline/presets.hpp): smsckf's as the baseline, dsvio's varied.
std::vector<SuiteConfiguration> ablationConfigurations();
std::string gridName(pipeline::AttitudeMode attitude, estimator::ClonePolicyKind clone_policy);
// The grid row that is the dsvio preset ("dsvio off/keyframe").
std::string dsvioPresetName();

// The configurations named in `names` (exact names; "dsvio": dsvioPresetName()), in that order.
// Errors: an unknown name (listing the known ones), or a name given twice.
Expected<std::vector<SuiteConfiguration>> selectConfigurations(
    const std::vector<SuiteConfiguration>& all, const std::vector<std::string>& names);

// Another system's trajectories: DIR/<sequence key>.txt (or .tum), TUM or EuRoC CSV.
struct EstimateSource {
  std::string name;
  std::filesystem::path dir;
};

// Figures of one trajectory on one sequence (NaN where there are none; `note` says why).
struct Cell {
  double ate_se3 = kNaN, ate_posyaw = kNaN;
  double ate_max_m = kNaN;      // se3-aligned
  double rot_rmse_deg = kNaN;   // se3-aligned
  double tilt_rmse_deg = kNaN;  // roll and pitch, before any alignment (eval::tiltRmseDeg)
  double rpe_m = kNaN;          // translation RMSE over kRpeSegmentM, se3-aligned pairs
  size_t poses = 0;
  double poses_fraction = kNaN;  // poses / stereo frames of the sequence
  // Ours only:
  TimingSummary ms;      // frontend + estimator wall time per frame
  TimingSummary cpu_ms;  // the same as the frame thread's CPU time (what a loaded machine hides)
  std::uint64_t resets = 0;
  double initialized_at_s = kNaN;  // first initialization after the first frame
  std::string init_method;         // how the first start was made
  bool diverged = false;           // ate_max_m > kDivergedErrorM
  std::string note;
};

struct Column {
  std::string error;  // the sequence could not be made or opened
  size_t frames = 0;
  std::vector<Cell> cells;      // one per configuration
  std::vector<Cell> estimates;  // one per estimate source
};

struct SuiteOptions {
  std::vector<SuiteSequence> sequences;
  std::vector<SuiteConfiguration> configurations;
  std::vector<EstimateSource> estimates;
  int jobs = 1;  // sequences processed in parallel
  // Progress of sequence k (may be empty); called from the worker threads.
  std::function<pipeline::FeedProgress(size_t, const SuiteSequence&)> progress;
};

struct SuiteResult {
  std::vector<SuiteSequence> sequences;
  std::vector<SuiteConfiguration> configurations;
  std::vector<EstimateSource> estimates;
  std::vector<Column> columns;  // one per sequence
};

// The estimate files of each source for each sequence, read up front so that a bad file fails
// before hours of running. [source][sequence]; empty where the source has no file for it.
using EstimateTrajectories = std::vector<std::vector<std::vector<StampedPose>>>;
// Errors: a source folder that does not exist or holds a file for no sequence, an unreadable or
// malformed file (one line naming it).
Expected<EstimateTrajectories> loadEstimates(const std::vector<EstimateSource>& sources,
                                             const std::vector<SuiteSequence>& sequences);

// Renders what is not cached, runs and scores. Errors: those of loadEstimates. A sequence that
// cannot be rendered or opened is a column with `error` set (and a warning).
Expected<SuiteResult> runSuite(const SuiteOptions& options);

}  // namespace dsvio::suite
