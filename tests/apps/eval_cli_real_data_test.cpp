// `dsvio eval` on the real EuRoC ground truth.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/run_cli.hpp"
#include "common/test_data.hpp"

namespace dsvio::test {
namespace {

namespace fs = std::filesystem;

nlohmann::json readJson(const fs::path& path) { return nlohmann::json::parse(slurp(path)); }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(EvalCli, RealEurocGroundTruthAgainstItsTumCopy) {
  // The subset's pose-only ground truth and the whole-sequence TUM copy of EuRoC's ground truth
  // describe the same motion: every subset row must match and the error vanish.
  DSVIO_REQUIRE_EUROC(seq, "MH_01_easy_0to10s");
  const auto shared = sharedDataDir();
  if (!shared) GTEST_SKIP() << "../shared/data absent";
  const fs::path gt = seq / "mav0/state_groundtruth_estimate0/data.csv";
  const fs::path tum = *shared / "trajectories/euroc_MH_01_easy.txt";
  const fs::path dir = scratchDir("eval_cli_real");
  const auto r =
      runDsvio("eval -g " + q(tum) + " -e " + q(gt) + " --json " + q(dir / "j.json"), "eval_real");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = readJson(dir / "j.json");
  EXPECT_EQ(j["matched"], j["estimate_poses"]);
  EXPECT_GT(j["matched"].get<int>(), 1000);
  EXPECT_LT(j["ate_rmse_m"].get<double>(), 1e-4);
  EXPECT_LT(j["rot_rmse_deg"].get<double>(), 1e-2);
}

}  // namespace
}  // namespace dsvio::test
