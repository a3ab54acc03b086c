// `dsvio run --bag` and `dsvio info --bag` on ROS 2 bags written by the public libraries: a
// rendered ASL sequence converted to MCAP by write_mcap.mjs (@mcap/core, zstd or lz4 chunks,
// @foxglove/rosmsg2-serialization CDR) gives the same TUM file, byte for byte, as the ASL folder;
// so do CompressedImage PNGs (lossless) and a .db3 folder holding the same CDR messages. Bad bags
// exit 1 with one line naming the file.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "apps/run_cli.hpp"
#include "db3_writer.hpp"
#include "eval/evaluate.hpp"
#include "io/trajectory_io.hpp"
#include "ros2bag/mcap_reader.hpp"

namespace dsvio {
namespace {

using test::CliResult;
using test::runDsvio;

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

struct Sequence {
  std::filesystem::path dir, asl, camchain, asl_tum;
};

// Rendered once per build tree (static start: bags carry no ground truth for the initializer).
const Sequence& sequence() {
  static const Sequence s = [] {
    Sequence r;
    r.dir = test::scratchDir(test::perTest("ros2bag_cli"));
    r.asl = r.dir / "asl";
    r.camchain = r.asl / "camchain-imucam.yaml";
    r.asl_tum = r.dir / "asl.tum";
    std::filesystem::remove_all(r.asl);
    const CliResult sim = runDsvio("sim --output " + q(r.asl) +
                                       " --profile static-start --duration 3 "
                                       "--resolution-scale 0.5 --seed 3",
                                   test::perTest("ros2bag_sim"));
    EXPECT_EQ(sim.exit_code, 0) << sim.err;
    const CliResult run = runDsvio(
        "run --dataset " + q(r.asl) + " --calib " + q(r.camchain) + " --output " + q(r.asl_tum),
        test::perTest("ros2bag_asl_run"));
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return r;
  }();
  return s;
}

// Why the npm packages are missing, or empty when they are installed.
std::string npmUnavailable() {
  const std::filesystem::path prefix = DSVIO_NPM_PREFIX;
  if (std::filesystem::exists(prefix / "node_modules" / "@mcap" / "core")) return {};
  const std::string why = test::slurp(prefix / "unavailable.txt");
  return "npm packages not installed in " + prefix.string() + ": " +
         (why.empty() ? "run the ros2bag_npm_install test first" : why);
}

std::filesystem::path writeMcap(const std::string& name, const std::string& compression,
                                const std::string& images, const std::string& imu = "imu") {
  const auto out = sequence().dir / name;
  if (std::filesystem::exists(out)) return out;
  const auto tmp = out.string() + ".tmp";
  const std::string cmd = "node " + q(DSVIO_WRITE_MCAP_SCRIPT) + " " + q(DSVIO_NPM_PREFIX) + " " +
                          q(sequence().asl) + " " + q(tmp) + " " + compression + " " + images +
                          " " + imu + " >/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::filesystem::rename(tmp, out);
  return out;
}

void expectSameTrajectory(const std::filesystem::path& bag, const std::string& name) {
  const auto tum = sequence().dir / (name + ".tum");
  const CliResult r =
      runDsvio("run --bag " + q(bag) + " --calib " + q(sequence().camchain) + " --output " + q(tum),
               "ros2bag_" + name);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string a = test::slurp(sequence().asl_tum), b = test::slurp(tum);
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 30);  // 60 frames, 1 s static init
  EXPECT_TRUE(a == b) << "the TUM files of " << sequence().asl << " and " << bag << " differ";
}

#define SKIP_WITHOUT_NPM()                    \
  do {                                        \
    const std::string why = npmUnavailable(); \
    if (!why.empty()) GTEST_SKIP() << why;    \
  } while (0)

TEST(Ros2BagCli, McapRunEqualsAslRunByteForByte) {
  SKIP_WITHOUT_NPM();
  expectSameTrajectory(writeMcap("zstd.mcap", "zstd", "raw"), "zstd");
  expectSameTrajectory(writeMcap("lz4.mcap", "lz4", "raw"), "lz4");
}

TEST(Ros2BagCli, CompressedPngImagesGiveTheSameTrajectory) {
  SKIP_WITHOUT_NPM();
  expectSameTrajectory(writeMcap("png.mcap", "zstd", "png"), "png");
}

TEST(Ros2BagCli, InfoListsTopicsRatesAndTheRunsTopics) {
  SKIP_WITHOUT_NPM();
  const auto bag = writeMcap("zstd.mcap", "zstd", "raw");
  const CliResult r = runDsvio("info --bag " + q(bag), "ros2bag_info");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("/cam0/image_raw  sensor_msgs/msg/Image  60 messages, 20.00 Hz"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("/imu0  sensor_msgs/msg/Imu  600 messages, 200.00 Hz"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("run topics     --cam0-topic /cam0/image_raw --cam1-topic "
                       "/cam1/image_raw --imu-topic /imu0"),
            std::string::npos)
      << r.out;
  const CliResult full = runDsvio(
      "info --bag " + q(bag) + " --calib " + q(sequence().camchain) + " --json", "ros2bag_info_j");
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const auto j = nlohmann::json::parse(full.out);
  EXPECT_EQ(j["stereo_frames"]["count"], 60);
  EXPECT_EQ(j["imu"]["count"], 600);
  EXPECT_EQ(j["run_topics"]["imu"], "/imu0");
}

double ateSe3(const std::filesystem::path& tum) {
  const auto gt =
      io::readTrajectory(sequence().asl / "mav0" / "state_groundtruth_estimate0" / "data.csv");
  EXPECT_TRUE(gt) << gt.message();
  const auto est = io::readTrajectory(tum);
  EXPECT_TRUE(est) << est.message();
  if (!gt || !est) return -1.0;
  const auto result = eval::evaluate(*est, *gt);
  EXPECT_TRUE(result) << result.message();
  return result ? result->report.ate_rmse_m : -1.0;
}

// A RealSense-like IMU: gyroscope at 200 Hz and accelerometer at 100 Hz on two topics, picked by
// their names and merged onto the gyroscope's stamps.
TEST(Ros2BagCli, SplitImuIsMergedAndRunsAsTheAslFolder) {
  SKIP_WITHOUT_NPM();
  const auto bag = writeMcap("split.mcap", "zstd", "raw", "split");
  const CliResult info = runDsvio(
      "info --bag " + q(bag) + " --calib " + q(sequence().camchain) + " --json", "ros2bag_split_i");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["run_topics"]["gyro"], "/camera/gyro/sample");
  EXPECT_EQ(j["run_topics"]["accel"], "/camera/accel/sample");
  EXPECT_EQ(j["imu"]["count"], 599);  // the last gyroscope sample is after the last accelerometer's
  const CliResult given = runDsvio("info --bag " + q(bag) + " --calib " + q(sequence().camchain) +
                                       " --gyro-topic /camera/gyro/sample --accel-topic " +
                                       "/camera/accel/sample --json",
                                   "ros2bag_split_given");
  ASSERT_EQ(given.exit_code, 0) << given.err;
  EXPECT_EQ(nlohmann::json::parse(given.out)["imu"]["count"], 599);
  const CliResult both = runDsvio("info --bag " + q(bag) + " --imu-topic /camera/gyro/sample " +
                                      "--gyro-topic /camera/gyro/sample",
                                  "ros2bag_split_both");
  EXPECT_NE(both.out.find("not both"), std::string::npos) << both.out;

  const auto tum = sequence().dir / "split.tum";
  const CliResult r =
      runDsvio("run --bag " + q(bag) + " --calib " + q(sequence().camchain) + " --output " + q(tum),
               "ros2bag_split");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double asl_ate = ateSe3(sequence().asl_tum), split_ate = ateSe3(tum);
  ASSERT_GT(asl_ate, 0.0);
  ASSERT_GT(split_ate, 0.0);
  EXPECT_LE(std::abs(split_ate - asl_ate), 0.1 * asl_ate)
      << "ATE " << split_ate << " m with the split IMU, " << asl_ate << " m on the ASL folder";
}

// The MCAP's CDR messages copied into a rosbag2 sqlite3 folder; `keep_imu` false leaves /imu0 out.
std::filesystem::path db3Folder(const std::filesystem::path& mcap, const std::string& name,
                                bool keep_imu) {
  const auto dir = sequence().dir / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto reader = ros2::McapReader::open(mcap);
  EXPECT_TRUE(reader) << reader.message();
  {
    test::Db3Writer db(dir / (name + "_0.db3"));
    std::map<std::string, int> ids;
    const Status st = (*reader)->scan([&](const ros2::McapMessage& m) {
      if (!keep_imu && m.channel->topic == "/imu0") return Status::ok();
      auto [it, added] = ids.emplace(m.channel->topic, static_cast<int>(ids.size()) + 1);
      if (added) db.topic({it->second, m.channel->topic, m.channel->schema_name});
      db.message(it->second, m.log_time_ns, std::vector<std::uint8_t>(m.data, m.data + m.size));
      return Status::ok();
    });
    EXPECT_TRUE(st) << st.message();
  }
  test::writeMetadata(dir, name + "_0.db3", "sqlite3");
  return dir;
}

TEST(Ros2BagCli, Db3FolderRunEqualsAslRunByteForByte) {
  SKIP_WITHOUT_NPM();
  expectSameTrajectory(db3Folder(writeMcap("zstd.mcap", "zstd", "raw"), "db3", true), "db3");
}

void expectBadBag(const std::filesystem::path& bag, const std::string& expected,
                  const std::string& name) {
  const auto out = sequence().dir / ("bad_" + name + ".tum");
  const CliResult r =
      runDsvio("run --bag " + q(bag) + " --calib " + q(sequence().camchain) + " --output " + q(out),
               "ros2bag_bad_" + name);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("dsvio: error: " + bag.string(), 0), 0u) << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Ros2BagCli, BadBagsAreOneLineErrors) {
  SKIP_WITHOUT_NPM();
  const auto good = writeMcap("zstd.mcap", "zstd", "raw");
  const std::string bytes = test::slurp(good);
  const auto truncated = sequence().dir / "truncated.mcap";
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expectBadBag(truncated, "truncated MCAP", "truncated");
  // A flipped byte in the middle of the data: the zstd frame or the chunk's CRC catches it.
  std::string flipped = bytes;
  flipped[bytes.size() / 3] = static_cast<char>(flipped[bytes.size() / 3] ^ 0x55);
  const auto corrupt = sequence().dir / "corrupt.mcap";
  std::ofstream(corrupt, std::ios::binary) << flipped;
  expectBadBag(corrupt, "chunk", "corrupt");
  expectBadBag(db3Folder(good, "no_imu", false), "0 sensor_msgs/msg/Imu topics", "no_imu");
  expectBadBag(sequence().asl, "no metadata.yaml, .mcap or .db3", "asl_folder");
}

}  // namespace
}  // namespace dsvio
