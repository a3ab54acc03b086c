// `dsvio demo`'s usage errors (the shortened demo itself: demo_cli_slow_test.cpp).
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

TEST(DemoCli, BadDurationFailsWithOneLine) {
  const fs::path dir = scratchDir("demo_cli_bad") / "demo";
  const CliResult r = runDsvio("demo --output '" + dir.string() + "' --duration 0", "demo_bad");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "dsvio: error: --duration must be between 1 and 3600 s\n");
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
}  // namespace dsvio::test
