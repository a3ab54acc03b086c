// `dsvio run --prefetch N` (image decode on a second thread) gives the same TUM bytes as decoding
// on the frame thread (--prefetch 0), on a simulated sequence (the real MH_01 clip:
// prefetch_cli_real_data_test.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "apps/prefetch_cli.hpp"
#include "apps/run_cli.hpp"
#include "common/test_data.hpp"

namespace dsvio::test {
namespace {

namespace fs = std::filesystem;

TEST(PrefetchCli, SameTrajectoryBytesWithAndWithoutReadAhead) {
  const fs::path dir = scratchDir("prefetch_cli_sim");
  const fs::path seq = dir / "seq";
  const CliResult sim = runDsvio("sim --output '" + seq.string() +
                                     "' --profile mav --duration 3 --seed 4 --resolution-scale 0.5",
                                 "prefetch_sim");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const std::string args = "run --dataset '" + seq.string() + "' --init groundtruth";
  const std::string sequential = runWithPrefetch(args, 0, dir);
  EXPECT_GT(sequential.size(), 1000u);
  EXPECT_EQ(runWithPrefetch(args, 1, dir), sequential);
  EXPECT_EQ(runWithPrefetch(args, 4, dir), sequential);
}

}  // namespace
}  // namespace dsvio::test
