// End-to-end test of `dsvio demo`, shortened: it simulates (along the real MH_01 trajectory where
// ../shared/data holds it), runs, evaluates and writes the trajectory, plot and statistics where
// it says.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/run_cli.hpp"
#include "common/test_data.hpp"
#include "io/trajectory_io.hpp"

namespace dsvio::test {
namespace {

namespace fs = std::filesystem;

TEST(DemoCli, ShortDemoWritesTrajectoryPlotAndStats) {
  const fs::path dir = scratchDir("demo_cli") / "demo";
  const CliResult r =
      runDsvio("demo --output '" + dir.string() + "' --duration 2 --seed 1", "demo_short");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ATE RMSE (se3 alignment)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("trajectory: " + (dir / "trajectory.txt").string()), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("plot:       " + (dir / "plot.svg").string()), std::string::npos);
  EXPECT_NE(r.out.find("stats:      " + (dir / "stats.json").string()), std::string::npos);
  EXPECT_NE(r.out.find(sharedDataDir() ? "euroc_MH_01_easy.txt" : "'mav' profile"),
            std::string::npos)
      << r.out;
  const auto poses = io::readTum(dir / "trajectory.txt");
  ASSERT_TRUE(poses.isOk()) << poses.message();
  EXPECT_EQ(poses->size(), 40u);
  EXPECT_NE(slurp(dir / "plot.svg").find("<svg"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "stats.json"));
  EXPECT_EQ(j.at("init").get<std::string>(), "groundtruth");
  EXPECT_EQ(j.at("simulation").at("seed").get<int>(), 1);
  EXPECT_LT(j.at("ate").at("se3").at("ate_rmse_m").get<double>(), 0.10);
  EXPECT_TRUE(fs::exists(dir / "sequence" / "mav0" / "imu0" / "data.csv"));
}

}  // namespace
}  // namespace dsvio::test
