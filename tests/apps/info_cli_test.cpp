// End-to-end tests of `dsvio info`: summary text and JSON on stdout, one-line errors with exit 1
// (on the real MH_01 subset: info_cli_real_data_test.cpp).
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

size_t lineCount(const std::string& s) {
  return static_cast<size_t>(std::count(s.begin(), s.end(), '\n'));
}

TEST(InfoCli, KalibrCalibrationAndProblemsListed) {
  FixtureSpec spec;
  spec.ground_truth = false;
  const fs::path root = writeFixtureDataset("info_cli_kalibr", spec);
  // A Kalibr camchain for the fixture's 40x30 cameras (EuRoC extrinsics, other intrinsics).
  std::string camchain = kalibrCamchainEuroc();
  for (const char* from :
       {"[458.654, 457.296, 367.215, 248.375]", "[457.587, 456.134, 379.999, 255.238]"}) {
    camchain.replace(camchain.find(from), std::string(from).size(), "[41.0, 42.0, 20.0, 15.0]");
  }
  for (int k = 0; k < 2; ++k) camchain.replace(camchain.find("[752, 480]"), 10, "[40, 30]");
  writeText(root / "kalibr" / "camchain-imucam.yaml", camchain);
  writeText(root / "kalibr" / "imu.yaml", kalibrImuEuroc());
  const CliResult r = runDsvio("info --json --dataset '" + root.string() + "' --calib '" +
                                   (root / "kalibr" / "camchain-imucam.yaml").string() + "'",
                               "info_kalibr");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("stereo_frames").get<int>(), 6);
  EXPECT_EQ(j.at("calibration").at("cam0").at("fy").get<double>(), 42.0);
  EXPECT_NE(j.at("calibration").at("source").get<std::string>().find("imu.yaml"),
            std::string::npos);
  ASSERT_EQ(j.at("problems").size(), 1u);
  EXPECT_NE(j.at("problems")[0].get<std::string>().find("no ground truth"), std::string::npos);
}

TEST(InfoCli, MissingFolderIsOneStderrLineAndExit1) {
  const fs::path missing = scratchDir("info_cli_missing") / "no_such_dataset";
  const CliResult r = runDsvio("info --dataset '" + missing.string() + "'", "info_missing");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(r.err, "dsvio: error: " + missing.string() + ": no such folder\n");
  EXPECT_EQ(lineCount(r.err), 1u);
}

TEST(InfoCli, BadDatasetsAreOneStderrLineAndExit1) {
  const fs::path root = writeFixtureDataset("info_cli_bad");
  replaceLine(root / "mav0" / "imu0" / "data.csv", 7, "999,0,0,0,0,0,0");
  CliResult r = runDsvio("info --dataset '" + root.string() + "'", "info_bad_imu");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(lineCount(r.err), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("dsvio: error: " + (root / "mav0" / "imu0" / "data.csv").string() +
                            ":7: timestamp 999 goes backwards",
                        0),
            0u)
      << r.err;

  const fs::path root2 = writeFixtureDataset("info_cli_bad_calib");
  r = runDsvio(
      "info --dataset '" + root2.string() + "' --calib '" + (root2 / "none.yaml").string() + "'",
      "info_bad_calib");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "dsvio: error: " + (root2 / "none.yaml").string() + ": cannot open file\n");
}

TEST(InfoCli, UsageErrors) {
  const CliResult usage = runDsvio("info", "info_usage");  // --dataset is required (CLI11)
  EXPECT_EQ(usage.exit_code, 2);                           // a usage error, not a bad-input error
  EXPECT_NE(usage.err.find("--dataset"), std::string::npos);
  const CliResult help = runDsvio("info --help", "info_help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--dataset"), std::string::npos);
  EXPECT_NE(help.out.find("--json"), std::string::npos);
}

}  // namespace
}  // namespace dsvio::test
