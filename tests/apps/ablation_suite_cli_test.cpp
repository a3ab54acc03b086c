// `dsvio ablation --replay-dir / --estimates / --configs`: a folder of sensor sets becomes the
// suite (the default trajectories and real clip left out), another system's trajectories become a
// column of the paper-form table with the ATE of their known error, and bad suite input is a
// one-line error.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/run_cli.hpp"
#include "common/sensor_sets.hpp"
#include "common/test_data.hpp"
#include "io/trajectory_io.hpp"

namespace dsvio::test {
namespace {

namespace fs = std::filesystem;

TEST(AblationSuiteCli, ReplayDirAndEstimatesGiveThePaperTable) {
  const fs::path dir = scratchDir("ablation_suite_cli");
  const fs::path set = makeStraightLineSensorSet(dir / "sets", "line", 1.0, 0.25);
  // The other system's trajectory is made from the sensor set's ground truth; the replay writes
  // those rows with its ground-truth error (1 mm RMS per axis), which adds at most about
  // |e|²/(2·0.02 m) ≈ 1e-4 m to the 0.02 m offset.
  auto gt = io::readTrajectory(set / "mav0" / "state_groundtruth_estimate0" / "data.csv");
  ASSERT_TRUE(gt.isOk()) << gt.message();
  fs::create_directories(dir / "ov");
  ASSERT_TRUE(io::writeTum(dir / "ov" / "line.txt", offsetEstimate(*gt, 0.02)).isOk());
  const std::string args = "ablation --replay-dir '" + (dir / "sets").string() +
                           "' --configs none --estimates 'ov=" + (dir / "ov").string() +
                           "' --work '" + (dir / "work").string() + "' --output-json '" +
                           (dir / "a.json").string() + "'";
  const CliResult r = runDsvio(args, "ablation_suite");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "ATE RMSE se3 [m] per sequence and system:\n\n| sequence | ov |\n"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "| line | 0.0200 |")) << r.out;
  EXPECT_FALSE(contains(r.out, "| configuration |")) << r.out;  // no configuration ran
  EXPECT_TRUE(contains(r.err, "rendering")) << r.err;

  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "a.json"));
  ASSERT_EQ(j.at("sequences").size(), 1u);  // no default trajectories or real clip
  const auto& seq = j.at("sequences").at(0);
  EXPECT_EQ(seq.at("name").get<std::string>(), "line");
  EXPECT_EQ(seq.at("kind").get<std::string>(), "replay");
  EXPECT_NEAR(seq.at("estimates").at("ov").at("ate_se3_m").get<double>(), 0.02, 1.5e-4);
  EXPECT_NEAR(seq.at("estimates").at("ov").at("ate_posyaw_m").get<double>(), 0.02, 1.5e-4);
  // Its orientation is the sensor set's: the tilt is the replay's ground-truth error alone
  // (0.05° RMS per axis).
  EXPECT_LT(seq.at("estimates").at("ov").at("tilt_rmse_deg").get<double>(), 0.2);
  EXPECT_EQ(j.at("estimates").at(0).at("name").get<std::string>(), "ov");
}

// The suite runs a replay as `dsvio run` does: the same trajectory, so the same ATE to the bit.
TEST(AblationSuiteCli, ReplayColumnIsWhatDsvioRunGives) {
  const fs::path dir = scratchDir("ablation_suite_run");
  makeStraightLineSensorSet(dir / "sets", "line", 2.0);
  const CliResult suite =
      runDsvio("ablation --replay-dir '" + (dir / "sets").string() +
                   "' --configs dsvio --replay-init groundtruth --work '" +
                   (dir / "work").string() + "' --output-json '" + (dir / "a.json").string() + "'",
               "ablation_suite_run");
  ASSERT_EQ(suite.exit_code, 0) << suite.err;
  // No simulated sequence: no summary over them.
  EXPECT_TRUE(contains(suite.out, "| configuration | line |\n|---|---|\n| dsvio off/keyframe | "))
      << suite.out;
  const fs::path replay = dir / "work" / "line_replay_seed1";
  const CliResult run =
      runDsvio("run --dataset '" + replay.string() + "' --mode dsvio --init groundtruth --json '" +
                   (dir / "run.json").string() + "'",
               "ablation_suite_run");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json a = nlohmann::json::parse(slurp(dir / "a.json"));
  const nlohmann::json r = nlohmann::json::parse(slurp(dir / "run.json"));
  const auto& cell = a.at("sequences").at(0).at("results").at("dsvio off/keyframe");
  ASSERT_TRUE(cell.at("ate_se3_m").is_number()) << cell.dump();
  EXPECT_EQ(cell.at("ate_se3_m").get<double>(),
            r.at("ate").at("se3").at("ate_rmse_m").get<double>());
  EXPECT_EQ(cell.at("ate_posyaw_m").get<double>(),
            r.at("ate").at("posyaw").at("ate_rmse_m").get<double>());
  EXPECT_EQ(cell.at("tilt_rmse_deg").get<double>(),
            r.at("ate").at("se3").at("tilt_rmse_deg").get<double>());
  EXPECT_EQ(cell.at("poses").get<int>(), r.at("poses_written").get<int>());
}

TEST(AblationSuiteCli, BadSuiteInputIsAOneLineError) {
  const fs::path dir = scratchDir("ablation_suite_bad");
  fs::create_directories(dir / "sets" / "a" / "mav0");
  const std::string base = "ablation --work '" + (dir / "work").string() + "' --replay-dir '" +
                           (dir / "sets").string() + "' ";
  const auto error = [&](const std::string& flags) {
    const CliResult r = runDsvio(base + flags, "ablation_suite_bad");
    EXPECT_EQ(r.exit_code, 1) << flags << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    return r.err;
  };
  EXPECT_TRUE(contains(error("--estimates ov"), "--estimates: 'ov' is not NAME=DIR"));
  EXPECT_TRUE(contains(error("--configs vins"), "unknown configuration 'vins' (known: smsckf, "));
  EXPECT_TRUE(contains(error("--configs none"), "--configs none and no --estimates"));
  EXPECT_TRUE(contains(error("--estimates 'ov=" + (dir / "nope").string() + "'"),
                       (dir / "nope").string() + ": --estimates ov: not a folder"));
  const CliResult missing =
      runDsvio("ablation --replay-dir '" + (dir / "none").string() + "'", "ablation_suite_bad");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_TRUE(contains(missing.err, (dir / "none").string() + ": not a folder")) << missing.err;
  EXPECT_FALSE(fs::exists(dir / "work"));  // nothing written before the input is known good
  EXPECT_EQ(runDsvio(base + "--replay-init moving", "ablation_suite_bad").exit_code, 2);
}

}  // namespace
}  // namespace dsvio::test
