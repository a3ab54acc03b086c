// What the end-to-end robustness tests share: the clean 16 s rendered sequence (made once per
// build tree with `dsvio sim`), runs of `dsvio run` on it and on faulted copies, and readers of
// what `dsvio corrupt` and `dsvio run` report.
#pragma once

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/run_cli.hpp"
#include "core/types.hpp"
#include "io/trajectory_io.hpp"
#include "robustness/robustness_shared.hpp"

namespace dsvio::test {

// A rendered sequence `name` made with `sim_args` (once per build tree).
inline fs::path sharedSequence(const std::string& name, const std::string& sim_args,
                               std::string* failure) {
  const fs::path seq = robustnessSharedDir() / name;
  *failure = onceUnderLock(name, [&]() -> std::string {
    const CliResult r =
        runDsvio("sim --output '" + seq.string() + "' --overwrite " + sim_args, "rob_" + name);
    return r.exit_code == 0 ? "" : "dsvio sim failed: " + r.err;
  });
  return seq;
}

// 16 s at full resolution (320 stereo frames): the clean sequence every fault run is compared to.
inline fs::path cleanSequence(std::string* failure) {
  return sharedSequence("clean", "--profile mav --duration 16 --seed 3", failure);
}

struct RunOutcome {
  CliResult cli;
  nlohmann::json json;  // null unless the run wrote it
  std::vector<StampedPose> poses;
  std::string tum_problem;  // "" when the TUM file read back
};

inline RunOutcome runOdometry(const fs::path& dataset, const fs::path& out_dir,
                              const std::string& name) {
  fs::create_directories(out_dir);
  RunOutcome o;
  const fs::path traj = out_dir / "traj.txt", json = out_dir / "run.json";
  o.cli = runDsvio("run --dataset '" + dataset.string() + "' --init groundtruth --output '" +
                       traj.string() + "' --json '" + json.string() + "'",
                   name);
  if (fs::exists(json)) o.json = nlohmann::json::parse(slurp(json));
  const auto poses = io::readTum(traj);
  if (poses) {
    o.poses = *poses;
  } else {
    o.tum_problem = poses.message();
  }
  return o;
}

// The run on the clean sequence, made once (its JSON and TUM kept in the shared folder).
inline RunOutcome cleanRun(std::string* failure) {
  const fs::path seq = cleanSequence(failure);
  const fs::path dir = robustnessSharedDir() / "clean_run";
  if (!failure->empty()) return {};
  *failure = onceUnderLock("clean_run", [&]() -> std::string {
    const RunOutcome o = runOdometry(seq, dir, "rob_clean_run");
    return o.cli.exit_code == 0 ? "" : "dsvio run on the clean sequence failed: " + o.cli.err;
  });
  RunOutcome o;
  o.cli.exit_code = 0;
  if (fs::exists(dir / "run.json")) o.json = nlohmann::json::parse(slurp(dir / "run.json"));
  const auto poses = io::readTum(dir / "traj.txt");
  if (poses) o.poses = *poses;
  return o;
}

// A count of the run JSON's "skipped" section by cause; while that section does not exist yet,
// the same count from the older keys ("odometry", "decode_failures").
inline long long skippedCount(const nlohmann::json& run, const std::string& key) {
  if (run.contains("skipped") && run["skipped"].contains(key)) {
    return run["skipped"][key].get<long long>();
  }
  const nlohmann::json& od = run.at("odometry");
  if (key == "imu_non_finite") return od.at("imu_rejected_non_finite").get<long long>();
  if (key == "imu_out_of_order") return od.at("imu_rejected_out_of_order").get<long long>();
  if (key == "frames_decode_failed") return run.at("decode_failures").get<long long>();
  return od.at(key).get<long long>();  // frames_refused, frames_without_imu, frames_late, ...
}

inline double ateSe3(const nlohmann::json& run) {
  if (!run.contains("ate") || run["ate"].is_null()) return NAN;
  return run["ate"]["se3"]["ate_rmse_m"].get<double>();
}

// Empty when every pose is finite with unit quaternion and time strictly increasing.
inline std::string trajectoryProblem(const std::vector<StampedPose>& poses) {
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Pose& p = poses[i].pose;
    if (!p.p_IinG.allFinite() || !p.q_ItoG.coeffs().allFinite()) {
      return "pose " + std::to_string(i) + " not finite";
    }
    if (std::abs(p.q_ItoG.norm() - 1.0) > 1e-6) return "pose " + std::to_string(i) + " not unit";
    if (i > 0 && poses[i].t_ns <= poses[i - 1].t_ns) {
      return "pose " + std::to_string(i) + " not after the previous one";
    }
  }
  return "";
}

}  // namespace dsvio::test
