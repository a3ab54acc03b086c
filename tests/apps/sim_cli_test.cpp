// End-to-end tests of `dsvio sim`: a short sequence that `dsvio info` reads, the JSON summary and
// progress lines, the documented help, and one-line errors (exit 1) that leave no output folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/run_cli.hpp"
#include "common/test_data.hpp"

namespace dsvio::test {
namespace {

namespace fs = std::filesystem;

void expectNoOutput(const fs::path& out) {
  EXPECT_FALSE(fs::exists(out)) << out;
  EXPECT_FALSE(fs::exists(out.string() + ".partial")) << out;
}

TEST(SimCli, ShortSequenceWithJsonSummaryThatInfoReads) {
  const fs::path out = scratchDir("sim_cli_ok") / "seq";
  const CliResult r = runDsvio("sim --output '" + out.string() +
                                   "' --profile handheld --duration 1 --seed 5 "
                                   "--resolution-scale 0.5 --photometric gain1=1.6 --json",
                               "sim_ok");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("frames").get<int>(), 20);
  EXPECT_EQ(j.at("imu_samples").get<int>(), 200);
  EXPECT_EQ(j.at("ground_truth_rows").get<int>(), 200);
  EXPECT_DOUBLE_EQ(j.at("duration_s").get<double>(), 1.0);
  EXPECT_EQ(j.at("resolution").at(0).get<int>(), 376);
  EXPECT_GT(j.at("frames_per_s").get<double>(), 0.0);
  EXPECT_GT(j.at("seconds").get<double>(), 0.0);
  // Progress on stderr (not a terminal here): a line per 10 %, ending at 100 %.
  EXPECT_NE(r.err.find("dsvio sim: 20/20 frames (100%)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dsvio sim: 2/20 frames (10%)"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));

  const CliResult info = runDsvio("info --dataset '" + out.string() + "' --json", "sim_info");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json ij = nlohmann::json::parse(info.out);
  EXPECT_EQ(ij.at("stereo_frames").get<int>(), 20);
  EXPECT_EQ(ij.at("imu").at("count").get<int>(), 200);
  EXPECT_EQ(ij.at("ground_truth").at("form").get<std::string>(), "17-column");
  EXPECT_TRUE(ij.at("problems").empty()) << info.out;
}

TEST(SimCli, HelpDocumentsProfilesPhotometricSyntaxAndLayout) {
  const CliResult r = runDsvio("sim --help", "sim_help");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s : {"--trajectory", "--profile", "static-start", "aggressive", "--duration",
                        "--start", "--seed", "--imu-noise", "gain1=1.6", "brightness=ramp:0.6",
                        "step:F@T", "blur=", "noise=SIGMA", "state_groundtruth_estimate0",
                        "camchain-imucam.yaml", "DIR.partial"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  }
}

TEST(SimCli, BadTrajectoriesFailWithOneLineAndNoOutput) {
  const fs::path dir = scratchDir("sim_cli_bad");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  std::string good, nan_rows, backwards;
  for (int i = 0; i < 600; ++i) {
    char line[128];
    std::snprintf(line, sizeof line, "%.3f %.4f 0.5 1.0 0 0 0 1\n", 100.0 + 0.005 * i, 0.002 * i);
    good += line;
    nan_rows += i == 300 ? std::string("101.5 nan 0.5 1.0 0 0 0 1\n") : line;
    backwards += i == 300 ? std::string("100.2 0.6 0.5 1.0 0 0 0 1\n") : line;
  }
  struct Case {
    fs::path file;
    std::string extra, expect;
  };
  const std::vector<Case> cases = {
      {write("empty.txt", ""), "", "empty.txt"},
      {write("short.txt", "100.0 0 0 0 0 0 0 1\n100.005 0 0 0 0 0 0 1\n"), "", "short.txt"},
      {write("nan.txt", nan_rows), "", "nan.txt:301"},
      {write("backwards.txt", backwards), "", "backwards.txt:301"},
      {write("good.txt", good), "--duration 20", "outside the trajectory"},
      {dir / "good.txt", "--start 4", "outside the trajectory"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const fs::path out = dir / ("out" + std::to_string(k++));
    const CliResult r = runDsvio("sim --output '" + out.string() + "' --trajectory '" +
                                     c.file.string() + "' --resolution-scale 0.25 " + c.extra,
                                 "sim_bad");
    expectOneLineError(r, c.expect);
    expectNoOutput(out);
  }
}

TEST(SimCli, BadOptionsAndExistingOutput) {
  const fs::path dir = scratchDir("sim_cli_opts");
  const std::string base = "sim --duration 1 --resolution-scale 0.25 --output '";
  expectOneLineError(runDsvio(base + (dir / "a").string() + "' --photometric gain3=2", "sim_o1"),
                     "--photometric");
  expectNoOutput(dir / "a");
  expectOneLineError(runDsvio(base + (dir / "b").string() + "' --imu-noise loud", "sim_o2"),
                     "--imu-noise");
  expectNoOutput(dir / "b");
  expectOneLineError(runDsvio(base + (dir / "c").string() + "' --profile jetpack", "sim_o3"),
                     "unknown profile 'jetpack'");
  expectNoOutput(dir / "c");
  fs::create_directories(dir / "taken");
  expectOneLineError(runDsvio(base + (dir / "taken").string() + "'", "sim_o4"), "already exists");
  EXPECT_TRUE(fs::is_empty(dir / "taken"));
  // --profile and --trajectory together is a usage error (exit 2).
  EXPECT_EQ(runDsvio(base + (dir / "d").string() + "' --profile mav --trajectory x.txt", "sim_o5")
                .exit_code,
            2);
}

}  // namespace
}  // namespace dsvio::test
