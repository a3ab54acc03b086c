// The --mcap writer of `dsvio run` (apps/run_mcap_output) on outputs made here: one odometry and
// one TF per pose, paths every N poses and at the end, thinned to the configured size with the
// first and the last pose kept; outputs without a state are left out.
#include "apps/run_mcap_output.hpp"

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "ros2bag/cdr.hpp"
#include "ros2bag/mcap_reader.hpp"

namespace dsvio::app {
namespace {

TEST(RunMcapOutput, PathsEveryNPosesThinnedWithTheEndsKept) {
  const auto dir = test::scratchDir("run_mcap_output");
  McapOutputOptions options;
  options.path = dir / "out.mcap";
  options.path_every_poses = 10;
  options.path_max_poses = 7;
  options.image_every_poses = 0;
  auto out = RunMcapOutput::open(options, StereoRigCalibration{});
  ASSERT_TRUE(out) << out.message();
  for (int k = 0; k < 25; ++k) {
    pipeline::OdometryOutput o;
    o.t_ns = 1'000'000'000 + 50'000'000LL * k;
    o.initialized = k != 3;  // a frame without a state gives nothing
    o.pose.p_IinG = Eigen::Vector3d(k, 0, 0);
    ASSERT_TRUE((*out)->add(o));
  }
  ASSERT_TRUE((*out)->close());
  auto reader = ros2::McapReader::open(options.path);
  ASSERT_TRUE(reader) << reader.message();
  std::map<std::string, int> counts;
  std::vector<std::vector<double>> paths;  // x of each pose
  const Status st = (*reader)->scan([&](const ros2::McapMessage& m) {
    ++counts[m.channel->topic];
    if (m.channel->topic != "/dsvio/path") return Status::ok();
    auto r = ros2::CdrReader::open(m.data, m.size, "path");
    EXPECT_TRUE(r);
    (void)r->readI32(), (void)r->readU32(), (void)r->readString();
    const std::uint32_t n = *r->readU32();
    paths.emplace_back();
    for (std::uint32_t i = 0; i < n; ++i) {
      (void)r->readI32(), (void)r->readU32(), (void)r->readString();
      paths.back().push_back(*r->readF64());
      for (int j = 0; j < 6; ++j) (void)r->readF64();
    }
    return Status::ok();
  });
  ASSERT_TRUE(st) << st.message();
  EXPECT_EQ(counts["/dsvio/odometry"], 24);
  EXPECT_EQ(counts["/tf"], 24);
  EXPECT_EQ(counts["/dsvio/track_image"], 0);
  ASSERT_EQ(paths.size(), 3u);  // after 10 and 20 poses, and the rest at the end
  for (const auto& p : paths) {
    ASSERT_EQ(p.size(), 7u);
    EXPECT_EQ(p.front(), 0.0);
  }
  EXPECT_EQ(paths[0].back(), 10.0);  // the 10th pose (frame 3 had none)
  EXPECT_EQ(paths[2].back(), 24.0);
}

}  // namespace
}  // namespace dsvio::app
