// The estimator presets behind `mode` (the YAML key, `--mode`, the ROS node's `~mode`), one place
// for the CLI, the ROS node and the suite. A preset is a handful of keys of the run configuration
// (config/euroc.yaml's names), so `dsvio run --print-config --mode X` shows exactly what it sets:
//   - smsckf: the S-MSCKF baseline: no attitude coupling, S-MSCKF clone removal, static init; it
//     is what the built-in defaults hold;
//   - dsvio: DS-VIO with the settings the ablation found best (docs/ablation.md): keyframe clone
//     removal, no attitude coupling, auto init, IMU noise measured from the data;
//   - paper: DS-VIO as ds-vio.tex writes it, for reproducing the paper's method, with DESIGN.md
//     §4's errata fixed (they are bugs).
// The reasons for each choice are beside its settings in presets.cpp. Where a preset sits among the
// config file and the flags: run_config.hpp.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.hpp"
#include "pipeline/odometry_config.hpp"

namespace dsvio::pipeline {

// One key a preset sets (`key` as in config/euroc.yaml) and how it sets it.
struct PresetSetting {
  std::string key;
  std::function<void(OdometryConfig*)> set;
};

// The keys the preset sets (`mode` is not among them).
const std::vector<PresetSetting>& presetSettings(Preset preset);

// Sets the preset's keys and `mode` in `config`; `keys_set` (optional) gets the keys.
void applyPreset(Preset preset, OdometryConfig* config,
                 std::vector<std::string>* keys_set = nullptr);

// The built-in defaults with the preset applied.
OdometryConfig presetConfig(Preset preset);

// The name of the resulting estimator configuration, whatever it was built from: "smsckf",
// "dsvio", "paper" or "custom" (the run's JSON `mode`).
std::string modeName(const OdometryConfig& config);

std::string toString(estimator::ClonePolicyKind kind);  // "smsckf", "keyframe"
Expected<estimator::ClonePolicyKind> parseClonePolicy(std::string_view name);

}  // namespace dsvio::pipeline
