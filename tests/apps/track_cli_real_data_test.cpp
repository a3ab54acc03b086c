// `dsvio track` on the real MH_01 subset: figures on stdout and in --json, the tracker's config
// keys, PNGs with --video.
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

}  // namespace
}  // namespace dsvio::test
