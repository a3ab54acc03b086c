// A smoke run of `dsvio ablation` on a tiny suite (one 5 s trajectory along the real V1_01
// ground truth, one seed, no real clip): table and JSON structure, finite values, and the rendered
// sequence reused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/run_cli.hpp"
#include "common/test_data.hpp"

namespace dsvio::test {
namespace {

namespace fs = std::filesystem;

TEST(AblationCli, TinySuiteGivesTableAndJson) {
  const auto trajectory = sharedTrajectory("euroc_V1_01_easy.txt");
  if (!trajectory) GTEST_SKIP() << "../shared/data/trajectories not found";
  const fs::path dir = scratchDir("ablation_cli");
  fs::create_directories(dir / "traj");
  fs::copy_file(*trajectory, dir / "traj" / "v1.txt", fs::copy_options::overwrite_existing);
  const std::string args = "ablation --duration 5 --seeds 1 --real none --trajectories '" +
                           (dir / "traj").string() + "' --work '" + (dir / "work").string() +
                           "' --output-json '" + (dir / "a.json").string() + "'";
  const CliResult r = runDsvio(args, "ablation");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Table: header, rule, 7 configuration rows.
  for (const char* row :
       {"| smsckf |", "| dsvio off/smsckf |", "| dsvio off/keyframe |", "| dsvio cascade/smsckf |",
        "| dsvio cascade/keyframe |", "| dsvio joint/smsckf |", "| dsvio joint/keyframe |"}) {
    EXPECT_TRUE(contains(r.out, row)) << row << "\n" << r.out;
  }
  EXPECT_TRUE(contains(r.out, "| configuration | v1_s0 |")) << r.out;
  EXPECT_TRUE(contains(r.err, "dsvio ablation [1/1] v1_s0: 100/100 frames (100%)")) << r.err;
  EXPECT_TRUE(contains(r.err, "rendering")) << r.err;

  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "a.json"));
  ASSERT_EQ(j.at("configurations").size(), 7u);
  ASSERT_EQ(j.at("sequences").size(), 1u);
  const auto& seq = j.at("sequences").at(0);
  EXPECT_EQ(seq.at("kind").get<std::string>(), "simulated");
  EXPECT_EQ(seq.at("frames").get<int>(), 100);
  std::map<std::string, double> ate_by_config;
  for (const auto& c : j.at("configurations")) {
    const std::string name = c.at("name").get<std::string>();
    const auto& cell = seq.at("results").at(name);
    for (const char* key : {"ate_se3_m", "ate_posyaw_m", "ms_per_frame"}) {
      ASSERT_TRUE(cell.at(key).is_number()) << name << " " << key;
      const double v = cell.at(key).get<double>();
      EXPECT_TRUE(std::isfinite(v) && v > 0) << name << " " << key << " " << v;
    }
    EXPECT_LT(cell.at("ate_se3_m").get<double>(), 0.5) << name;
    EXPECT_EQ(cell.at("poses").get<int>(), 100) << name;
    EXPECT_TRUE(std::isfinite(c.at("mean_sim_ate_se3_m").get<double>())) << name;
    ate_by_config[name] = cell.at("ate_se3_m").get<double>();
  }
  // The grid is the --mode dsvio preset (IMU noise measured from the data) with attitude and clone
  // policy varied, so dsvio off/smsckf differs from smsckf by the noise meter alone.
  EXPECT_NE(ate_by_config.at("smsckf"), ate_by_config.at("dsvio off/smsckf"));

  // The rendered sequence is reused.
  const CliResult again = runDsvio(args, "ablation2");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_FALSE(contains(again.err, "rendering")) << again.err;
  EXPECT_EQ(again.out.substr(0, again.out.find("| smsckf |")),
            r.out.substr(0, r.out.find("| smsckf |")));
  // Deterministic: the same suite gives the same ATE for every configuration.
  const nlohmann::json j2 = nlohmann::json::parse(slurp(dir / "a.json"));
  for (const auto& c : j2.at("configurations")) {
    const std::string name = c.at("name").get<std::string>();
    EXPECT_EQ(j2.at("sequences").at(0).at("results").at(name).at("ate_se3_m").get<double>(),
              ate_by_config.at(name))
        << name;
  }
}

}  // namespace
}  // namespace dsvio::test
