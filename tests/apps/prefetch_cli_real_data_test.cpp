// `dsvio run --prefetch N` on the real MH_01 clip gives the same TUM bytes as decoding on the
// frame thread (--prefetch 0).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "apps/prefetch_cli.hpp"
#include "apps/run_cli.hpp"
#include "common/test_data.hpp"

namespace dsvio::test {
namespace {

namespace fs = std::filesystem;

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
