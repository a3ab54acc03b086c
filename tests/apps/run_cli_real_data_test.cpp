// `dsvio run` on the real EuRoC subsets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/run_cli.hpp"
#include "common/test_data.hpp"
#include "io/calibration_yaml.hpp"
#include "io/trajectory_io.hpp"

namespace dsvio::test {
namespace {

namespace fs = std::filesystem;

TEST(RunCli, RealEurocSubsets) {
  DSVIO_REQUIRE_EUROC(mh, "MH_01_easy_0to10s");
  DSVIO_REQUIRE_EUROC(v1, "V1_01_easy_2s5");
  const fs::path dir = scratchDir("run_cli_real");
  const CliResult r = runDsvio("run --dataset '" + mh.string() + "' --init groundtruth --json '" +
                                   (dir / "mh.json").string() + "'",
                               "run_mh");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "mh.json"));
  EXPECT_LE(j.at("ate").at("se3").at("ate_rmse_m").get<double>(), 0.012);
  EXPECT_EQ(j.at("poses_written").get<int>(), 200);
  const CliResult s = runDsvio(
      "run --dataset '" + v1.string() + "' --json '" + (dir / "v1.json").string() + "'", "run_v1");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const nlohmann::json k = nlohmann::json::parse(slurp(dir / "v1.json"));
  EXPECT_EQ(k.at("init").get<std::string>(), "static");
  // The image-stillness veto sees 1.65 px of vibration wobble in the first second (limit 1.5 px):
  // static alone starts at 2.05 s (it started at 1 s only while a renewal of every track's id on
  // frame 20 hid that frame pair from the veto). `--mode dsvio` (auto) starts at 1 s.
  EXPECT_GT(k.at("initialized_at_s").get<double>(), 0.8);
  EXPECT_LT(k.at("initialized_at_s").get<double>(), 2.2);
  EXPECT_EQ(k.at("resets").get<int>(), 0);
  const CliResult a = runDsvio("run --dataset '" + v1.string() + "' --mode dsvio --json '" +
                                   (dir / "v1_auto.json").string() + "'",
                               "run_v1_auto");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const nlohmann::json ka = nlohmann::json::parse(slurp(dir / "v1_auto.json"));
  EXPECT_LE(ka.at("initialized_at_s").get<double>(), 1.0 + 1e-6);
  EXPECT_EQ(ka.at("resets").get<int>(), 0);
}

}  // namespace
}  // namespace dsvio::test
