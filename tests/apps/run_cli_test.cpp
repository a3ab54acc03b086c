// End-to-end tests of `dsvio run`: a run on a short simulated sequence (TUM, JSON, progress, ATE),
// bit-identical reruns, a killed run leaving a valid prefix, one-line errors for a missing dataset
// and a config typo (the real EuRoC subsets: run_cli_real_data_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "apps/run_cli.hpp"
#include "common/test_data.hpp"
#include "io/calibration_yaml.hpp"
#include "io/trajectory_io.hpp"

namespace dsvio::test {
namespace {

namespace fs = std::filesystem;

size_t lines(const std::string& s) {
  return static_cast<size_t>(std::count(s.begin(), s.end(), '\n'));
}

// A 3 s simulated sequence at half resolution (60 frames), made once per test that needs it.
fs::path simulatedSequence(const std::string& name, const std::string& extra_flags = "") {
  const fs::path seq = scratchDir(name) / "seq";
  const CliResult r =
      runDsvio("sim --output '" + seq.string() +
                   "' --profile mav --duration 3 --seed 2 --resolution-scale 0.5" + extra_flags,
               name + "_sim");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return seq;
}

TEST(RunCli, OnlineCalibrationJsonLogAndRefinedCamchain) {
  const fs::path seq = simulatedSequence("run_cli_calib");
  const fs::path dir = seq.parent_path();
  const CliResult r = runDsvio("run --dataset '" + seq.string() +
                                   "' --init groundtruth --online-calib all --calib-log '" +
                                   (dir / "calib.csv").string() + "' --write-calib '" +
                                   (dir / "camchain-imucam.yaml").string() + "' --json '" +
                                   (dir / "run.json").string() + "'",
                               "run_calib");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "run.json"));
  const auto& c = j.at("calibration");
  EXPECT_EQ(c.at("online_calib").get<std::string>(), "all");
  const double shift = c.at("timeshift_cam_imu_s").get<double>();
  const double shift_std = c.at("timeshift_cam_imu_std_s").get<double>();
  EXPECT_TRUE(std::isfinite(shift));
  EXPECT_GT(shift_std, 0.0);
  EXPECT_LT(shift_std, 0.005);  // the prior's 5 ms, reduced by the run
  const auto& T = c.at("cam0").at("T_cam_imu");
  ASSERT_EQ(T.size(), 16u);
  EXPECT_EQ(T[15].get<double>(), 1.0);
  EXPECT_EQ(c.at("cam0").at("rotation_std_deg").size(), 3u);
  EXPECT_EQ(c.at("cam0").at("translation_std_m").size(), 3u);
  // One CSV row per pose, after the header.
  const std::string csv = slurp(dir / "calib.csv");
  EXPECT_EQ(lines(csv), 61u);
  // The refined camchain holds the JSON's estimate.
  const auto back = io::readKalibrCamchain(dir / "camchain-imucam.yaml");
  ASSERT_TRUE(back.isOk()) << back.message();
  const Eigen::Matrix4d T_cam_imu = back->T_C0toI.inverse().matrix();
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(T_cam_imu(i / 4, i % 4), T[i].get<double>(), 1e-12);
  EXPECT_NEAR(nsToSec(back->timeshift_cam_imu_ns), shift, 1e-9);
  EXPECT_NE(r.out.find("calibration (all): timeshift_cam_imu"), std::string::npos) << r.out;
  // `all` estimates both cameras' intrinsics too: corrections with σ, written into the camchain.
  EXPECT_TRUE(c.at("estimated").at("intrinsics").get<bool>());
  const auto& k0 = c.at("cameras").at("cam0_intrinsics");
  ASSERT_EQ(k0.at("correction").size(), 4u);
  ASSERT_EQ(k0.at("std").size(), 4u);
  EXPECT_GT(k0.at("std")[0].get<double>(), 0.0);
  EXPECT_LT(k0.at("std")[0].get<double>(), 0.5);  // the prior's 0.5 px, reduced by the run
  EXPECT_NEAR(back->cam0.fx, k0.at("estimate")[0].get<double>(), 1e-9);
  EXPECT_NEAR(back->cam1.cy, c.at("cameras").at("cam1_intrinsics").at("estimate")[3].get<double>(),
              1e-9);
  EXPECT_TRUE(c.at("warnings").is_array());
}

