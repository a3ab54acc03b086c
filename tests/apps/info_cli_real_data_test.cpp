// `dsvio info` on the real MH_01 subset: summary text and JSON.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/run_cli.hpp"
#include "common/test_data.hpp"
#include "io/fixture.hpp"

namespace dsvio::test {
namespace {

namespace fs = std::filesystem;

TEST(InfoCli, RealMh01TextSummary) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  const CliResult r = runDsvio("info --dataset '" + dir.string() + "'", "info_text");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("stereo frames  200 (cam0 200, cam1 200), 20.00 Hz"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("imu            2490 samples, 200.00 Hz"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2490 rows (pose-only)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fx 458.654 fy 457.296 cx 367.215 cy 248.375"), std::string::npos);
  EXPECT_NE(r.out.find("baseline     0.1101 m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("problems       none found"), std::string::npos) << r.out;
}

TEST(InfoCli, RealMh01Json) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  const CliResult r =
      runDsvio("info --dataset '" + (dir / "mav0").string() + "' --json", "info_json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // throws (fails the test) if not JSON
  EXPECT_EQ(j.at("stereo_frames").get<int>(), 200);
  EXPECT_EQ(j.at("imu").at("count").get<int>(), 2490);
  EXPECT_NEAR(j.at("imu").at("rate_hz").get<double>(), 200.0, 1e-9);
  EXPECT_TRUE(j.at("imu").at("covers_frames").get<bool>());
  EXPECT_EQ(j.at("ground_truth").at("rows").get<int>(), 2490);
  EXPECT_EQ(j.at("ground_truth").at("form").get<std::string>(), "pose-only");
  EXPECT_EQ(j.at("calibration").at("cam0").at("fx").get<double>(), 458.654);
  EXPECT_EQ(j.at("calibration").at("cam1").at("resolution"), nlohmann::json::array({752, 480}));
  EXPECT_NEAR(j.at("calibration").at("baseline_m").get<double>(), 0.110, 0.001);
  EXPECT_EQ(j.at("calibration").at("gyroscope_noise_density").get<double>(), 1.6968e-04);
  EXPECT_TRUE(j.at("problems").empty());
}

}  // namespace
}  // namespace dsvio::test
