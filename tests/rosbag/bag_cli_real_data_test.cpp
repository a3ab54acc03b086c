// `dsvio run --bag` on the real MH_01 subset written as a bag: the same trajectory as the ASL
// folder, byte for byte.
#include <gtest/gtest.h>
#include <rosbag/bag.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "apps/run_cli.hpp"
#include "bag_fixture.hpp"
#include "common/test_data.hpp"
#include "io/euroc_dataset.hpp"
#include "rosbag/bag_writer.hpp"

namespace dsvio {
namespace {

using test::CliResult;
using test::runDsvio;

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// Real data: the MH_01 subset as a bag (EuRoC's own bag layout) gives the ASL folder's trajectory
// byte for byte. It starts in motion, hence --init auto (dynamic initialization).
TEST(BagCli, RealMh01BagEqualsAslFolderByteForByte) {
  DSVIO_REQUIRE_EUROC(euroc, "MH_01_easy_0to10s");
  const auto dir = test::scratchDir("rosbag_cli_mh01");
  const auto camchain = std::filesystem::path(DSVIO_ROS_CONFIG_DIR) / "euroc_camchain-imucam.yaml";
  auto dataset = io::EurocDataset::open(euroc);
  ASSERT_TRUE(dataset.isOk()) << dataset.message();
  bag::BagWriteOptions w;
  w.overwrite = true;
  auto written = bag::writeBag(*dataset, dir / "mh01.bag", w);
  ASSERT_TRUE(written.isOk()) << written.message();
  EXPECT_EQ(written->frames, dataset->size());
  const std::string common = " --calib " + q(camchain) + " --init auto --output ";
  const CliResult asl =
      runDsvio("run --dataset " + q(euroc) + common + q(dir / "asl.tum"), "rosbag_mh01_asl");
  ASSERT_EQ(asl.exit_code, 0) << asl.err;
  const CliResult bag =
      runDsvio("run --bag " + q(dir / "mh01.bag") + common + q(dir / "bag.tum"), "rosbag_mh01_bag");
  ASSERT_EQ(bag.exit_code, 0) << bag.err;
  const std::string a = test::slurp(dir / "asl.tum"), b = test::slurp(dir / "bag.tum");
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 50);
  EXPECT_TRUE(a == b) << "the TUM files differ";
}

}  // namespace
}  // namespace dsvio
