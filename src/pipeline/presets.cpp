#include "pipeline/presets.hpp"

namespace dsvio::pipeline {
namespace {

using estimator::ClonePolicyKind;
using estimator::OnlineCalib;

// The four keys every preset sets: the estimator's structure and how it starts.
std::vector<PresetSetting> structure(AttitudeMode attitude, ClonePolicyKind clone_policy,
                                     InitMode init, OnlineCalib online_calib) {
  return {
      {"attitude.mode", [attitude](OdometryConfig* c) { c->attitude.mode = attitude; }},
      {"estimator.clone_policy",
       [clone_policy](OdometryConfig* c) { c->msckf.clone_policy = clone_policy; }},
      {"estimator.online_calib",
       [online_calib](OdometryConfig* c) { c->msckf.calib.mode = online_calib; }},
      {"init.mode", [init](OdometryConfig* c) { c->init = init; }},
  };
}

std::vector<PresetSetting> smsckfSettings() {
  return structure(AttitudeMode::kOff, ClonePolicyKind::kSmsckf, InitMode::kStatic,
                   OnlineCalib::kNone);
}

// Chosen from the ablation (`dsvio ablation`, docs/ablation.md), with the reasons:
// - Keyframe clone removal is what pays on the rendered suite; it stays on whole real-IMU replays
//   too (it pays on slow motion and costs little on the short real clip).
// - No attitude coupling: the joint coupling alone gives nothing and costs stage-2 updates; the
//   paper's cascade makes the rendered suite worse and is overconfident. On real IMU data the
//   three couplings end within noise of each other, during image outages too: on a flying MAV
//   the accelerometer's tilt (from motion) is far worse than the gyro's drift over seconds, so
//   stage 1 cannot pay when the images fail.
// - Auto initialization starts at rest like smsckf and in motion where smsckf cannot start.
// - Both cameras' linear intrinsics (fx, fy, cx, cy) as filter states: a calibration a fraction
//   of a pixel off is the field's normal case, and at 5-15 m a few tenths of a pixel of disparity
//   become scale; the states pay on real-IMU replays whose written intrinsics are off and on the
//   real clip, and cost little where the calibration is exact (docs/preset_choices.md).
// - cam1 relative to cam0 (the stereo extrinsic) as a state too, with Kalibr-sized priors: what
//   the linear intrinsics cannot absorb of a stereo error is a disparity bias, which the machine
//   hall's far features turn into scale. It pays there; on the Vicon rooms and the real clip it
//   moves the position both ways by little and the real clip's rotation improves
//   (docs/preset_choices.md). The time shift and camera-IMU extrinsics stay off: on the real clip
//   they cost accuracy, and on faulted rigs `time_extrinsics` recovers it, so turn them on for rigs
//   not calibrated like EuRoC.
// - IMU noise measured from the data (estimator/imu_noise_meter.hpp): the real EuRoC IMU vibrates
//   far above its datasheet densities in flight, and propagating with the measured noise improves
//   the whole real-IMU replays markedly; where the IMU reads its datasheet level nothing changes.
// Not in the preset:
// - SLAM landmarks (estimator.slam_features): no count improves accuracy everywhere, rotation
//   worsens with more landmark observations, and they cost estimator time.
// - Image noise measured from the tracks (estimator.feature_noise_from_data): better on some real
//   and rendered sequences, worse on others (a smaller σ trusts the calibration's disparity bias
//   at long range more); it does not pay on real data.
std::vector<PresetSetting> dsvioSettings() {
  std::vector<PresetSetting> s = structure(AttitudeMode::kOff, ClonePolicyKind::kKeyframe,
                                           InitMode::kAuto, OnlineCalib::kIntrinsics);
  s.push_back({"estimator.calib.stereo_extrinsic",
               [](OdometryConfig* c) { c->msckf.calib.stereo_extrinsic = true; }});
  s.push_back(
      {"imu.noise_from_data", [](OdometryConfig* c) { c->msckf.noise_from_data.enabled = true; }});
  return s;
}

// The paper's literal design: the cascade (stage 1 on every IMU sample, its attitude mean handed to
// stage 2, stage 2's orientation, gyro bias and covariance written back after each frame), the
// accelerometer update on every sample with the fixed noise σ_a² I₃ (σ_a: the datasheet density
// at the IMU rate; no motion term), keyframe clone removal with VINS-Mono's two criteria (the
// paper cites them without numbers: 10 px mean parallax at focal 460, uncompensated; fewer than
// 20 tracked features), features used once tracked in 3 images. Errata fixed (DESIGN.md
// §4): Φ_q with h = t_{k+1} - t_k, Φ_b = I, Q₁'s block sizes, our sign of ẑ and H_g, the norm gate
// with its noise inflation, stage 2's F rows, u = X/Z, the χ² gate. What we changed and why:
// docs/paper_method.md (on real data this preset loses track: the single-sample update
// trusts a vibrating IMU at datasheet noise, gravity_window.hpp).
std::vector<PresetSetting> paperSettings() {
  std::vector<PresetSetting> s = structure(AttitudeMode::kCascade, ClonePolicyKind::kKeyframe,
                                           InitMode::kAuto, OnlineCalib::kNone);
  const std::vector<PresetSetting> paper = {
      {"estimator.min_track_length", [](OdometryConfig* c) { c->msckf.min_track_length = 3; }},
      {"estimator.keyframe.min_parallax_px",
       [](OdometryConfig* c) { c->msckf.keyframe.min_parallax_px = 10.0; }},
      {"estimator.keyframe.min_tracked_features",
       [](OdometryConfig* c) { c->msckf.keyframe.min_tracked_features = 20; }},
      {"estimator.keyframe.compensate_rotation",
       [](OdometryConfig* c) { c->msckf.keyframe.compensate_rotation = false; }},
      {"attitude.motion_sigma_mps2",
       [](OdometryConfig* c) { c->attitude.gravity.motion_sigma_mps2 = 0.0; }},
      {"attitude.every_n_samples",
       [](OdometryConfig* c) { c->attitude.gravity.every_n_samples = 1; }},
      {"attitude.window_s", [](OdometryConfig* c) { c->attitude.gravity.window_s = 0.0; }},
      {"attitude.cascade_consistent",
       [](OdometryConfig* c) { c->attitude.cascade_consistent = false; }},
  };
  s.insert(s.end(), paper.begin(), paper.end());
  return s;
}

}  // namespace

const std::vector<PresetSetting>& presetSettings(Preset preset) {
  static const std::vector<PresetSetting> smsckf = smsckfSettings();
  static const std::vector<PresetSetting> dsvio = dsvioSettings();
  static const std::vector<PresetSetting> paper = paperSettings();
  switch (preset) {
    case Preset::kSmsckf:
      return smsckf;
    case Preset::kDsvio:
      return dsvio;
    case Preset::kPaper:
      return paper;
  }
  return smsckf;
}

void applyPreset(Preset preset, OdometryConfig* config, std::vector<std::string>* keys_set) {
  config->mode = preset;
  for (const PresetSetting& s : presetSettings(preset)) {
    s.set(config);
    if (keys_set) keys_set->push_back(s.key);
  }
}

OdometryConfig presetConfig(Preset preset) {
  OdometryConfig config;
  applyPreset(preset, &config);
  return config;
}

std::string modeName(const OdometryConfig& config) {
  // A preset's structure and noise sources, whichever preset or flags set them.
  const auto is = [&](Preset p) {
    const OdometryConfig want = presetConfig(p);
    return config.attitude.mode == want.attitude.mode &&
           config.msckf.clone_policy == want.msckf.clone_policy &&
           config.msckf.calib.mode == want.msckf.calib.mode &&
           config.msckf.noise_from_data.enabled == want.msckf.noise_from_data.enabled &&
           config.msckf.feature_noise_from_data.enabled ==
               want.msckf.feature_noise_from_data.enabled;
  };
  const OdometryConfig paper = presetConfig(Preset::kPaper);
  if (is(Preset::kPaper) && config.attitude.gravity.window_s == paper.attitude.gravity.window_s &&
      config.attitude.cascade_consistent == paper.attitude.cascade_consistent) {
    return "paper";
  }
  if (is(Preset::kSmsckf)) return "smsckf";
  if (is(Preset::kDsvio)) return "dsvio";
  return "custom";
}

std::string toString(estimator::ClonePolicyKind kind) {
  return kind == ClonePolicyKind::kKeyframe ? "keyframe" : "smsckf";
}

Expected<estimator::ClonePolicyKind> parseClonePolicy(std::string_view name) {
  if (name == "smsckf") return ClonePolicyKind::kSmsckf;
  if (name == "keyframe") return ClonePolicyKind::kKeyframe;
  return makeError("--clone-policy",
                   "unknown clone policy '" + std::string(name) + "' (smsckf, keyframe)");
}

}  // namespace dsvio::pipeline
