// `dsvio run`'s estimator flags (--mode, --attitude, --clone-policy: values, precedence, usage
// errors) and a smoke run of `dsvio ablation` on a tiny suite (one 5 s trajectory, one seed, no
// real clip): table and JSON structure, finite values, and the rendered sequence reused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/run_cli.hpp"
#include "common/test_data.hpp"

namespace dsvio::test {
namespace {

namespace fs = std::filesystem;

TEST(EstimatorFlagsCli, BadValuesAreUsageErrors) {
  for (const char* args : {"run --dataset x --attitude dual", "run --dataset x --clone-policy lru",
                           "run --dataset x --mode ekf", "run --dataset x --init moving",
                           "ablation --seeds", "ablation --jobs two"}) {
    const CliResult r = runDsvio(args, "flags_bad");
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  }
  const CliResult r = runDsvio("run --dataset x --attitude dual", "flags_bad_msg");
  EXPECT_TRUE(contains(r.err, "unknown attitude coupling 'dual' (off, cascade, joint)")) << r.err;
}

// --print-config shows what a run would use: presets, then explicit flags over them (the values;
// their origins: PrintConfigSaysWhereEachValueCameFrom).
TEST(EstimatorFlagsCli, ModePresetsAndExplicitFlagsInThePrintedConfig) {
  const auto config = [](const std::string& flags) {
    const CliResult r = runDsvio("run --print-config " + flags, "flags_cfg");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return withoutOrigins(r.out);
  };
  const std::string defaults = config("");
  EXPECT_TRUE(contains(defaults, "clone_policy: smsckf")) << defaults;
  EXPECT_TRUE(contains(defaults, "attitude:\n  mode: off")) << defaults;
  EXPECT_EQ(config("--mode smsckf"), defaults);  // the mode is a key, smsckf its default
  const std::string dsvio = config("--mode dsvio");
  // The preset the ablation chose (README "Ablation"): keyframe clone removal, no attitude
  // coupling.
  EXPECT_TRUE(contains(dsvio, "clone_policy: keyframe")) << dsvio;
  EXPECT_TRUE(contains(dsvio, "attitude:\n  mode: off")) << dsvio;
  // The IMU noise (imu.noise_from_data) and the image noise measured from the data.
  EXPECT_TRUE(contains(dsvio, "\n  noise_from_data: true")) << dsvio;
  EXPECT_TRUE(contains(defaults, "\n  noise_from_data: false")) << defaults;
  EXPECT_TRUE(contains(config("--mode dsvio --imu-noise datasheet"), "\n  noise_from_data: false"));
  EXPECT_TRUE(contains(config("--imu-noise measured"), "\n  noise_from_data: true"));
  EXPECT_TRUE(contains(dsvio, "feature_noise_from_data: false")) << dsvio;  // README
  EXPECT_TRUE(contains(defaults, "feature_noise_from_data: false")) << defaults;
  EXPECT_TRUE(
      contains(config("--mode dsvio --feature-noise measured"), "feature_noise_from_data: true"));
  EXPECT_EQ(config("--feature-noise configured"), defaults);
  EXPECT_TRUE(contains(config("--mode dsvio --attitude joint"), "attitude:\n  mode: joint"));
  const std::string mixed = config("--mode dsvio --attitude cascade --clone-policy smsckf");
  EXPECT_TRUE(contains(mixed, "clone_policy: smsckf")) << mixed;
  EXPECT_TRUE(contains(mixed, "attitude:\n  mode: cascade")) << mixed;
  EXPECT_TRUE(contains(config("--clone-policy keyframe"), "clone_policy: keyframe"));
}

// --mode paper: the paper's literal design (pipeline/presets.hpp), explicit flags over it.
TEST(EstimatorFlagsCli, PaperModeIsThePapersDesign) {
  const auto config = [](const std::string& flags) {
    const CliResult r = runDsvio("run --print-config " + flags, "flags_paper");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return withoutOrigins(r.out);
  };
  const std::string defaults = config("");
  const std::string paper = config("--mode paper");
  for (const char* part :
       {"attitude:\n  mode: cascade", "clone_policy: keyframe", "  window_s: 0.0  # accelerometer",
        "  motion_sigma_mps2: 0.0\n", "  every_n_samples: 1\n", "  cascade_consistent: false",
        "  min_track_length: 3\n", "    min_parallax_px: 10.0", "    compensate_rotation: false",
        "    min_tracked_features: 20\n"}) {
    EXPECT_TRUE(contains(paper, part)) << part << "\n" << paper;
  }
  // What we changed is what the defaults hold (README "Estimator modes").
  EXPECT_TRUE(contains(defaults, "  window_s: 0.05  # accelerometer")) << defaults;
  EXPECT_TRUE(contains(defaults, "  cascade_consistent: true")) << defaults;
  const std::string mixed = config("--mode paper --attitude joint --clone-policy smsckf");
  EXPECT_TRUE(contains(mixed, "attitude:\n  mode: joint")) << mixed;
  EXPECT_TRUE(contains(mixed, "clone_policy: smsckf")) << mixed;
  EXPECT_TRUE(contains(mixed, "  window_s: 0.0  # accelerometer")) << mixed;
  const CliResult bad = runDsvio("run --dataset x --mode papers", "flags_paper_bad");
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_TRUE(contains(bad.err, "(smsckf, dsvio, paper)")) << bad.err;
}

// Each value not at its default ends in "# from: <origin>": the file, the file's mode, --mode,
// a flag; a file's `mode` goes under its own keys, --mode over them.
TEST(EstimatorFlagsCli, PrintConfigSaysWhereEachValueCameFrom) {
  const fs::path dir = scratchDir("flags_origin");
  std::ofstream(dir / "c.yaml")
      << "mode: dsvio\nestimator:\n  clone_policy: smsckf\n  window: 12\n";
  const auto config = [&](const std::string& flags) {
    const CliResult r = runDsvio(
        "run --print-config --config '" + (dir / "c.yaml").string() + "' " + flags, "flags_origin");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
  };
  const std::string file = config("");
  for (const char* line :
       {"mode: dsvio  # preset under the keys below (pipeline/presets.hpp)  # from: file\n",
        "\n  clone_policy: smsckf  # from: file\n",
        "\n  window: 12  # camera clones N  # from: file\n",
        "  noise_from_data: true  # propagation noise measured from the IMU stream, the densities "
        "above its floor  # from: file, mode dsvio\n",
        "\n  mode: auto  # first state; groundtruth: the dataset's (evaluation only)  # from: "
        "file, "
        "mode dsvio\n",
        "\n  grid_rows: 4\n"}) {
    EXPECT_TRUE(contains(file, line)) << line << "\n" << file;
  }
  const std::string flags = config("--mode paper --init dynamic");
  for (const char* line :
       {"mode: paper  # preset under the keys below (pipeline/presets.hpp)  # from: flag "
        "--mode\n",
        "\n  clone_policy: keyframe  # from: mode paper\n",
        "\n  window: 12  # camera clones N  # from: file\n",
        "\n  mode: dynamic  # first state; groundtruth: the dataset's (evaluation only)  # from: "
        "flag --init\n",
        "  noise_from_data: false  # propagation noise measured from the IMU stream, the densities "
        "above its floor\n"}) {
    EXPECT_TRUE(contains(flags, line)) << line << "\n" << flags;
  }
}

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