TEST(RunCli, SimulatedSequenceGivesTumJsonProgressAndAte) {
  const fs::path seq = simulatedSequence("run_cli_sim");
  const fs::path dir = seq.parent_path();
  const CliResult r =
      runDsvio("run --dataset '" + seq.string() + "' --init groundtruth --output '" +
                   (dir / "traj.txt").string() + "' --json '" + (dir / "run.json").string() +
                   "' --frame-times '" + (dir / "times.csv").string() + "'",
               "run_sim");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto poses = io::readTum(dir / "traj.txt");
  ASSERT_TRUE(poses.isOk()) << poses.message();
  EXPECT_EQ(poses->size(), 60u);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "run.json"));
  EXPECT_EQ(j.at("frames").get<int>(), 60);
  EXPECT_EQ(j.at("poses_written").get<int>(), 60);
  EXPECT_EQ(j.at("init").get<std::string>(), "groundtruth");
  EXPECT_NE(j.at("init_note").get<std::string>().find("ground truth"), std::string::npos);
  EXPECT_DOUBLE_EQ(j.at("initialized_at_s").get<double>(), 0.0);
  EXPECT_EQ(j.at("resets").get<int>(), 0);
  EXPECT_EQ(j.at("mode").get<std::string>(), "smsckf");
  for (const char* stage : {"frontend", "estimator", "frontend_plus_estimator", "image_decode"}) {
    const auto& t = j.at("timing_ms").at(stage);
    EXPECT_EQ(t.at("count").get<int>(), 60) << stage;
    EXPECT_LE(t.at("p50").get<double>(), t.at("p99").get<double>()) << stage;
    EXPECT_GT(t.at("mean").get<double>(), 0.0) << stage;
  }
  // Per frame: CPU times and how the frame was estimated; the JSON sums them up per mode.
  std::istringstream times(slurp(dir / "times.csv"));
  std::string row;
  std::getline(times, row);
  EXPECT_EQ(row.substr(row.rfind(',') + 1), "mode");
  std::map<std::string, int> rows_per_mode;
  while (std::getline(times, row)) ++rows_per_mode[row.substr(row.rfind(',') + 1)];
  EXPECT_EQ(rows_per_mode["visual"] + rows_per_mode["inertial"], 60);
  EXPECT_GT(rows_per_mode["visual"], 50);
  for (const auto& [mode, n] : rows_per_mode) {
    EXPECT_EQ(j.at("timing_cpu_ms_per_mode").at(mode).at("count").get<int>(), n) << mode;
    EXPECT_EQ(j.at("odometry").at("frames_per_mode").at(mode).get<int>(), n) << mode;
  }
  EXPECT_GT(j.at("peak_rss_mb").get<double>(), 1.0);
  EXPECT_EQ(j.at("estimator").at("frames").get<int>(), 60);
  EXPECT_GT(j.at("estimator").at("updates").get<int>(), 0);
  const double ate = j.at("ate").at("se3").at("ate_rmse_m").get<double>();
  EXPECT_LT(ate, 0.10);
  EXPECT_NE(r.out.find("ATE RMSE (se3 alignment)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ATE RMSE (posyaw alignment)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("initialized (groundtruth)"), std::string::npos) << r.out;
  // Not a terminal: a progress line per 10 %, no carriage returns.
  EXPECT_NE(r.err.find("dsvio run: 60/60 frames (100%)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dsvio run: 6/60 frames (10%)"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos);

  // Determinism: a second run writes the same bytes.
  const CliResult again =
      runDsvio("run --dataset '" + seq.string() + "' --init groundtruth --output '" +
                   (dir / "traj2.txt").string() + "'",
               "run_sim2");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(slurp(dir / "traj.txt") == slurp(dir / "traj2.txt"));

  // Killed at any moment, the file is valid TUM and a prefix of the full run's.
  // On a loaded machine the process may not have opened its output by the first kill: try later.
  const std::string exe = DSVIO_EXE;
  for (const char* after_s : {"0.7", "2", "5"}) {
    const std::string cmd = std::string("timeout -s KILL ") + after_s + " " + exe +
                            " run --dataset '" + seq.string() + "' --init groundtruth --output '" +
                            (dir / "killed.txt").string() + "' 2>/dev/null";
    (void)std::system(cmd.c_str());
    if (fs::exists(dir / "killed.txt")) break;
  }
  const std::string killed = slurp(dir / "killed.txt");
  const auto partial = io::readTum(dir / "killed.txt");
  ASSERT_TRUE(partial.isOk()) << partial.message();
  EXPECT_EQ(slurp(dir / "traj.txt").compare(0, killed.size(), killed), 0);
}

// The mav profile cruises at about 1 m/s in a slow turn: the IMU alone cannot tell that from rest
// (constant velocity, low rate variance), the images can. Clean world: the airframe vibration of
// the default synthetic IMU is at the stillness limit already, and this is about the image veto.
TEST(RunCli, StaticInitOnASequenceThatNeverRestsSaysSo) {
  const fs::path seq = simulatedSequence("run_cli_static", " --clean");
  const CliResult r = runDsvio("run --dataset '" + seq.string() + "'", "run_static");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("0 poses"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("never initialized (static): "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the images move"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ATE: not computed"), std::string::npos) << r.out;
}

TEST(RunCli, MissingDatasetAndBadConfigFailWithOneLine) {
  const fs::path dir = scratchDir("run_cli_bad");
  expectOneLineError(runDsvio("run --dataset '" + (dir / "none").string() + "'", "run_missing"),
                     (dir / "none").string());
  std::ofstream(dir / "typo.yaml") << "tracker:\n  grid_rows: 4\n  grid_colls: 5\n";
  expectOneLineError(runDsvio("run --dataset '" + (dir / "none").string() + "' --config '" +
                                  (dir / "typo.yaml").string() + "'",
                              "run_typo"),
                     "typo.yaml:3: unknown key 'tracker.grid_colls' (did you mean "
                     "'tracker.grid_cols'?)");
  expectOneLineError(runDsvio("run", "run_nodataset"),
                     "give one input: --dataset DIR or --bag FILE");
  expectOneLineError(runDsvio("run --dataset x --bag y.bag", "run_twoinputs"),
                     "give one input: --dataset DIR or --bag FILE");
  const CliResult init = runDsvio("run --dataset x --init moving", "run_init");
  EXPECT_EQ(init.exit_code, 2);
  EXPECT_NE(init.err.find("unknown initialization mode 'moving' (available: static, groundtruth, "
                          "dynamic, auto)"),
            std::string::npos)
      << init.err;
  EXPECT_EQ(runDsvio("run --dataset x --mode ekf", "run_mode").exit_code, 2);
}

TEST(RunCli, PrintConfigReadsBackAndMergesAFile) {
  const fs::path dir = scratchDir("run_cli_config");
  const CliResult defaults = runDsvio("run --print-config", "run_printcfg");
  ASSERT_EQ(defaults.exit_code, 0) << defaults.err;
  EXPECT_NE(defaults.out.find("  window: 20"), std::string::npos) << defaults.out;
  std::ofstream(dir / "all.yaml") << defaults.out;
  std::ofstream(dir / "one.yaml") << "estimator:\n  window: 12\n";
  const CliResult same = runDsvio(
      "run --print-config --config '" + (dir / "all.yaml").string() + "'", "run_printcfg2");
  ASSERT_EQ(same.exit_code, 0) << same.err;
  EXPECT_EQ(withoutOrigins(same.out), defaults.out);
  EXPECT_TRUE(contains(same.out, "  window: 20  # camera clones N  # from: file\n")) << same.out;
  const CliResult one = runDsvio(
      "run --print-config --config '" + (dir / "one.yaml").string() + "'", "run_printcfg3");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.out.find("  window: 12"), std::string::npos);
  EXPECT_EQ(one.out.find("  grid_rows: 4  # from:"), std::string::npos) << one.out;
}

// --imu-rate-output: a pose at every IMU sample after the start (TUM, stamps increasing) that
// continues from each frame's pose; an unwritable path is a one-line error that leaves no file.
TEST(RunCli, ImuRateOutputIsTumAtImuRateAndFollowsTheFramePoses) {
  const fs::path seq = simulatedSequence("run_cli_imu_rate");
  const fs::path dir = seq.parent_path();
  const CliResult r = runDsvio("run --dataset '" + seq.string() +
                                   "' --init groundtruth --output '" + (dir / "traj.txt").string() +
                                   "' --imu-rate-output '" + (dir / "imu.txt").string() + "'",
                               "run_imu_rate");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto frames = io::readTum(dir / "traj.txt");
  const auto imu = io::readTum(dir / "imu.txt");
  ASSERT_TRUE(frames.isOk() && imu.isOk());
  ASSERT_EQ(frames->size(), 60u);
  // 3 s of 200 Hz IMU after a start at the first frame: about 10 poses per frame.
  EXPECT_GT(imu->size(), 8 * frames->size());
  EXPECT_LT(imu->size(), 12 * frames->size());
  for (size_t i = 1; i < imu->size(); ++i) ASSERT_GT((*imu)[i].t_ns, (*imu)[i - 1].t_ns) << i;
  // The first IMU-rate pose after a frame continues from that frame's updated pose: apart by the
  // motion over one IMU period (5 ms at ~1 m/s), not by a correction.
  size_t matched = 0;
  for (const StampedPose& f : *frames) {
    const auto next = std::upper_bound(imu->begin(), imu->end(), f.t_ns,
                                       [](TimeNs t, const StampedPose& p) { return t < p.t_ns; });
    if (next == imu->end()) continue;
    ++matched;
    EXPECT_LT((next->pose.p_IinG - f.pose.p_IinG).norm(), 0.01) << f.t_ns;
  }
  EXPECT_GE(matched, 59u);

  const CliResult bad =
      runDsvio("run --dataset '" + seq.string() + "' --init groundtruth --output '" +
                   (dir / "traj2.txt").string() + "' --imu-rate-output '" +
                   (dir / "no_dir" / "imu.txt").string() + "'",
               "run_imu_rate_bad");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_NE(bad.err.find("imu.txt"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "no_dir" / "imu.txt"));
}

}  // namespace
}  // namespace dsvio::test
