// A run's configuration from its sources: defaults < the file's `mode` preset < the file's keys <
// the --mode preset (which replaces the file's) < the flags; each value's origin; the printed
// configuration reads back as the same configuration.
#include "pipeline/run_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "common/test_data.hpp"

namespace dsvio::pipeline {
namespace {

namespace fs = std::filesystem;

// Each file in its own folder: the tests run in parallel processes.
fs::path writeConfig(const std::string& name, const std::string& text) {
  const fs::path file = test::scratchDir("run_config_" + name) / name;
  std::ofstream(file) << text;
  return file;
}

std::string yaml(OdometryConfig config) { return configSchema(&config).toYaml(); }

std::string origin(const RunConfig& run, const std::string& key) {
  const auto it = run.origin.find(key);
  return it == run.origin.end() ? "default" : it->second;
}

TEST(RunConfig, DefaultsWithoutFileOrChoice) {
  const auto run = resolveRunConfig({}, {});
  ASSERT_TRUE(run.isOk()) << run.message();
  EXPECT_EQ(yaml(run->config), yaml(OdometryConfig{}));
  EXPECT_TRUE(run->origin.empty());
}

TEST(RunConfig, ModeFlagIsThePresetOverTheDefaults) {
  for (Preset p : {Preset::kSmsckf, Preset::kDsvio, Preset::kPaper}) {
    EstimatorChoice choice;
    choice.mode = p;
    const auto run = resolveRunConfig({}, choice);
    ASSERT_TRUE(run.isOk()) << run.message();
    EXPECT_EQ(yaml(run->config), yaml(presetConfig(p))) << toString(p);
    EXPECT_EQ(origin(*run, "mode"), "flag --mode");
    EXPECT_EQ(origin(*run, "attitude.mode"), "mode " + toString(p));
  }
}

TEST(RunConfig, TheFilesModeGoesUnderTheFilesKeys) {
  const fs::path file = writeConfig("dsvio.yaml",
                                    "mode: dsvio\n"
                                    "estimator:\n  clone_policy: smsckf\n  window: 12\n");
  const auto run = resolveRunConfig(file, {});
  ASSERT_TRUE(run.isOk()) << run.message();
  const OdometryConfig& c = run->config;
  EXPECT_EQ(c.mode, Preset::kDsvio);
  EXPECT_EQ(c.msckf.clone_policy, estimator::ClonePolicyKind::kSmsckf);  // the file's key
  EXPECT_EQ(c.msckf.max_clones, 12);
  EXPECT_EQ(c.init, InitMode::kAuto);            // the file's preset
  EXPECT_TRUE(c.msckf.noise_from_data.enabled);  // the file's preset
  EXPECT_EQ(origin(*run, "mode"), "file");
  EXPECT_EQ(origin(*run, "estimator.clone_policy"), "file");
  EXPECT_EQ(origin(*run, "estimator.window"), "file");
  EXPECT_EQ(origin(*run, "init.mode"), "file, mode dsvio");
  EXPECT_EQ(origin(*run, "imu.noise_from_data"), "file, mode dsvio");
  EXPECT_EQ(origin(*run, "tracker.grid_rows"), "default");
  const auto loaded = loadOdometryConfig(file.string());
  ASSERT_TRUE(loaded.isOk()) << loaded.message();
  EXPECT_EQ(yaml(*loaded), yaml(c));
}

TEST(RunConfig, ModeFlagReplacesTheFilesModeAndGoesOverItsKeys) {
  const fs::path file = writeConfig("dsvio_flag.yaml",
                                    "mode: dsvio\n"
                                    "estimator:\n  clone_policy: smsckf\n  window: 12\n");
  EstimatorChoice choice;
  choice.mode = Preset::kPaper;
  const auto run = resolveRunConfig(file, choice);
  ASSERT_TRUE(run.isOk()) << run.message();
  const OdometryConfig& c = run->config;
  EXPECT_EQ(c.mode, Preset::kPaper);
  EXPECT_EQ(c.msckf.clone_policy, estimator::ClonePolicyKind::kKeyframe);  // over the file
  EXPECT_EQ(c.msckf.max_clones, 12);                                       // the file's key
  EXPECT_FALSE(c.msckf.noise_from_data.enabled);  // the file's dsvio preset is not applied
  EXPECT_EQ(modeName(c), "paper");
  EXPECT_EQ(origin(*run, "mode"), "flag --mode");
  EXPECT_EQ(origin(*run, "estimator.clone_policy"), "mode paper");
  EXPECT_EQ(origin(*run, "estimator.window"), "file");
  EXPECT_EQ(origin(*run, "imu.noise_from_data"), "default");
}

TEST(RunConfig, FlagsGoOverEverything) {
  const fs::path file = writeConfig("flags.yaml", "mode: paper\nattitude:\n  mode: joint\n");
  EstimatorChoice choice;
  choice.mode = Preset::kDsvio;
  ASSERT_TRUE(setEstimatorChoice(&choice, "init", "dynamic").isOk());
  ASSERT_TRUE(setEstimatorChoice(&choice, "attitude", "cascade").isOk());
  ASSERT_TRUE(setEstimatorChoice(&choice, "clone-policy", "smsckf").isOk());
  ASSERT_TRUE(setEstimatorChoice(&choice, "online-calib", "time").isOk());
  ASSERT_TRUE(setEstimatorChoice(&choice, "imu-noise", "datasheet").isOk());
  ASSERT_TRUE(setEstimatorChoice(&choice, "feature-noise", "measured").isOk());
  const auto run = resolveRunConfig(file, choice);
  ASSERT_TRUE(run.isOk()) << run.message();
  const OdometryConfig& c = run->config;
  EXPECT_EQ(c.init, InitMode::kDynamic);
  EXPECT_EQ(c.attitude.mode, AttitudeMode::kCascade);
  EXPECT_EQ(c.msckf.clone_policy, estimator::ClonePolicyKind::kSmsckf);
  EXPECT_EQ(c.msckf.calib.mode, estimator::OnlineCalib::kTime);
  EXPECT_FALSE(c.msckf.noise_from_data.enabled);
  EXPECT_TRUE(c.msckf.feature_noise_from_data.enabled);
  EXPECT_EQ(c.attitude.gravity.window_s, OdometryConfig{}.attitude.gravity.window_s);  // no paper
  EXPECT_EQ(origin(*run, "init.mode"), "flag --init");
  EXPECT_EQ(origin(*run, "attitude.mode"), "flag --attitude");
  EXPECT_EQ(origin(*run, "estimator.clone_policy"), "flag --clone-policy");
  EXPECT_EQ(origin(*run, "estimator.online_calib"), "flag --online-calib");
  EXPECT_EQ(origin(*run, "imu.noise_from_data"), "flag --imu-noise");
  EXPECT_EQ(origin(*run, "estimator.feature_noise_from_data"), "flag --feature-noise");
}

TEST(RunConfig, InitIsAKeyOfTheFile) {
  const fs::path file = writeConfig("init.yaml", "init:\n  mode: dynamic\n");
  const auto run = resolveRunConfig(file, {});
  ASSERT_TRUE(run.isOk()) << run.message();
  EXPECT_EQ(run->config.init, InitMode::kDynamic);
  EstimatorChoice choice;
  choice.mode = Preset::kSmsckf;  // --mode sets its init over the file's
  EXPECT_EQ(resolveRunConfig(file, choice)->config.init, InitMode::kStatic);
  const auto bad = loadOdometryConfig(writeConfig("bad.yaml", "init:\n  mode: moving\n").string());
  ASSERT_FALSE(bad.isOk());
  EXPECT_NE(bad.message().find("'init.mode' must be one of: static, groundtruth, dynamic, auto"),
            std::string::npos)
      << bad.message();
}

TEST(RunConfig, FileErrorsNameTheFileAndKey) {
  const fs::path typo = writeConfig("typo.yaml", "mode: dsvio\nestimator:\n  windw: 3\n");
  const auto r = resolveRunConfig(typo, {});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("typo.yaml:3: unknown key 'estimator.windw'"), std::string::npos)
      << r.message();
  const auto bad_mode = resolveRunConfig(writeConfig("mode.yaml", "mode: ekf\n"), {});
  ASSERT_FALSE(bad_mode.isOk());
  EXPECT_NE(bad_mode.message().find("'mode' must be one of: smsckf, dsvio, paper"),
            std::string::npos)
      << bad_mode.message();
  EXPECT_FALSE(
      resolveRunConfig(writeConfig("neg.yaml", "estimator:\n  feature_sigma_px: -1\n"), {}).isOk());
}

TEST(RunConfig, PrintedConfigNamesOriginsAndReadsBack) {
  const fs::path file = writeConfig("print.yaml", "mode: dsvio\nestimator:\n  window: 12\n");
  EstimatorChoice choice;
  choice.init = InitMode::kDynamic;
  const auto run = resolveRunConfig(file, choice);
  ASSERT_TRUE(run.isOk()) << run.message();
  const std::string text = configYamlWithOrigins(*run);
  for (const char* line : {"mode: dsvio  # preset under the keys below (pipeline/presets.hpp)  # "
                           "from: file\n",
                           "  window: 12  # camera clones N  # from: file\n",
                           "  mode: dynamic  # first state; groundtruth: the dataset's (evaluation "
                           "only)  # from: flag --init\n",
                           "  noise_from_data: true  # propagation noise measured from the IMU "
                           "stream, the densities above its floor  # from: file, mode dsvio\n",
                           "  grid_rows: 4\n"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
  }
  // Every line not at its default says where it came from; the others carry no "from:".
  std::istringstream lines(text);
  size_t marked = 0;
  for (std::string l; std::getline(lines, l);) marked += l.find("# from: ") != std::string::npos;
  EXPECT_EQ(marked, run->origin.size());
  // Read back as a config file, it is the same configuration.
  const auto again = loadOdometryConfig(writeConfig("printed.yaml", text).string());
  ASSERT_TRUE(again.isOk()) << again.message();
  EXPECT_EQ(yaml(*again), yaml(run->config));
}

TEST(RunConfig, ChoicesParseByFlagName) {
  EstimatorChoice c;
  for (const std::string& name : estimatorChoiceNames()) {
    const Status bad = setEstimatorChoice(&c, name, "nonsense");
    ASSERT_FALSE(bad.isOk()) << name;
    EXPECT_NE(bad.message().find("'nonsense'"), std::string::npos) << bad.message();
  }
  EXPECT_FALSE(setEstimatorChoice(&c, "window", "3").isOk());
  ASSERT_TRUE(setEstimatorChoice(&c, "mode", "paper").isOk());
  EXPECT_EQ(c.mode, Preset::kPaper);
  ASSERT_TRUE(setEstimatorChoice(&c, "imu-noise", "measured").isOk());
  EXPECT_EQ(c.imu_noise_from_data, true);
  ASSERT_TRUE(setEstimatorChoice(&c, "feature-noise", "configured").isOk());
  EXPECT_EQ(c.feature_noise_from_data, false);
}

}  // namespace
}  // namespace dsvio::pipeline
