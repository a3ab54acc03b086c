// `dsvio sim --replay`: the replayed IMU rows, ground-truth rows and camera stamps are the
// recording's own (bytes compared with the source file's lines, selected here independently of
// the code under test; the ground truth's when no truth error is asked), a truth error moves the
// written ground-truth poses and not the images, the rendered poses follow the ground truth, one
// seed gives identical
// bytes, and a recording without IMU, ground truth or camera stamps, or with spans that do not
// overlap, is a one-line error naming the file. The recording is made by the simulator itself
// (tiny images) and then roughened the way real files are: CRLF line ends, long decimals, camera
// gaps and a frame only one camera has.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/file_tree.hpp"
#include "common/test_data.hpp"
#include "io/csv.hpp"
#include "io/trajectory_io.hpp"
#include "sim/csv_lines.hpp"
#include "sim/replay.hpp"
#include "sim/simulate.hpp"

namespace dsvio::sim {
namespace {
namespace fs = std::filesystem;
using dsvio::test::expectedRows;
using dsvio::test::lines;
using dsvio::test::readFile;
using dsvio::test::readTree;
using dsvio::test::stampOf;

void writeFile(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}

// A small "real" recording: simulated, images removed, tables roughened.
fs::path makeRecording(const fs::path& root) {
  SimConfig c;
  c.profile = "handheld";
  c.duration_s = 3.0;
  c.seed = 11;
  c.clean = true;
  c.resolution_scale = 0.125;  // 94×60
  const fs::path rec = root / "rec";
  auto made = simulate(c, rec);
  EXPECT_TRUE(made.isOk()) << made.message();
  fs::remove_all(rec / "mav0" / "cam0" / "data");
  fs::remove_all(rec / "mav0" / "cam1" / "data");
  // IMU: CRLF and a different number format, as EuRoC's own files have.
  std::string imu;
  for (const std::string& l : lines(readFile(rec / "mav0/imu0/data.csv"))) {
    std::string s = l.substr(0, l.size() - 1);
    if (s[0] != '#') s += "0001";  // extra digits a reformatting writer would lose
    imu += s + "\r\n";
  }
  writeFile(rec / "mav0/imu0/data.csv", imu);
  // Cameras: drop frames 10-12 in both (a gap) and frame 20 in cam0 only.
  for (int cam = 0; cam < 2; ++cam) {
    const fs::path csv = rec / "mav0" / (cam == 0 ? "cam0" : "cam1") / "data.csv";
    std::string out;
    int k = -1;
    for (const std::string& l : lines(readFile(csv))) {
      if (l[0] != '#') ++k;
      if ((k >= 10 && k <= 12) || (cam == 0 && k == 20)) continue;
      out += l;
    }
    writeFile(csv, out);
  }
  return rec;
}

SimConfig replayConfig(const fs::path& rec, std::uint64_t seed) {
  SimConfig c;
  c.replay_dir = rec;
  c.start_s = 0.2;
  c.duration_s = 2.0;
  c.seed = seed;
  return c;
}

TEST(Replay, CopiesRealRowsAndStampsByteForByte) {
  const fs::path root = test::scratchDir("replay_bytes");
  const fs::path rec = makeRecording(root);
  const fs::path out = root / "out";
  SimConfig c = replayConfig(rec, 3);
  c.truth_error_deg = 0.0;
  c.truth_error_mm = 0.0;
  auto summary = simulate(c, out);
  ASSERT_TRUE(summary.isOk()) << summary.message();

  const std::string gt_src = readFile(rec / "mav0/state_groundtruth_estimate0/data.csv");
  const long long lo = stampOf(lines(gt_src)[1]) + 200'000'000;
  const long long hi = lo + 2'000'000'000 - 1;
  EXPECT_EQ(readFile(out / "mav0/imu0/data.csv"),
            expectedRows(readFile(rec / "mav0/imu0/data.csv"), lo, hi));
  EXPECT_EQ(readFile(out / "mav0/state_groundtruth_estimate0/data.csv"),
            expectedRows(gt_src, lo, hi));
  for (const char* cam : {"cam0", "cam1"}) {
    const std::string expected = expectedRows(readFile(rec / "mav0" / cam / "data.csv"), lo, hi);
    EXPECT_EQ(readFile(out / "mav0" / cam / "data.csv"), expected) << cam;
    for (const std::string& l : lines(expected)) {
      if (l[0] == '#') continue;
      EXPECT_TRUE(fs::exists(out / "mav0" / cam / "data" / (std::to_string(stampOf(l)) + ".png")))
          << l;
    }
  }
  // The calibration written is the recording's (same sensor.yaml files).
  for (const char* f :
       {"mav0/cam0/sensor.yaml", "mav0/cam1/sensor.yaml", "mav0/imu0/sensor.yaml"}) {
    EXPECT_EQ(readFile(out / f), readFile(rec / f)) << f;
  }
  const std::string notes = readFile(out / "simulation.txt");
  EXPECT_NE(notes.find("replay: "), std::string::npos) << notes;
  EXPECT_NE(notes.find("replay_fit_deviation:"), std::string::npos) << notes;
}

TEST(Replay, SameSeedSameBytesOtherSeedOtherImages) {
  const fs::path root = test::scratchDir("replay_seed");
  const fs::path rec = makeRecording(root);
  SimConfig c = replayConfig(rec, 5);
  c.duration_s = 1.0;
  ASSERT_TRUE(simulate(c, root / "a").isOk());
  ASSERT_TRUE(simulate(c, root / "b").isOk());
  c.seed = 6;
  ASSERT_TRUE(simulate(c, root / "c").isOk());
  const auto a = readTree(root / "a"), b = readTree(root / "b"), other = readTree(root / "c");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, other);
  EXPECT_EQ(a.at("mav0/imu0/data.csv"), other.at("mav0/imu0/data.csv"));  // the real IMU
}

// The fields of one line (its line end dropped), as the readers split them.
std::vector<std::string> fields(const std::string& line) {
  return io::splitCsvLine(line.substr(0, line.find_last_not_of("\r\n") + 1),
                          io::CsvSeparator::kComma);
}

TEST(Replay, GroundTruthErrorMovesTheRowsNotTheImages) {
  const fs::path root = test::scratchDir("replay_truth_error");
  const fs::path rec = makeRecording(root);
  SimConfig c = replayConfig(rec, 5);
  c.duration_s = 0.5;
  ASSERT_TRUE(simulate(c, root / "with").isOk());
  c.truth_error_deg = 0.0;
  c.truth_error_mm = 0.0;
  ASSERT_TRUE(simulate(c, root / "without").isOk());
  const auto with = readTree(root / "with"), without = readTree(root / "without");
  // The rig flies the recording's ground truth either way: same images, same IMU.
  for (const auto& [name, bytes] : with) {
    if (name != "simulation.txt" && name.find("groundtruth") == std::string::npos) {
      EXPECT_EQ(bytes, without.at(name)) << name;
    }
  }
  // The written poses carry an error of the asked size (1 mm, 0.05° RMS per axis: a sum of 8
  // sinusoids stays within sqrt(2·8) RMS); stamps and the other columns are the source's.
  const auto rows_with = lines(with.at("mav0/state_groundtruth_estimate0/data.csv"));
  const auto rows_without = lines(without.at("mav0/state_groundtruth_estimate0/data.csv"));
  ASSERT_EQ(rows_with.size(), rows_without.size());
  double max_dp = 0.0, max_dq_deg = 0.0;
  int data_rows = 0;
  for (std::size_t k = 0; k < rows_with.size(); ++k) {
    if (rows_with[k][0] == '#') {
      EXPECT_EQ(rows_with[k], rows_without[k]);
      continue;
    }
    ++data_rows;
    const auto a = fields(rows_with[k]), b = fields(rows_without[k]);
    ASSERT_EQ(a.size(), 17u);
    ASSERT_EQ(b.size(), 17u);
    EXPECT_EQ(a[0], b[0]);
    for (std::size_t i = 8; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << k << " column " << i;
    for (int i = 1; i <= 3; ++i)
      max_dp = std::max(max_dp, std::abs(std::stod(a[i]) - std::stod(b[i])));
    const Eigen::Quaterniond qa(std::stod(a[4]), std::stod(a[5]), std::stod(a[6]), std::stod(a[7]));
    const Eigen::Quaterniond qb(std::stod(b[4]), std::stod(b[5]), std::stod(b[6]), std::stod(b[7]));
    max_dq_deg = std::max(max_dq_deg, qa.angularDistance(qb) * 180.0 / 3.14159265358979323846);
  }
  EXPECT_GT(data_rows, 90);
  EXPECT_GT(max_dp, 2e-4);
  EXPECT_LT(max_dp, 4e-3 + 1e-9);
  EXPECT_GT(max_dq_deg, 0.01);
  EXPECT_LT(max_dq_deg, std::sqrt(3.0) * 4.0 * 0.05);
  EXPECT_NE(with.at("simulation.txt").find("ground_truth_error: position_rms_mm=1 "),
            std::string::npos);
  EXPECT_EQ(without.at("simulation.txt").find("ground_truth_error:"), std::string::npos);
}

TEST(Replay, FitFollowsTheGroundTruth) {
  const fs::path root = test::scratchDir("replay_fit");
  const fs::path rec = makeRecording(root);
  auto src = readReplaySource(rec);
  ASSERT_TRUE(src.isOk()) << src.message();
  ReplayOptions o;
  auto plan = planReplay(*src, o);
  ASSERT_TRUE(plan.isOk()) << plan.message();
  // The recording's ground truth is itself a smooth spline: the replay fit reproduces it.
  const FitDeviation d = fitDeviation(*plan->traj, src->truth_poses, plan->t0_ns, plan->t_end_ns);
  EXPECT_GT(d.samples, 500u);
  EXPECT_LT(d.max_position_m, 1e-4);
  EXPECT_LT(d.max_rotation_deg, 0.005);
  // 60 frames, 3 dropped from both cameras, 1 from cam0 only.
  EXPECT_EQ(plan->frames.size(), 57u);
  int cam0 = 0, cam1 = 0;
  for (const FrameStamp& f : plan->frames) {
    cam0 += f.camera[0];
    cam1 += f.camera[1];
  }
  EXPECT_EQ(cam0, 56);
  EXPECT_EQ(cam1, 57);
}

// One line, naming `file`, no output left behind.
void expectReplayError(const fs::path& rec, const fs::path& out, const std::string& file) {
  auto r = simulate(replayConfig(rec, 1), out);
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(r.message().find('\n'), std::string::npos) << r.message();
  EXPECT_NE(r.message().find(file), std::string::npos) << r.message();
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
}

TEST(Replay, BadRecordingsAreOneLineErrorsNamingTheFile) {
  const fs::path root = test::scratchDir("replay_bad");
  const fs::path good = makeRecording(root);
  const auto variant = [&](const std::string& name) {
    const fs::path dir = root / name;
    fs::copy(good, dir, fs::copy_options::recursive);
    return dir;
  };
  fs::path d = variant("no_imu");
  fs::remove(d / "mav0/imu0/data.csv");
  expectReplayError(d, root / "out1", "imu0/data.csv");

  d = variant("no_gt");
  fs::remove_all(d / "mav0/state_groundtruth_estimate0");
  expectReplayError(d, root / "out2", "state_groundtruth_estimate0/data.csv");

  d = variant("no_cam");
  fs::remove(d / "mav0/cam1/data.csv");
  expectReplayError(d, root / "out3", "cam1/data.csv");

  // Ground truth 1000 s after everything else: no IMU row inside its span.
  d = variant("apart");
  {
    const fs::path gt = d / "mav0/state_groundtruth_estimate0/data.csv";
    std::string out;
    for (const std::string& l : lines(readFile(gt))) {
      if (l[0] == '#') {
        out += l;
      } else {
        out += std::to_string(stampOf(l) + 1'000'000'000'000LL) + l.substr(l.find(','));
      }
    }
    writeFile(gt, out);
  }
  expectReplayError(d, root / "out4", "imu0/data.csv");

  // Camera stamps all before the ground truth.
  d = variant("cam_apart");
  {
    const fs::path csv = d / "mav0/cam0/data.csv";
    std::string out;
    for (const std::string& l : lines(readFile(csv))) {
      out += l[0] == '#' ? l : std::to_string(stampOf(l) - 1'000'000'000'000LL) + ",x.png\n";
    }
    writeFile(csv, out);
  }
  expectReplayError(d, root / "out5", "cam0/data.csv");
}

}  // namespace
}  // namespace dsvio::sim
