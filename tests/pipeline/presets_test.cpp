// The presets: each setting changes exactly the key it names, smsckf is the built-in defaults,
// dsvio and paper hold the values their comments give, and modeName recognizes each.
#include "pipeline/presets.hpp"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

namespace dsvio::pipeline {
namespace {

const std::vector<Preset> kPresets = {Preset::kSmsckf, Preset::kDsvio, Preset::kPaper};

// Every key's value as YAML text.
std::map<std::string, std::string> values(OdometryConfig config) {
  std::map<std::string, std::string> out;
  const io::ConfigSchema schema = configSchema(&config);
  for (const auto& e : schema.entries()) {
    io::ConfigSchema one;
    one.add(e.key, e.target);
    out[e.key] = one.toYaml();
  }
  return out;
}

TEST(Presets, EachSettingChangesOnlyTheKeyItNames) {
  OdometryConfig perturbed;  // values unlike the presets' on their keys
  perturbed.attitude.mode = AttitudeMode::kJoint;
  perturbed.msckf.clone_policy = estimator::ClonePolicyKind::kSmsckf;
  perturbed.msckf.calib.mode = estimator::OnlineCalib::kAll;
  perturbed.init = InitMode::kDynamic;
  perturbed.msckf.noise_from_data.enabled = false;
  perturbed.msckf.calib.stereo_extrinsic = false;
  perturbed.msckf.min_track_length = 7;
  perturbed.msckf.keyframe.min_parallax_px = 3.0;
  perturbed.msckf.keyframe.min_tracked_features = 3;
  perturbed.msckf.keyframe.compensate_rotation = true;
  perturbed.attitude.gravity.motion_sigma_mps2 = 0.3;
  perturbed.attitude.gravity.every_n_samples = 5;
  perturbed.attitude.gravity.window_s = 0.3;
  perturbed.attitude.cascade_consistent = true;
  OdometryConfig other = perturbed;  // where `perturbed` holds a preset's value
  other.msckf.clone_policy = estimator::ClonePolicyKind::kKeyframe;
  for (Preset p : kPresets) {
    for (const PresetSetting& s : presetSettings(p)) {
      std::vector<std::string> changed;  // over both starting points
      for (const OdometryConfig& start : {perturbed, other}) {
        const auto before = values(start);
        OdometryConfig c = start;
        s.set(&c);
        for (const auto& [key, value] : values(c)) {
          if (value != before.at(key) && (changed.empty() || changed.back() != key)) {
            changed.push_back(key);
          }
        }
      }
      EXPECT_EQ(changed, std::vector<std::string>{s.key}) << toString(p) << " " << s.key;
    }
  }
}

TEST(Presets, SmsckfIsTheDefaultsAndApplyingSetsTheMode) {
  EXPECT_EQ(values(presetConfig(Preset::kSmsckf)), values(OdometryConfig{}));
  OdometryConfig c;
  std::vector<std::string> keys;
  applyPreset(Preset::kPaper, &c, &keys);
  EXPECT_EQ(c.mode, Preset::kPaper);
  EXPECT_EQ(keys.size(), presetSettings(Preset::kPaper).size());
  EXPECT_EQ(keys.front(), "attitude.mode");
}

TEST(Presets, DsvioAndPaperHoldTheirChoices) {
  const OdometryConfig dsvio = presetConfig(Preset::kDsvio);
  EXPECT_EQ(dsvio.attitude.mode, AttitudeMode::kOff);
  EXPECT_EQ(dsvio.msckf.clone_policy, estimator::ClonePolicyKind::kKeyframe);
  EXPECT_EQ(dsvio.init, InitMode::kAuto);
  EXPECT_EQ(dsvio.msckf.calib.mode, estimator::OnlineCalib::kIntrinsics);
  EXPECT_TRUE(dsvio.msckf.calib.stereo_extrinsic);
  EXPECT_TRUE(dsvio.msckf.noise_from_data.enabled);
  EXPECT_FALSE(dsvio.msckf.feature_noise_from_data.enabled);
  EXPECT_EQ(dsvio.msckf.slam_features, 0);

  const OdometryConfig paper = presetConfig(Preset::kPaper);
  EXPECT_EQ(paper.attitude.mode, AttitudeMode::kCascade);
  EXPECT_EQ(paper.msckf.clone_policy, estimator::ClonePolicyKind::kKeyframe);
  EXPECT_EQ(paper.init, InitMode::kAuto);
  EXPECT_EQ(paper.attitude.gravity.window_s, 0.0);
  EXPECT_EQ(paper.attitude.gravity.every_n_samples, 1);
  EXPECT_EQ(paper.attitude.gravity.motion_sigma_mps2, 0.0);
  EXPECT_FALSE(paper.attitude.cascade_consistent);
  EXPECT_EQ(paper.msckf.min_track_length, 3);
  EXPECT_EQ(paper.msckf.keyframe.min_parallax_px, 10.0);
  EXPECT_FALSE(paper.msckf.keyframe.compensate_rotation);
  EXPECT_EQ(paper.msckf.keyframe.min_tracked_features, 20);
  EXPECT_FALSE(paper.msckf.noise_from_data.enabled);
}

TEST(Presets, ModeNameRecognizesEachPresetAndCallsTheRestCustom) {
  for (Preset p : kPresets) EXPECT_EQ(modeName(presetConfig(p)), toString(p));
  OdometryConfig c = presetConfig(Preset::kDsvio);
  c.attitude.mode = AttitudeMode::kJoint;
  EXPECT_EQ(modeName(c), "custom");
  c = presetConfig(Preset::kPaper);
  c.attitude.cascade_consistent = true;  // the paper's structure, our cascade
  EXPECT_EQ(modeName(c), "custom");
  c = OdometryConfig{};
  c.mode = Preset::kDsvio;  // the name alone does not make the configuration
  EXPECT_EQ(modeName(c), "smsckf");
}

TEST(Presets, NamesParseAndRoundTrip) {
  for (Preset p : kPresets) {
    const auto parsed = parsePreset(toString(p));
    ASSERT_TRUE(parsed.isOk());
    EXPECT_EQ(*parsed, p);
  }
  const auto bad = parsePreset("ekf");
  ASSERT_FALSE(bad.isOk());
  EXPECT_NE(bad.message().find("unknown mode 'ekf' (smsckf, dsvio, paper)"), std::string::npos);
  for (auto k : {estimator::ClonePolicyKind::kSmsckf, estimator::ClonePolicyKind::kKeyframe}) {
    EXPECT_EQ(*parseClonePolicy(toString(k)), k);
  }
  EXPECT_FALSE(parseClonePolicy("lru").isOk());
}

}  // namespace
}  // namespace dsvio::pipeline
