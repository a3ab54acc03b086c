// The estimator presets behind `--mode` (one place, used by `dsvio run`, `demo` and `ablation`):
//   - smsckf: the S-MSCKF baseline: attitude coupling off, S-MSCKF clone policy, static init;
//   - dsvio: DS-VIO with the settings the ablation found best (README "Ablation"): keyframe clone
//     removal, attitude coupling off, auto init; kDsvioPreset says why;
//   - paper: DS-VIO as ds-vio.tex writes it, for reproducing the paper's method (kPaperPreset,
//     applyPaperParameters), with DESIGN.md §4's errata fixed (they are bugs).
// Precedence, lowest first: built-in defaults (config/euroc.yaml, = smsckf), the --config file,
// the --mode preset, then the explicit --attitude / --clone-policy / --init flags.
#pragma once

#include <optional>
#include <string>

#include "core/status.hpp"
#include "pipeline/run_config.hpp"

namespace dsvio::app {

struct ModePreset {
  pipeline::AttitudeMode attitude;
  estimator::ClonePolicyKind clone_policy;
  pipeline::InitMode init;  // the initialization when --init is not given
  estimator::OnlineCalib online_calib = estimator::OnlineCalib::kNone;
  bool imu_noise_from_data = false;      // propagation noise measured from the IMU stream
  bool feature_noise_from_data = false;  // image noise measured from the tracks
};

inline constexpr ModePreset kSmsckfPreset{
    pipeline::AttitudeMode::kOff, estimator::ClonePolicyKind::kSmsckf, pipeline::InitMode::kStatic,
    estimator::OnlineCalib::kNone};
// Chosen from the ablation (`dsvio ablation`, README "Ablation": 4 trajectories x 3 seeds x 60 s
// rendered, ground-truth init): keyframe clone removal is what pays: mean ATE se3 0.0101 m against
// smsckf's 0.0130 m (-22 %), worse on 1 of 12 sequences (MH_01 seed 1: 0.0079 vs 0.0065 m).
// joint/keyframe scores 0.0104 m (same sequence worse); joint alone gives nothing (0.0133 m) and
// costs stage-2 updates; the paper's cascade makes it worse (0.0255 m; 0.0126 m with keyframes, 5
// of 12 worse) and is overconfident. So the DS-VIO default couples no attitude filter. `auto`
// initialization starts at rest like smsckf and in motion where smsckf cannot start.
// Re-measured on real IMU (issue 15) after the cascade was fixed (windowed measurement, stage 2
// conditioned, write-back time): the real MH_01 clip off / cascade / joint 0.0044 / 0.0044 /
// 0.0044 m; a real-IMU replay of V2_01 (36 s) 0.0504 / 0.0490 / 0.0504 m; with 3 s black-frame
// outages at 6, 16, 26 s off / cascade / joint 0.0684-0.0746 / 0.0684-0.0750 / 0.0683-0.0746 m,
// within 0.5 % of each other (scripts/outage_bench.sh, README "Ablation"): on a flying MAV the
// accelerometer's tilt (~1° from motion) is far worse than the gyro's over 3 s (~0.01°), so stage 1
// cannot pay during an outage and the default stays off.
// Whole real-IMU replays (scripts/real_imu_bench.sh, README "Ablation"): off / cascade / joint
// V2_01 0.0460 / 0.0460 / 0.0460 m, V1_03 0.1183 m for all three, real clip 0.0043 m for all three;
// keyframe / smsckf policy V2_01 0.046 / 0.085 m, V1_03 0.118 / 0.122 m, real clip 0.0043 /
// 0.0039 m: the keyframe policy stays (it pays on slow motion and costs 10 % on the 10 s clip).
// Online calibration (issue 16): off, because on the well-calibrated data it costs accuracy
// somewhere whatever is turned on (`--online-calib time`: V2_01 +43 %, V1_03 +11 % ATE;
// `extrinsics`: real clip +5 %, V2_01 +3 %; `all`: V2_01 +29 %, real clip +5 %; the bar is
// 3 %). On faulted rigs (+8 ms, 0.5°, 5 mm) `all` recovers the ATE (V2_01 1.31x -> 1.17x of the
// un-faulted run, V1_03 5.1x -> 0.65x): turn it on for rigs that are not calibrated like EuRoC.
inline constexpr estimator::OnlineCalib kDsvioOnlineCalib = estimator::OnlineCalib::kNone;
// IMU noise measured from the data (issue 13, estimator/imu_noise_meter.hpp): the real EuRoC IMU
// vibrates at 10-60x its datasheet densities in flight; measured per axis over a 2 s window it
// takes the whole real-IMU replays from 0.0460 to 0.0248 m (V2_01) and 0.1183 to 0.0681 m (V1_03)
// ATE se3, and leaves the real MH_01 clip at 0.0043 m (the IMU there reads its datasheet level).
inline constexpr bool kDsvioImuNoiseFromData = true;
// SLAM landmarks (issue 13 lead b, estimator.slam_features) are not in the preset. Whole real-IMU
// replays and the real clip, ATE se3 / rotation RMSE, 0 vs 25 vs 50 landmarks:
//   V1_03  0.0259 m 0.46° / 0.0236 m 0.60° / 0.0266 m 0.90°
//   V2_01  0.0118 m 0.31° / 0.0112 m 0.30° / 0.0104 m 0.38°
//   MH_01  0.0043 m 0.44° / 0.0041 m 0.40° / 0.0040 m 0.39° (real clip)
// for +40 to +60 % estimator time. With the frontend's id renewal off (tracker.max_track_length 0:
// long-lived landmarks) the replays get worse (V2_01 0.021 / 0.025 / 0.019 m, 0.33 / 0.70 /
// 0.63°). No count improves accuracy everywhere; rotation worsens with more landmark observations.
// Image noise measured from the tracks (estimator/feature_noise_meter.hpp, README "Image noise
// from the data") is not in the preset: it does not pay on real data. Against the configured 1 px,
// ATE se3: real MH_01 clip 0.0043 -> 0.0041 m (own init) but 0.0054 -> 0.0061 m (ground-truth
// init); whole real-IMU replays seed 1 V2_01 0.0118 -> 0.0106, V1_03 0.0259 -> 0.0202 m, but the
// same replays rendered with seed 2 0.0126 -> 0.0135 and 0.0300 -> 0.0306 m; the rendered suite's
// nine EuRoC-trajectory sequences -15 % on average (7 of 9 better), udel_gore +10 % (a smaller σ
// trusts the calibration's disparity bias at 10 m more).
inline constexpr bool kDsvioFeatureNoiseFromData = false;
inline constexpr ModePreset kDsvioPreset{
    pipeline::AttitudeMode::kOff, estimator::ClonePolicyKind::kKeyframe,
    pipeline::InitMode::kAuto,    kDsvioOnlineCalib,
    kDsvioImuNoiseFromData,       kDsvioFeatureNoiseFromData};

// The paper's literal design: the cascade (stage 1 on every IMU sample, its attitude mean handed to
// stage 2, stage 2's orientation, gyro bias and covariance written back after each frame), the
// accelerometer update on every sample with the fixed noise σ_a² I₃ (σ_a: the datasheet density
// at the IMU rate; no motion term), keyframe clone removal with VINS-Mono's two criteria (the
// paper cites them without numbers: 10 px mean parallax at focal 460, uncompensated; fewer than
// 20 tracked features), features used once tracked in 3 images. Errata fixed (DESIGN.md §4):
// Φ_q with h = t_{k+1} - t_k, Φ_b = I, Q₁'s block sizes, our sign of ẑ and H_g, the norm gate
// with its noise inflation, stage 2's F rows, u = X/Z, the χ² gate. What we changed and why:
// README "Estimator modes" (on the real MH_01 clip this preset leaves the track: the
// single-sample update trusts a vibrating IMU at datasheet noise, gravity_window.hpp).
inline constexpr ModePreset kPaperPreset{pipeline::AttitudeMode::kCascade,
                                         estimator::ClonePolicyKind::kKeyframe,
                                         pipeline::InitMode::kAuto};

inline void applyPaperParameters(pipeline::OdometryConfig* config) {
  estimator::GravityUpdateConfig& g = config->attitude.gravity;
  g.window_s = 0.0;
  g.every_n_samples = 1;
  g.motion_sigma_mps2 = 0.0;
  config->attitude.cascade_consistent = false;
  config->msckf.min_track_length = 3;
  config->keyframe_min_parallax_px = 10.0;
  config->msckf.keyframe.compensate_rotation = false;
  config->msckf.keyframe.min_tracked_features = 20;
}

inline Expected<ModePreset> modePreset(const std::string& mode) {
  if (mode == "smsckf") return kSmsckfPreset;
  if (mode == "dsvio") return kDsvioPreset;
  if (mode == "paper") return kPaperPreset;
  return makeError("--mode", "unknown mode '" + mode + "' (smsckf, dsvio, paper)");
}

inline std::string toString(estimator::ClonePolicyKind kind) {
  return kind == estimator::ClonePolicyKind::kKeyframe ? "keyframe" : "smsckf";
}

inline Expected<estimator::ClonePolicyKind> parseClonePolicy(const std::string& name) {
  if (name == "smsckf") return estimator::ClonePolicyKind::kSmsckf;
  if (name == "keyframe") return estimator::ClonePolicyKind::kKeyframe;
  return makeError("--clone-policy", "unknown clone policy '" + name + "' (smsckf, keyframe)");
}

// What the command line chose (unset: not given).
struct EstimatorChoice {
  std::optional<std::string> mode;  // "smsckf" | "dsvio" | "paper" (validated by the CLI)
  std::optional<pipeline::AttitudeMode> attitude;
  std::optional<estimator::ClonePolicyKind> clone_policy;
  std::optional<pipeline::InitMode> init;
  std::optional<estimator::OnlineCalib> online_calib;
  std::optional<bool> imu_noise_from_data;      // --imu-noise measured | datasheet
  std::optional<bool> feature_noise_from_data;  // --feature-noise measured | configured
};

// Applies the preset and the explicit flags over `config` (defaults or --config file) and sets
// config->init.
inline void applyEstimatorChoice(const EstimatorChoice& choice, pipeline::OdometryConfig* config) {
  config->init = pipeline::InitMode::kStatic;
  if (choice.mode) {
    const auto preset = modePreset(*choice.mode);
    if (preset) {
      config->attitude.mode = preset->attitude;
      config->msckf.clone_policy = preset->clone_policy;
      config->init = preset->init;
      config->msckf.calib.mode = preset->online_calib;
      if (preset->imu_noise_from_data) config->msckf.noise_from_data.enabled = true;
      if (preset->feature_noise_from_data) config->msckf.feature_noise_from_data.enabled = true;
    }
    if (*choice.mode == "paper") applyPaperParameters(config);
  }
  if (choice.online_calib) config->msckf.calib.mode = *choice.online_calib;
  if (choice.imu_noise_from_data)
    config->msckf.noise_from_data.enabled = *choice.imu_noise_from_data;
  if (choice.feature_noise_from_data)
    config->msckf.feature_noise_from_data.enabled = *choice.feature_noise_from_data;
  if (choice.attitude) config->attitude.mode = *choice.attitude;
  if (choice.clone_policy) config->msckf.clone_policy = *choice.clone_policy;
  if (choice.init) config->init = *choice.init;
}

// The name of the resulting estimator configuration: "smsckf", "dsvio", "paper" or "custom".
inline std::string modeName(const pipeline::OdometryConfig& config) {
  const auto is = [&](const ModePreset& p) {
    return config.attitude.mode == p.attitude && config.msckf.clone_policy == p.clone_policy &&
           config.msckf.calib.mode == p.online_calib &&
           config.msckf.noise_from_data.enabled == p.imu_noise_from_data &&
           config.msckf.feature_noise_from_data.enabled == p.feature_noise_from_data;
  };
  const estimator::GravityUpdateConfig& g = config.attitude.gravity;
  if (is(kPaperPreset) && g.window_s == 0.0 && !config.attitude.cascade_consistent) return "paper";
  if (is(kSmsckfPreset)) return "smsckf";
  if (is(kDsvioPreset)) return "dsvio";
  return "custom";
}

}  // namespace dsvio::app
