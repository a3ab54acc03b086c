#include "suite/suite_sequences.hpp"

#include <algorithm>
#include <cstdio>

#include "core/log.hpp"
#include "sim/simulate.hpp"

namespace dsvio::suite {

namespace fs = std::filesystem;

std::string toString(SequenceKind kind) {
  switch (kind) {
    case SequenceKind::kSimulated:
      return "simulated";
    case SequenceKind::kReplay:
      return "replay";
    case SequenceKind::kRecorded:
      return "recorded";
  }
  return "?";
}

std::string toString(SuiteInit init) {
  return init == SuiteInit::kGroundTruth ? "groundtruth" : "own";
}

std::vector<SuiteSequence> simulatedSequences(const std::vector<fs::path>& trajectories, int seeds,
                                              double duration_s, const fs::path& work) {
  std::vector<SuiteSequence> out;
  char dur[32];
  std::snprintf(dur, sizeof dur, "%gs", duration_s);
  for (const fs::path& t : trajectories) {
    for (int seed = 0; seed < seeds; ++seed) {
      SuiteSequence s;
      s.name = t.stem().string() + "_s" + std::to_string(seed);
      s.key = s.name;
      s.kind = SequenceKind::kSimulated;
      s.init = SuiteInit::kGroundTruth;
      s.source = t;
      s.seed = static_cast<std::uint64_t>(seed);
      s.duration_s = duration_s;
      s.dir = work / (t.stem().string() + "_" + dur + "_seed" + std::to_string(seed));
      out.push_back(s);
    }
  }
  return out;
}

bool holdsImages(const fs::path& dir) {
  std::error_code ec;
  const fs::path data = dir / "mav0" / "cam0" / "data";
  if (!fs::is_directory(data, ec)) return false;
  for (const auto& e : fs::directory_iterator(data, ec)) {
    if (e.is_regular_file(ec)) return true;
  }
  return false;
}

Expected<std::vector<SuiteSequence>> replaySequences(const fs::path& replay_dir, std::uint64_t seed,
                                                     SuiteInit init, const fs::path& work) {
  std::error_code ec;
  if (!fs::is_directory(replay_dir, ec)) return makeError(replay_dir.string(), "not a folder");
  std::vector<fs::path> subs;
  fs::directory_iterator entries(replay_dir, ec);
  if (ec) return makeError(replay_dir.string(), "cannot list: " + ec.message());
  for (const auto& e : entries) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory(ec) || name.empty() || name[0] == '.') continue;
    if (name.size() > 8 && name.compare(name.size() - 8, 8, ".partial") == 0) continue;
    if (!fs::is_directory(e.path() / "mav0", ec)) {
      logger()->info("ablation: {}: no mav0/, not a sensor set; skipped", e.path().string());
      continue;
    }
    subs.push_back(e.path());
  }
  std::sort(subs.begin(), subs.end());
  if (subs.empty()) {
    return makeError(replay_dir.string(), "no EuRoC sensor set in it (sub-folders with mav0/)");
  }
  std::vector<SuiteSequence> out;
  for (const fs::path& sub : subs) {
    SuiteSequence s;
    s.name = sub.filename().string();
    s.key = s.name;
    s.init = init;
    s.source = sub;
    s.seed = seed;
    if (holdsImages(sub)) {
      s.kind = SequenceKind::kRecorded;
      s.dir = sub;
    } else {
      s.kind = SequenceKind::kReplay;
      s.dir = work / (s.name + "_replay_seed" + std::to_string(seed));
    }
    out.push_back(s);
  }
  return out;
}

Status prepareSequence(const SuiteSequence& s) {
  if (s.kind == SequenceKind::kRecorded) return Status::ok();
  std::error_code ec;
  if (fs::exists(s.dir / "mav0", ec)) return Status::ok();  // cached (simulate writes DIR last)
  fs::create_directories(s.dir.parent_path(), ec);
  if (ec) {
    return makeError(s.dir.parent_path().string(), "cannot create folder: " + ec.message());
  }
  sim::SimConfig config;
  if (s.kind == SequenceKind::kSimulated) {
    config.trajectory_file = s.source;
    config.duration_s = s.duration_s;
  } else {
    config.replay_dir = s.source;  // whole: duration 0
  }
  config.seed = s.seed;
  config.overwrite = true;  // a stale DIR.partial of an interrupted render is replaced
  logger()->info("ablation: rendering {}", s.dir.string());
  const auto summary = sim::simulate(config, s.dir);
  return summary ? Status::ok() : summary.error();
}

}  // namespace dsvio::suite
