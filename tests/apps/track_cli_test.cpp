// End-to-end tests of `dsvio track`: figures on stdout and in --json, PNGs with --video, one-line
// errors with exit 1.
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

TEST(TrackCli, RealMh01FiguresAndJson) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  const fs::path json = scratchDir("track_cli_json") / "track.json";
  const CliResult r = runDsvio(
      "track --dataset '" + dir.string() + "' --max-frames 30 --json '" + json.string() + "'",
      "track_json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("frames           30\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("reprojection     median"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("% within 1 px"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(j.at("frames").get<int>(), 30);
  EXPECT_GE(j.at("features_per_frame").at("min").get<int>(), 50);
  EXPECT_GT(j.at("stereo_match_rate").get<double>(), 0.5);
  EXPECT_GT(j.at("time_ms").at("mean").get<double>(), 0.0);
  EXPECT_GE(j.at("time_ms").at("p99").get<double>(), j.at("time_ms").at("p50").get<double>());
  EXPECT_GT(j.at("cpu_time_ms").at("mean").get<double>(), 0.0);
  EXPECT_TRUE(j.at("per_frame").at(0).contains("cpu_ms"));
  EXPECT_EQ(j.at("per_frame").size(), 30u);
  EXPECT_GT(j.at("scoring").at("tracks_scored").get<int>(), 100);
  EXPECT_LT(j.at("scoring").at("reprojection_median_px").get<double>(), 1.0);
  EXPECT_GT(j.at("scoring").at("epipolar_within_1px_pct").get<double>(), 50.0);
  // The split of the epipolar error: both parts below the whole's 1 px scale on real EuRoC.
  EXPECT_NE(r.out.find("epipolar split"), std::string::npos) << r.out;
  EXPECT_GT(j.at("scoring").at("epipolar_field_rms_px").get<double>(), 0.0);
  EXPECT_LT(j.at("scoring").at("epipolar_field_rms_px").get<double>(), 1.0);
  EXPECT_GT(j.at("scoring").at("epipolar_per_match_median_px").get<double>(), 0.0);
  EXPECT_LT(j.at("scoring").at("epipolar_per_match_median_px").get<double>(), 1.0);
}

TEST(TrackCli, ConfigSetsTheTrackerAndScoresByTrackLength) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  const fs::path scratch = scratchDir("track_cli_config");
  writeText(scratch / "thin.yaml",
            "tracker:\n  min_features_per_cell: 2\n  max_features_per_cell: 2\n");
  const fs::path json = scratch / "track.json";
  const CliResult r =
      runDsvio("track --dataset '" + dir.string() + "' --max-frames 10 --config '" +
                   (scratch / "thin.yaml").string() + "' --json '" + json.string() + "'",
               "track_config");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("by track length  median reprojection, 2-5: "), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  // 4 x 5 grid cells of at most 2 features (the default's minimum is over 50 per frame).
  EXPECT_LE(j.at("features_per_frame").at("median").get<double>(), 40.0);
  const auto& buckets = j.at("scoring").at("by_track_length");
  ASSERT_EQ(buckets.size(), 5u);
  EXPECT_EQ(buckets.at(0).at("min_frames").get<int>(), 2);
  EXPECT_GT(buckets.at(1).at("tracks").get<int>(), 0);  // 6-10 frames: the 10-frame run's tracks

  writeText(scratch / "bad.yaml", "tracker:\n  no_such_key: 1\n");
  const CliResult bad = runDsvio(
      "track --dataset '" + dir.string() + "' --config '" + (scratch / "bad.yaml").string() + "'",
      "track_bad_config");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_NE(bad.err.find("bad.yaml"), std::string::npos) << bad.err;
}

TEST(TrackCli, VideoWritesSideBySidePngs) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  const fs::path video = scratchDir("track_cli_video") / "frames";
  const CliResult r = runDsvio(
      "track --dataset '" + dir.string() + "' --max-frames 3 --video '" + video.string() + "'",
      "track_video");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"000000.png", "000001.png", "000002.png"}) {
    const auto img = io::readGrayImage(video / name);
    ASSERT_TRUE(img.isOk()) << img.message();
    EXPECT_EQ(img->width, 2 * 752);
    EXPECT_EQ(img->height, 480);
  }
  EXPECT_FALSE(fs::exists(video / "000003.png"));
}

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
  for (const auto& e : fs::directory_iterator(root / "mav0" / "cam1" / "data")) {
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
