// The estimator presets behind `--mode` (one place, used by `dsvio run`, `demo` and `ablation`):
//   - smsckf: the S-MSCKF baseline: attitude coupling off, S-MSCKF clone policy, static init;
//   - dsvio: DS-VIO with the settings the ablation found best (README "Ablation"): keyframe clone
//     removal, attitude coupling off, auto init; kDsvioPreset says why.
// Precedence, lowest first: built-in defaults (config/euroc.yaml, = smsckf), the --config file,
// the --mode preset, then the explicit --attitude / --clone-policy / --init flags.
#pragma once

#include <optional>
#include <string>

#include "core/status.hpp"
#include "pipeline/odometry_config.hpp"

namespace dsvio::app {

struct ModePreset {
  pipeline::AttitudeMode attitude;
  estimator::ClonePolicyKind clone_policy;
  pipeline::InitMode init;  // the initialization when --init is not given
  estimator::OnlineCalib online_calib = estimator::OnlineCalib::kNone;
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
// Online calibration (issue 16): see kDsvioOnlineCalib.
inline constexpr estimator::OnlineCalib kDsvioOnlineCalib = estimator::OnlineCalib::kNone;
inline constexpr ModePreset kDsvioPreset{pipeline::AttitudeMode::kOff,
                                         estimator::ClonePolicyKind::kKeyframe,
                                         pipeline::InitMode::kAuto, kDsvioOnlineCalib};

inline Expected<ModePreset> modePreset(const std::string& mode) {
  if (mode == "smsckf") return kSmsckfPreset;
  if (mode == "dsvio") return kDsvioPreset;
  return makeError("--mode", "unknown mode '" + mode + "' (smsckf, dsvio)");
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
  std::optional<std::string> mode;  // "smsckf" | "dsvio" (validated by the CLI)
  std::optional<pipeline::AttitudeMode> attitude;
  std::optional<estimator::ClonePolicyKind> clone_policy;
  std::optional<pipeline::InitMode> init;
  std::optional<estimator::OnlineCalib> online_calib;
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
    }
  }
  if (choice.online_calib) config->msckf.calib.mode = *choice.online_calib;
  if (choice.attitude) config->attitude.mode = *choice.attitude;
  if (choice.clone_policy) config->msckf.clone_policy = *choice.clone_policy;
  if (choice.init) config->init = *choice.init;
}

// The name of the resulting estimator configuration: "smsckf", "dsvio" or "custom".
inline std::string modeName(const pipeline::OdometryConfig& config) {
  const auto is = [&](const ModePreset& p) {
    return config.attitude.mode == p.attitude && config.msckf.clone_policy == p.clone_policy &&
           config.msckf.calib.mode == p.online_calib;
  };
  if (is(kSmsckfPreset)) return "smsckf";
  if (is(kDsvioPreset)) return "dsvio";
  return "custom";
}

}  // namespace dsvio::app
