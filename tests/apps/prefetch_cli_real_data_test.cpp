// `dsvio run --prefetch N` on the real MH_01 clip gives the same TUM bytes as decoding on the
// frame thread (--prefetch 0).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/run_cli.hpp"
#include "common/test_data.hpp"

namespace dsvio::test {
namespace {

namespace fs = std::filesystem;

// The TUM file of `dsvio run ARGS --prefetch DEPTH`.
std::string runWithPrefetch(const std::string& args, int depth, const fs::path& dir) {
  const fs::path traj = dir / ("traj_p" + std::to_string(depth) + ".txt");
  const fs::path json = dir / ("stats_p" + std::to_string(depth) + ".json");
  const CliResult r = runDsvio(args + " --prefetch " + std::to_string(depth) + " --output '" +
                                   traj.string() + "' --json '" + json.string() + "'",
                               dir.filename().string() + std::to_string(depth));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(j.at("prefetch").get<int>(), depth);
  return slurp(traj);
}

TEST(PrefetchCli, RealClipSameTrajectoryBytes) {
  DSVIO_REQUIRE_EUROC(mh, "MH_01_easy_0to10s");
  const fs::path dir = scratchDir("prefetch_cli_real");
  const std::string args = "run --dataset '" + mh.string() + "' --mode dsvio";
  const std::string sequential = runWithPrefetch(args, 0, dir);
  EXPECT_GT(sequential.size(), 1000u);
  EXPECT_EQ(runWithPrefetch(args, 2, dir), sequential);
}

}  // namespace
}  // namespace dsvio::test
