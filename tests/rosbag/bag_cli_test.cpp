// `dsvio sim --bag`, `dsvio run --bag` and `dsvio info --bag` end to end: the bag gives the same
// trajectory as the ASL folder, byte for byte; bad bags exit 1 with one line naming bag and topic.
// The real MH_01 subset as a bag: bag_cli_real_data_test.cpp.
#include <gtest/gtest.h>
#include <rosbag/bag.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "apps/run_cli.hpp"
#include "bag_fixture.hpp"
#include "io/euroc_dataset.hpp"
#include "rosbag/bag_writer.hpp"
#include "sim_sequence.hpp"

namespace dsvio {
namespace {

using test::CliResult;
using test::runDsvio;

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// The bag layer's acceptance test: a run on a bag equals the run on its ASL folder. Both runs use
// the same Kalibr files (the ASL folder's sensor.yaml files print the same rig with other
// rounding), default static initialization on the static start, single-threaded deterministic mode.
TEST(BagCli, RunOnBagEqualsRunOnAslFolderByteForByte) {
  const auto seq = test::simSequence();
  ASSERT_TRUE(std::filesystem::exists(seq.bag));
  const auto dir = test::scratchDir("rosbag_cli_equal");
  const CliResult asl = runDsvio("run --dataset " + q(seq.asl) + " --calib " + q(seq.camchain) +
                                     " --output " + q(dir / "asl.tum"),
                                 "rosbag_equal_asl");
  ASSERT_EQ(asl.exit_code, 0) << asl.err;
  const CliResult bag = runDsvio(
      "run --bag " + q(seq.bag) + " --calib " + q(seq.camchain) + " --output " + q(dir / "bag.tum"),
      "rosbag_equal_bag");
  ASSERT_EQ(bag.exit_code, 0) << bag.err;
  const std::string a = test::slurp(dir / "asl.tum"), b = test::slurp(dir / "bag.tum");
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 100);  // 160 frames, 1 s static init
  EXPECT_TRUE(a == b) << "the TUM files differ";
}

TEST(BagCli, InfoListsTopicsAndWhatRunWouldRead) {
  const auto seq = test::simSequence();
  const CliResult r = runDsvio("info --bag " + q(seq.bag), "rosbag_info");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("/cam0/image_raw  sensor_msgs/Image  160 messages"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("/imu0  sensor_msgs/Imu  1600 messages"), std::string::npos) << r.out;
  const CliResult full = runDsvio(
      "info --bag " + q(seq.bag) + " --calib " + q(seq.camchain) + " --json", "rosbag_info_json");
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const auto j = nlohmann::json::parse(full.out);
  EXPECT_EQ(j["stereo_frames"]["count"], 160);
  EXPECT_EQ(j["imu"]["count"], 1600);
  EXPECT_TRUE(j["problems"].empty());
}

TEST(BagCli, SimRefusesAnExistingBag) {
  const auto seq = test::simSequence();
  const auto dir = test::scratchDir("rosbag_cli_sim_exists");
  const CliResult r = runDsvio("sim --output " + q(dir / "x") + " --duration 1 --bag " + q(seq.bag),
                               "rosbag_sim_exists");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "dsvio: error: " + seq.bag.string() + ": exists (pass --overwrite to replace it)\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "x"));
}

// One line on stderr naming the bag (and topic), exit 1, no trajectory file.
void expectBadBag(const std::filesystem::path& bag, const std::filesystem::path& camchain,
                  const std::string& extra, const std::string& expected, const std::string& name) {
  const auto out = test::scratchDir("rosbag_cli_bad_" + name) / "out.tum";
  const CliResult r = runDsvio(
      "run --bag " + q(bag) + " --calib " + q(camchain) + " " + extra + " --output " + q(out),
      "rosbag_bad_" + name);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("dsvio: error: " + bag.string() + ": ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(BagCli, BadBagsGiveOneClearError) {
  const auto seq = test::simSequence();
  expectBadBag(seq.bag, seq.camchain, "--imu-topic /imu", "no topic /imu (the bag has ", "topic");

  const auto dir = test::scratchDir("rosbag_cli_bad_bags");
  const auto camchain = test::writeCalibration(dir, test::smallRig());
  const TimeNs t0 = 1'600'000'000'000'000'000;
  const auto makeBag = [&](const std::string& name, const std::string& encoding, int right_width) {
    const auto path = dir / (name + ".bag");
    rosbag::Bag out(path.string(), rosbag::bagmode::Write);
    for (int k = 0; k < 3; ++k) {
      const TimeNs t = t0 + 50'000'000 * k;
      out.write("/cam0/image_raw", bag::toRosTime(t),
                test::rawImage(t, 64, 48, encoding, encoding == "mono8" ? 1 : 2));
      out.write("/cam1/image_raw", bag::toRosTime(t), test::rawImage(t, right_width, 48, "mono8"));
      ImuSample s;
      s.t_ns = t;
      out.write("/imu0", bag::toRosTime(t), bag::imuToMsg(s, "imu0"));
    }
    return path;
  };
  expectBadBag(makeBag("mono16", "mono16", 64), camchain, "",
               "topic /cam0/image_raw: image encoding 'mono16' is not mono8", "encoding");
  expectBadBag(makeBag("sizes", "mono8", 60), camchain, "",
               "topic /cam1/image_raw: image at 1600000000.000000000 s is 60x48 but the "
               "calibration says 64x48",
               "sizes");
}

}  // namespace
}  // namespace dsvio
