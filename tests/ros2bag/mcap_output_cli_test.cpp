// `dsvio run --mcap`: the bag it writes read back by the public libraries (read_mcap.mjs:
// @mcap/core's indexed and stream readers with every CRC checked, @foxglove/rosmsg2-serialization
// on the embedded schemas) holds one odometry message per pose, equal to the TUM file to its
// printed precision, the TF and path of the same poses and the track images; our own reader opens
// it too. An unwritable --mcap is a one-line error naming it, with no file left.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/run_cli.hpp"
#include "ros2bag/ros2_bag.hpp"

namespace dsvio {
namespace {

using test::CliResult;
using test::runDsvio;

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

struct Run {
  std::filesystem::path dir, asl, camchain, tum, mcap;
  CliResult result;
};

// A rendered static start (3 s, half resolution) run once with --output and --mcap.
const Run& run() {
  static const Run r = [] {
    Run s;
    s.dir = test::scratchDir(test::perTest("mcap_output_cli"));
    s.asl = s.dir / "asl";
    s.camchain = s.asl / "camchain-imucam.yaml";
    s.tum = s.dir / "run.tum";
    s.mcap = s.dir / "run.mcap";
    const CliResult sim = runDsvio("sim --output " + q(s.asl) +
                                       " --profile static-start --duration 3 "
                                       "--resolution-scale 0.5 --seed 3",
                                   test::perTest("mcap_output_sim"));
    EXPECT_EQ(sim.exit_code, 0) << sim.err;
    s.result = runDsvio("run --dataset " + q(s.asl) + " --calib " + q(s.camchain) + " --output " +
                            q(s.tum) + " --mcap " + q(s.mcap) + " --mcap-image-every 1",
                        test::perTest("mcap_output_run"));
    return s;
  }();
  return r;
}

std::string npmUnavailable() {
  const std::filesystem::path prefix = DSVIO_NPM_PREFIX;
  if (std::filesystem::exists(prefix / "node_modules" / "@mcap" / "core")) return {};
  const std::string why = test::slurp(prefix / "unavailable.txt");
  return "npm packages not installed in " + prefix.string() + ": " +
         (why.empty() ? "run the ros2bag_npm_install test first" : why);
}

std::vector<std::vector<std::string>> tumRows(const std::filesystem::path& tum) {
  std::ifstream in(tum);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    rows.emplace_back();
    for (std::string f; fields >> f;) rows.back().push_back(f);
  }
  return rows;
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

TEST(McapOutputCli, PublicReadersSeeOneOdometryPerPoseEqualToTheTumFile) {
  const std::string why = npmUnavailable();
  if (!why.empty()) GTEST_SKIP() << why;
  ASSERT_EQ(run().result.exit_code, 0) << run().result.err;
  EXPECT_FALSE(std::filesystem::exists(run().mcap.string() + ".tmp"));
  const auto json_file = run().dir / "read.json";
  const std::string cmd = "node " + q(DSVIO_READ_MCAP_SCRIPT) + " " + q(DSVIO_NPM_PREFIX) + " " +
                          q(run().mcap) + " >" + q(json_file);
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const auto j = nlohmann::json::parse(test::slurp(json_file));
  EXPECT_EQ(j["profile"], "ros2");
  EXPECT_GE(j["chunk_indexes"].get<int>(), 1);
  EXPECT_EQ(j["statistics"]["chunks"], j["chunk_indexes"]);
  const auto& topics = j["topics"];
  EXPECT_EQ(topics["/dsvio/odometry"]["type"], "nav_msgs/msg/Odometry");
  EXPECT_EQ(topics["/tf"]["type"], "tf2_msgs/msg/TFMessage");
  EXPECT_EQ(topics["/dsvio/path"]["type"], "nav_msgs/msg/Path");
  EXPECT_EQ(topics["/dsvio/track_image"]["type"], "sensor_msgs/msg/Image");
  int messages = 0;
  for (const auto& [name, t] : topics.items()) {
    EXPECT_EQ(t["encoding"], "ros2msg") << name;
    EXPECT_EQ(t["message_encoding"], "cdr") << name;
    EXPECT_EQ(t["metadata"]["offered_qos_profiles"].get<std::string>().rfind("- history: 3\n", 0),
              0u)
        << name;
    messages += t["count"].get<int>();
  }
  EXPECT_EQ(j["statistics"]["messages"], messages);

  const auto rows = tumRows(run().tum);
  ASSERT_GT(rows.size(), 30u);
  const auto& odometry = j["odometry"];
  ASSERT_EQ(odometry.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& o = odometry[k];
    char stamp[64];
    std::snprintf(stamp, sizeof stamp, "%lld.%09lld", o["sec"].get<long long>(),
                  o["nanosec"].get<long long>());
    EXPECT_EQ(rows[k][0], stamp) << k;
    EXPECT_EQ(o["log_time"], std::to_string(o["sec"].get<long long>() * 1'000'000'000LL +
                                            o["nanosec"].get<long long>()));
    for (int i = 0; i < 3; ++i) EXPECT_EQ(rows[k][1 + i], fmt("%.9f", o["p"][i])) << k;
    for (int i = 0; i < 4; ++i) EXPECT_EQ(rows[k][4 + i], fmt("%.12f", o["q"][i])) << k;
    EXPECT_EQ(o["frame_id"], "world");
    EXPECT_EQ(o["child_frame_id"], "imu");
    // A position variance on the diagonal in ROS's order, symmetric.
    EXPECT_GT(o["covariance"][0].get<double>(), 0.0);
    EXPECT_EQ(o["covariance"][1], o["covariance"][6]);
  }
  EXPECT_EQ(j["tf_transforms"], rows.size());
  EXPECT_EQ(j["path_length"], rows.size());  // the last path holds the whole trajectory
  EXPECT_EQ(topics["/dsvio/track_image"]["count"], rows.size());
  EXPECT_EQ(j["image"]["encoding"], "rgb8");
  EXPECT_EQ(j["image"]["width"], 376);  // the left image, half EuRoC's width
  EXPECT_EQ(j["image"]["step"], 3 * 376);
}

TEST(McapOutputCli, OurOwnReaderOpensIt) {
  ASSERT_EQ(run().result.exit_code, 0) << run().result.err;
  auto bag = ros2::Ros2Bag::open(run().mcap);
  ASSERT_TRUE(bag) << bag.message();
  const ros2::Ros2Topic* odometry = (*bag)->find("/dsvio/odometry");
  ASSERT_NE(odometry, nullptr) << (*bag)->describeTopics();
  EXPECT_EQ(odometry->type, "nav_msgs/msg/Odometry");
  EXPECT_EQ(odometry->messages, tumRows(run().tum).size());
  const ros2::Ros2Topic* image = (*bag)->find("/dsvio/track_image");
  ASSERT_NE(image, nullptr);
  ASSERT_EQ(image->images.size(), odometry->messages);
  EXPECT_EQ(image->images.front().head.encoding, "rgb8");
  EXPECT_TRUE(image->problem.empty()) << image->problem;
}

TEST(McapOutputCli, UnwritablePathIsAOneLineErrorAndNoFile) {
  ASSERT_EQ(run().result.exit_code, 0) << run().result.err;
  std::ofstream(run().dir / "a_file") << "x";
  const auto bad = run().dir / "a_file" / "out.mcap";
  const CliResult r = runDsvio(
      "run --dataset " + q(run().asl) + " --calib " + q(run().camchain) + " --mcap " + q(bad),
      "mcap_output_bad");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("dsvio: error: " + bad.string() + ": ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(bad));
  EXPECT_FALSE(std::filesystem::exists(bad.string() + ".tmp"));
}

}  // namespace
}  // namespace dsvio
