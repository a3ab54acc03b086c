// `dsvio run --init groundtruth` on faulted copies (`dsvio corrupt`) of one clean 16 s rendered
// sequence (320 stereo frames). For each fault kind: exit 0, every TUM pose finite with strictly
// increasing time, the run's skipped counts equal what `dsvio corrupt` reports it injected (and
// that equals the closed form of the SPEC), and ATE(faulted) <= 2 * ATE(clean) + 5 mm (the floor
// because the clean ATE is a few mm and a 2x bound on it would test noise). Each test appends its
// row of the table fault -> ATE clean, ATE faulted, resets to <build>/test_scratch/
// robustness_shared/table/ (scripts/robustness_table.sh prints it).
//
// NaN/duplicate/out-of-order IMU rows, a truncated CSV and a listed image file that is missing go
// through `dsvio run`'s lenient open (io::EurocOpenOptions::lenient) and are counted by the run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "robustness/robustness_fixture.hpp"

namespace dsvio::test {
namespace {

constexpr double kAteFloor_m = 0.005;

struct FaultRun {
  CliResult corrupt;
  nlohmann::json injected;  // dsvio corrupt --json
  RunOutcome run, clean;
};

FaultRun runFault(const std::string& name, const std::string& spec, int seed = 1) {
  FaultRun fr;
  std::string failure;
  const fs::path clean = cleanSequence(&failure);
  EXPECT_TRUE(failure.empty()) << failure;
  fr.clean = cleanRun(&failure);
  EXPECT_TRUE(failure.empty()) << failure;
  const fs::path dir = scratchDir("fault_run_" + name);
  const fs::path out = dir / "seq", json = dir / "injected.json";
  fr.corrupt = runDsvio("corrupt --dataset '" + clean.string() + "' --output '" + out.string() +
                            "' --faults '" + spec + "' --seed " + std::to_string(seed) +
                            " --json '" + json.string() + "'",
                        "rob_corrupt_" + name);
  EXPECT_EQ(fr.corrupt.exit_code, 0) << fr.corrupt.err;
  if (fr.corrupt.exit_code != 0) return fr;
  fr.injected = nlohmann::json::parse(slurp(json));
  fr.run = runOdometry(out, dir / "run", "rob_run_" + name);
  return fr;
}

long long expected(const FaultRun& fr, const std::string& key) {
  return fr.injected.at("expected").at(key).get<long long>();
}

long long injectedCount(const FaultRun& fr, std::size_t fault) {
  return fr.injected.at("faults").at(fault).at("count").get<long long>();
}

long long frames(const RunOutcome& o) { return o.json.at("frames").get<long long>(); }

void recordRow(const std::string& name, const std::string& spec, const FaultRun& fr) {
  const fs::path dir = robustnessSharedDir() / "table";
  fs::create_directories(dir);
  char line[512];
  std::snprintf(line, sizeof line, "%-22s | %-44s | %.4f | %.4f | %lld\n", name.c_str(),
                spec.c_str(), ateSe3(fr.clean.json), ateSe3(fr.run.json),
                fr.run.json.value("resets", -1LL));
  std::ofstream(dir / (name + ".txt")) << line;
  std::printf("FAULT-TABLE %s", line);
}

// The run went through and the trajectory is sound and accurate. `drift_allowance_m`: what the
// fault itself costs in position on top of that (e.g. an outage run on the IMU alone).
void expectRecovered(const std::string& name, const std::string& spec, const FaultRun& fr,
                     double drift_allowance_m = 0.0) {
  ASSERT_EQ(fr.run.cli.exit_code, 0) << fr.run.cli.err;
  ASSERT_TRUE(fr.run.tum_problem.empty()) << fr.run.tum_problem;
  ASSERT_FALSE(fr.run.poses.empty());
  EXPECT_EQ(trajectoryProblem(fr.run.poses), "");
  EXPECT_EQ(fr.run.json.at("poses_written").get<std::size_t>(), fr.run.poses.size());
  const double clean = ateSe3(fr.clean.json), faulted = ateSe3(fr.run.json);
  ASSERT_TRUE(std::isfinite(clean) && std::isfinite(faulted)) << fr.run.json.dump();
  EXPECT_LE(faulted, 2.0 * clean + kAteFloor_m + drift_allowance_m) << "clean " << clean;
  recordRow(name, spec, fr);
}

// Also the CTest fixture that makes the shared clean sequence and run (see CMakeLists.txt).
TEST(RobustnessRun, CleanSequenceRunsCleanly) {
  std::string failure;
  const RunOutcome clean = cleanRun(&failure);
  ASSERT_TRUE(failure.empty()) << failure;
  EXPECT_EQ(trajectoryProblem(clean.poses), "");
  EXPECT_GT(clean.poses.size(), 300U);  // 320 frames rendered, the first ones initialize
  EXPECT_TRUE(std::isfinite(ateSe3(clean.json)));
}

TEST(RobustnessRun, DroppedFramesSingleAndOneSecondBurst) {
  const std::string spec = "drop_frames@5,drop_frames@8:1";
  const FaultRun fr = runFault("drop_frames", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(injectedCount(fr, 0), 1);
  EXPECT_EQ(injectedCount(fr, 1), 20);  // 1 s at 20 Hz
  expectRecovered("drop_frames", spec, fr);
  EXPECT_EQ(frames(fr.run), frames(fr.clean) - 21);
  EXPECT_EQ(expected(fr, "frames_removed"), 21);
}

TEST(RobustnessRun, MissingRightImages) {
  const std::string spec = "drop_right@6:0.2";
  const FaultRun fr = runFault("drop_right", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(injectedCount(fr, 0), 4);
  expectRecovered("drop_right", spec, fr);
  EXPECT_EQ(frames(fr.run), frames(fr.clean));  // left-only frames run on cam0 alone
  EXPECT_EQ(fr.run.json.at("resets").get<int>(), 0);
}

TEST(RobustnessRun, RightCameraLostSixSecondsRunsMonocularAndReturnsToStereo) {
  // 120 frames without a right image: monocular updates from cam0 through them (no reset, a pose
  // per frame, the accuracy of the clean run), stereo again after.
  const std::string spec = "drop_right@4:6";
  const FaultRun fr = runFault("drop_right_6s", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(injectedCount(fr, 0), 120);
  expectRecovered("drop_right_6s", spec, fr);
  EXPECT_EQ(fr.run.json.at("resets").get<int>(), 0);
  EXPECT_EQ(fr.run.json.at("poses_written"), fr.clean.json.at("poses_written"));
  const auto& modes = fr.run.json.at("odometry").at("frames_per_mode");
  // Most outage frames get a cam0 update; the others (no track due, or too little parallax for
  // a monocular triangulation) are single frames on the IMU, never a long inertial span.
  EXPECT_GE(modes.at("mono").get<int>(), 60);
  EXPECT_LE(modes.at("mono").get<int>(), 120);
  EXPECT_LE(fr.run.json.at("odometry").at("longest_inertial_frames").get<int>(), 5);
  EXPECT_EQ(fr.clean.json.at("odometry").at("frames_per_mode").at("mono").get<int>(), 0);
  // After the outage: stereo frames again (the clean run's visual frames minus the outage's).
  EXPECT_GE(modes.at("visual").get<int>() + 120,
            fr.clean.json.at("odometry").at("frames_per_mode").at("visual").get<int>());
}

TEST(RobustnessRun, MissingRightImageFileListedInTheCsv) {
  const std::string spec = "drop_right@6=file";
  const FaultRun fr = runFault("drop_right_file", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(expected(fr, "missing_image_files"), 1);
  expectRecovered("drop_right_file", spec, fr);
  // The frame runs on cam0 alone: none is lost.
  EXPECT_EQ(frames(fr.run), frames(fr.clean));
  EXPECT_EQ(skippedCount(fr.run.json, "frames_decode_failed"), 0);
}

TEST(RobustnessRun, ImuGapsOf50To500Ms) {
  const std::string spec = "imu_gap@5:0.05,imu_gap@8:0.3,imu_gap@11:0.5";
  const FaultRun fr = runFault("imu_gap", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(injectedCount(fr, 0), 9);  // rows strictly inside, 200 Hz
  EXPECT_EQ(injectedCount(fr, 1), 59);
  EXPECT_EQ(injectedCount(fr, 2), 99);
  expectRecovered("imu_gap", spec, fr);
  EXPECT_EQ(fr.run.json.at("odometry").at("imu_pushed").get<long long>(),
            fr.clean.json.at("odometry").at("imu_pushed").get<long long>() - 167);
  // Frames inside a gap are more than max_frame_extrapolation_s (20 ms) past the last sample:
  // 0 + 5 + 9 frames on the 50 ms grid.
  EXPECT_EQ(skippedCount(fr.run.json, "frames_without_imu"), 14);
  EXPECT_EQ(frames(fr.run), frames(fr.clean));
}

TEST(RobustnessRun, DuplicatedImuRows) {
  const std::string spec = "imu_dup@6:0.1";
  const FaultRun fr = runFault("imu_dup", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(injectedCount(fr, 0), 20);
  EXPECT_EQ(expected(fr, "imu_out_of_order"), 20);
  expectRecovered("imu_dup", spec, fr);
  EXPECT_EQ(skippedCount(fr.run.json, "imu_out_of_order"), 20);
}

TEST(RobustnessRun, OutOfOrderImuRows) {
  const std::string spec = "imu_swap@7:0.1";
  const FaultRun fr = runFault("imu_swap", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(injectedCount(fr, 0), 10);  // pairs in 0.1 s of 200 Hz rows
  EXPECT_EQ(expected(fr, "imu_out_of_order"), 10);
  expectRecovered("imu_swap", spec, fr);
  EXPECT_EQ(skippedCount(fr.run.json, "imu_out_of_order"), 10);
}

TEST(RobustnessRun, NanAndInfImuValues) {
  const std::string spec = "nan_imu@6:0.05,inf_imu@9";
  const FaultRun fr = runFault("nan_inf_imu", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(injectedCount(fr, 0), 10);
  EXPECT_EQ(injectedCount(fr, 1), 1);
  EXPECT_EQ(expected(fr, "imu_non_finite"), 11);
  expectRecovered("nan_inf_imu", spec, fr);
  EXPECT_EQ(skippedCount(fr.run.json, "imu_non_finite"), 11);
}

TEST(RobustnessRun, TimestampJitter) {
  const std::string spec = "jitter@2:14=2";
  const FaultRun fr = runFault("jitter", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(injectedCount(fr, 0), 280);
  expectRecovered("jitter", spec, fr);
  EXPECT_EQ(frames(fr.run), frames(fr.clean));
  EXPECT_EQ(skippedCount(fr.run.json, "frames_late"), 0);
  EXPECT_EQ(skippedCount(fr.run.json, "frames_without_imu"), 0);
}

TEST(RobustnessRun, BlackFramesHalfSecond) {
  const std::string spec = "black@6:0.5";
  const FaultRun fr = runFault("black", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(expected(fr, "frames_black"), 10);
  expectRecovered("black", spec, fr);
  EXPECT_EQ(frames(fr.run), frames(fr.clean));
  EXPECT_EQ(skippedCount(fr.run.json, "frames_refused"), 0);
}

TEST(RobustnessRun, LensCapThreeSecondsRunsOnTheImuAndRecovers) {
  // 60 black frames: the filter propagates on the IMU through them (a pose per frame, no reset)
  // and visual updates resume after.
  const std::string spec = "black@5:3";
  const FaultRun fr = runFault("black_3s", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(expected(fr, "frames_black"), 60);
  // Position is unobservable, so the outage's drift stays: 3 s on the accelerometer with a bias
  // error of 0.05 m/s² drift 0.5 * 0.05 * 3² = 0.225 m.
  expectRecovered("black_3s", spec, fr, 0.5 * 0.05 * 3.0 * 3.0);
  EXPECT_EQ(fr.run.json.at("resets").get<int>(), 0);
  EXPECT_EQ(fr.run.json.at("poses_written"), fr.clean.json.at("poses_written"));
  const auto& odometry = fr.run.json.at("odometry");
  EXPECT_GE(odometry.at("longest_inertial_frames").get<int>(), 60);
  EXPECT_GT(odometry.at("frames_per_mode").at("visual").get<int>(), 0);
  const TimeNs t_end = fr.injected.at("first_frame_ns").get<TimeNs>() + 15'000'000'000;
  EXPECT_GT(fr.run.poses.back().t_ns, t_end) << "no poses after the blackout";
}

TEST(RobustnessRun, SaturatedFrames) {
  const std::string spec = "saturate@9:0.5";
  const FaultRun fr = runFault("saturate", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(expected(fr, "frames_saturated"), 10);
  expectRecovered("saturate", spec, fr);
}

TEST(RobustnessRun, SuddenBrightnessChange) {
  const std::string spec = "brightness@6=0.4";
  const FaultRun fr = runFault("brightness", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(expected(fr, "frames_brightness"), 200);  // 6 s to 16 s
  expectRecovered("brightness", spec, fr);
}

TEST(RobustnessRun, TruncatedAndCorruptPngFiles) {
  const std::string spec = "truncate_png@6,corrupt_png@9:0.2";
  const FaultRun fr = runFault("png", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(expected(fr, "frames_undecodable"), 5);
  expectRecovered("png", spec, fr);
  EXPECT_EQ(skippedCount(fr.run.json, "frames_decode_failed"), 5);
  EXPECT_EQ(fr.run.cli.exit_code, 0);
}

TEST(RobustnessRun, TruncatedImuCsv) {
  const std::string spec = "truncate_csv@12";
  const FaultRun fr = runFault("truncate_imu_csv", spec);
  ASSERT_FALSE(fr.injected.is_null());
  expectRecovered("truncate_imu_csv", spec, fr);
  // No IMU after 12 s: no pose after the last sample (+ the 20 ms extrapolation).
  const TimeNs cut = fr.injected.at("first_frame_ns").get<TimeNs>() + 12'000'000'000;
  EXPECT_LE(fr.run.poses.back().t_ns, cut + 20'000'000);
}

TEST(RobustnessRun, TruncatedImageCsv) {
  const std::string spec = "truncate_csv@12=cam0";
  const FaultRun fr = runFault("truncate_cam_csv", spec);
  ASSERT_FALSE(fr.injected.is_null());
  EXPECT_EQ(expected(fr, "stereo_frames"), 240);  // complete rows before 12 s
  expectRecovered("truncate_cam_csv", spec, fr);
  EXPECT_EQ(frames(fr.run), 240);
}

// A hard-linked copy of the small sequence whose file `rel` is replaced by `text`.
fs::path copyWithFile(const std::string& name, const std::string& rel, const std::string& text) {
  std::string failure;
  const fs::path small = smallSequence(&failure);
  EXPECT_TRUE(failure.empty()) << failure;
  const fs::path out = scratchDir("fault_run_" + name) / "seq";
  fs::copy(small, out, fs::copy_options::recursive | fs::copy_options::create_hard_links);
  fs::remove(out / rel);  // never write through the link
  std::ofstream(out / rel) << text;
  return out;
}

TEST(RobustnessRun, UnreadableCalibrationIsAOneLineError) {
  const fs::path seq = copyWithFile("bad_calib", "mav0/cam0/sensor.yaml", "intrinsics: [1, 2\n");
  const CliResult r = runDsvio("run --dataset '" + seq.string() + "'", "rob_bad_calib");
  expectOneLineError(r, "sensor.yaml");
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(RobustnessRun, EmptyDatasetIsAOneLineError) {
  fs::path seq = copyWithFile("empty_imu", "mav0/imu0/data.csv",
                              "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],"
                              "w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],"
                              "a_RS_S_z [m s^-2]\n");
  CliResult r = runDsvio("run --dataset '" + seq.string() + "'", "rob_empty_imu");
  expectOneLineError(r, "imu0/data.csv");
  seq = copyWithFile("empty_cam", "mav0/cam0/data.csv", "#timestamp [ns],filename\n");
  r = runDsvio("run --dataset '" + seq.string() + "'", "rob_empty_cam");
  expectOneLineError(r, "cam0/data.csv");
  const fs::path none = scratchDir("fault_run_no_mav0");
  r = runDsvio("run --dataset '" + none.string() + "'", "rob_no_mav0");
  expectOneLineError(r, none.filename().string());
}

TEST(RobustnessRun, CorruptCliErrorsAreOneLine) {
  std::string failure;
  const fs::path small = smallSequence(&failure);
  ASSERT_TRUE(failure.empty()) << failure;
  const fs::path out = scratchDir("corrupt_cli") / "out";
  CliResult r = runDsvio("corrupt --dataset '" + small.string() + "' --output '" + out.string() +
                             "' --faults 'drop_frame@1'",
                         "rob_corrupt_cli");
  expectOneLineError(r, "unknown kind 'drop_frame'");
  EXPECT_FALSE(fs::exists(out));
  r = runDsvio("corrupt --dataset '" + small.string() + "' --output '" + out.string() +
                   "' --faults 'black@99'",
               "rob_corrupt_cli");
  expectOneLineError(r, "hits no stereo frame");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  r = runDsvio("corrupt --help", "rob_corrupt_cli");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("KIND@START[:DURATION][=VALUE]"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace dsvio::test
