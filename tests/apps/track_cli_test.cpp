// End-to-end tests of `dsvio track` on a tiny dataset and its one-line errors with exit 1 (on the
// real MH_01 subset: track_cli_real_data_test.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/run_cli.hpp"
#include "common/test_data.hpp"
#include "io/fixture.hpp"
#include "io/image_file.hpp"

namespace dsvio::test {
namespace {

namespace fs = std::filesystem;

TEST(TrackCli, TinyDatasetWithoutGroundTruthRuns) {
  FixtureSpec spec;
  spec.ground_truth = false;
  const fs::path root = writeFixtureDataset("track_cli_tiny", spec);
  const CliResult r = runDsvio("track --dataset '" + root.string() + "'", "track_tiny");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("frames           6\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("scoring          skipped (no ground truth)"), std::string::npos) << r.out;
}

TEST(TrackCli, ErrorsAreOneLineWithExitOne) {
  const CliResult missing = runDsvio("track --dataset /nonexistent/dsvio_dataset", "track_missing");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.err.rfind("dsvio: error: ", 0), 0u) << missing.err;
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;
  EXPECT_TRUE(missing.out.empty());

  // A corrupt image in the middle of the sequence: the error names it, no JSON is left behind.
  const fs::path root = writeFixtureDataset("track_cli_corrupt");
  fs::path victim;
  for (const auto& e : fs::directory_iterator(root / "mav0" / "cam0" / "data")) {
    if (victim.empty() || e.path() > victim) victim = e.path();
  }
  writeText(victim, "not a png");
  const fs::path json = scratchDir("track_cli_corrupt_json") / "t.json";
  const CliResult corrupt = runDsvio(
      "track --dataset '" + root.string() + "' --json '" + json.string() + "'", "track_corrupt");
  EXPECT_EQ(corrupt.exit_code, 1);
  EXPECT_EQ(corrupt.err.rfind("dsvio: error: ", 0), 0u) << corrupt.err;
  EXPECT_NE(corrupt.err.find(victim.filename().string()), std::string::npos) << corrupt.err;
  EXPECT_FALSE(fs::exists(json));

  const CliResult usage = runDsvio("track", "track_usage");  // --dataset is required
  EXPECT_EQ(usage.exit_code, 2);
}

}  // namespace
}  // namespace dsvio::test
