// The simulator on real inputs from ../shared/data (skipped where it is absent): dead reckoning of
// the IMU synthesized along EuRoC's mocap trajectory, the spline fit of real trajectory files, the
// synthetic IMU's vibration against the real MH_01 clip, and a replay of the real V2_01 streams.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "common/test_data.hpp"
#include "core/rotation.hpp"
#include "io/trajectory_io.hpp"
#include "sim/csv_lines.hpp"
#include "sim/fit_or_die.hpp"
#include "sim/imu_dead_reckoning.hpp"
#include "sim/imu_vibration.hpp"
#include "sim/simulate.hpp"
#include "sim/trajectory.hpp"

namespace dsvio::sim {
namespace {
namespace fs = std::filesystem;
using dsvio::test::expectDeadReckoningMatches;
using dsvio::test::expectedRows;
using dsvio::test::fitOrDie;
using dsvio::test::lines;
using dsvio::test::readFile;
using dsvio::test::stampOf;

Eigen::Matrix3d rotOf(const KinematicState& s) { return s.pose.q_ItoG.toRotationMatrix(); }

double angleDeg(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return logSO3(A.transpose() * B).norm() * 180.0 / 3.14159265358979323846;
}

TEST(ImuSynth, DeadReckoningReproducesGroundTruthMH01) {
  const auto file = test::sharedTrajectory("euroc_MH_01_easy.txt");
  if (!file) GTEST_SKIP() << "shared trajectories not available";
  const Expected<std::vector<StampedPose>> poses = io::readTum(*file);
  ASSERT_TRUE(poses.isOk()) << poses.message();
  const Trajectory traj = fitOrDie(*poses);
  expectDeadReckoningMatches(traj, traj.startNs() + secToNs(40.0), 20.0);  // in flight
}

TEST(Trajectory, SmoothsRealMocapTrajectory) {
  const auto file = test::sharedTrajectory("euroc_MH_01_easy.txt");
  if (!file) GTEST_SKIP() << "shared trajectories not available";
  const Expected<std::vector<StampedPose>> poses = io::readTum(*file);
  ASSERT_TRUE(poses.isOk()) << poses.message();
  const Trajectory traj = fitOrDie(*poses);
  double max_a = 0, max_w = 0, sum_p2 = 0, sum_deg2 = 0;
  for (TimeNs t = traj.startNs(); t <= traj.endNs(); t += 5'000'000) {
    const KinematicState s = traj.evaluate(t);
    max_a = std::max(max_a, s.a_IinG.norm());
    max_w = std::max(max_w, s.w_IinI.norm());
  }
  for (const StampedPose& p : *poses) {
    const KinematicState s = traj.evaluate(p.t_ns);
    sum_p2 += (s.pose.p_IinG - p.pose.p_IinG).squaredNorm();
    sum_deg2 += std::pow(angleDeg(rotOf(s), p.pose.q_ItoG.normalized().toRotationMatrix()), 2);
  }
  const double n = static_cast<double>(poses->size());
  RecordProperty("max_accel_mps2", std::to_string(max_a));
  RecordProperty("max_rate_radps", std::to_string(max_w));
  EXPECT_LT(max_a, 15.0);
  EXPECT_LT(max_w, 3.0);
  EXPECT_LT(std::sqrt(sum_p2 / n), 0.01);   // still follows the data: RMS < 1 cm
  EXPECT_LT(std::sqrt(sum_deg2 / n), 0.5);  // and < 0.5°
}

TEST(Trajectory, FitsTumFileWithExtraColumns) {
  const auto file = test::sharedTrajectory("udel_gore.txt");
  if (!file) GTEST_SKIP() << "shared trajectories not available";
  const Expected<std::vector<StampedPose>> poses = io::readTum(*file);
  ASSERT_TRUE(poses.isOk()) << poses.message();
  const Trajectory traj = fitOrDie(*poses);
  EXPECT_EQ(traj.startNs(), poses->front().t_ns);
  EXPECT_LE(traj.endNs(), poses->back().t_ns);
  EXPECT_LT((traj.evaluate(poses->at(100).t_ns).pose.p_IinG - poses->at(100).pose.p_IinG).norm(),
            0.05);
}

TEST(ImuVibration, SyntheticImuMatchesTheRealMh01ClipSampleToSample) {
  const auto shared = test::sharedDataDir();
  const fs::path clip = shared ? *shared / "euroc/MH_01_easy_0to10s/mav0" : fs::path();
  if (!shared || !fs::exists(clip / "imu0/data.csv")) {
    GTEST_SKIP() << "../shared/data/euroc/MH_01_easy_0to10s absent";
  }
  auto real = io::readEurocImu(clip / "imu0/data.csv");
  ASSERT_TRUE(real.isOk()) << real.message();
  const fs::path root = test::scratchDir("vibration_mh01");
  SimConfig c;
  c.trajectory_file = clip / "state_groundtruth_estimate0/data.csv";
  c.resolution_scale = 0.1;
  c.seed = 1;
  auto summary = simulate(c, root / "sim");
  ASSERT_TRUE(summary.isOk()) << summary.message();
  auto synth = io::readEurocImu(root / "sim/mav0/imu0/data.csv");
  ASSERT_TRUE(synth.isOk()) << synth.message();
  // The same window of the real IMU as the synthetic one covers.
  std::size_t lo = 0, hi = real->size();
  while (lo < hi && (*real)[lo].t_ns < synth->front().t_ns) ++lo;
  while (hi > lo && (*real)[hi - 1].t_ns > synth->back().t_ns) --hi;
  ASSERT_GT(hi - lo, 1500u);
  const auto r = successiveDifferenceStd(*real, lo, hi);
  const auto s = successiveDifferenceStd(*synth);
  const char* names[] = {"gyro x", "gyro y", "gyro z", "accel x", "accel y", "accel z"};
  for (int k = 0; k < 6; ++k) {
    EXPECT_LT(s[k], 1.5 * r[k]) << names[k] << ": synthetic " << s[k] << " real " << r[k];
    EXPECT_GT(s[k], r[k] / 1.5) << names[k] << ": synthetic " << s[k] << " real " << r[k];
    std::printf("%s: synthetic %.4f real %.4f\n", names[k], s[k], r[k]);
  }
}

// The real whole-sequence streams: a short replay keeps EuRoC's own IMU rows (CRLF and all), and
// its ground-truth rows when no ground-truth error is asked.
TEST(Replay, RealV201RowsAreCopiedUnchanged) {
  const auto shared = test::sharedDataDir();
  if (!shared || !fs::exists(*shared / "euroc_sensors/V2_01_easy/mav0/imu0/data.csv")) {
    GTEST_SKIP() << "../shared/data/euroc_sensors absent";
  }
  const fs::path rec = *shared / "euroc_sensors/V2_01_easy";
  const fs::path root = test::scratchDir("replay_real");
  SimConfig c;
  c.replay_dir = rec;
  c.start_s = 10.0;
  c.duration_s = 0.5;
  c.resolution_scale = 0.25;
  c.truth_error_deg = 0.0;
  c.truth_error_mm = 0.0;
  auto r = simulate(c, root / "out");
  ASSERT_TRUE(r.isOk()) << r.message();
  const std::string gt_src = readFile(rec / "mav0/state_groundtruth_estimate0/data.csv");
  const long long lo = stampOf(lines(gt_src)[1]) + 10'000'000'000LL;
  const long long hi = lo + 500'000'000 - 1;
  EXPECT_EQ(readFile(root / "out/mav0/imu0/data.csv"),
            expectedRows(readFile(rec / "mav0/imu0/data.csv"), lo, hi));
  EXPECT_EQ(readFile(root / "out/mav0/state_groundtruth_estimate0/data.csv"),
            expectedRows(gt_src, lo, hi));
  const std::string cams = readFile(root / "out/mav0/cam0/data.csv");
  EXPECT_EQ(cams, expectedRows(readFile(rec / "mav0/cam0/data.csv"), lo, hi));
  EXPECT_EQ(r->frames, 10u);
}

}  // namespace
}  // namespace dsvio::sim
