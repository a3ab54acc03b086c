// `dsvio run`'s estimator flags (--mode, --attitude, --clone-policy: values, precedence, usage
// errors). The smoke run of `dsvio ablation`: ablation_cli_slow_test.cpp.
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
  // The preset the ablation chose (docs/ablation.md): keyframe clone removal, no attitude
  // coupling.
  EXPECT_TRUE(contains(dsvio, "clone_policy: keyframe")) << dsvio;
  EXPECT_TRUE(contains(dsvio, "attitude:\n  mode: off")) << dsvio;
  // The noise measured from the data: the IMU's (imu.noise_from_data) and the image's.
  EXPECT_TRUE(contains(dsvio, "\n  noise_from_data: true")) << dsvio;
  EXPECT_TRUE(contains(defaults, "\n  noise_from_data: false")) << defaults;
  EXPECT_TRUE(contains(config("--mode dsvio --imu-noise datasheet"), "\n  noise_from_data: false"));
  EXPECT_TRUE(contains(config("--imu-noise measured"), "\n  noise_from_data: true"));
  EXPECT_TRUE(contains(dsvio, "feature_noise_from_data: false")) << dsvio;  // docs/feature_noise.md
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
  // What we changed is what the defaults hold (README, "Estimator modes").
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

}  // namespace
}  // namespace dsvio::test
