// The configuration of a run, put together from its sources, and where each value came from.
// Precedence, lowest first:
//   1. the built-in defaults (config/euroc.yaml; they are the smsckf preset);
//   2. the config file's `mode` preset (presets.hpp), then
//   3. the file's other keys: a file reads as "this preset, with these changes";
//   4. the preset named by --mode (the ROS node's ~mode), over the whole file. It replaces the
//      file's `mode`: the file's preset is then not applied, the file's own keys still are;
//   5. the explicit flags (--attitude, --clone-policy, --init, --online-calib, --imu-noise,
//      --feature-noise; the ROS node's parameters of the same names), over everything.
// A missing source is skipped. The CLI (`dsvio run`, `demo`), the ROS node and the suite all build
// their configuration this way.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.hpp"
#include "pipeline/odometry_config.hpp"
#include "pipeline/presets.hpp"

namespace dsvio::pipeline {

// What the command line (or the ROS node's parameters) chose; unset: not given.
struct EstimatorChoice {
  std::optional<Preset> mode;
  std::optional<AttitudeMode> attitude;
  std::optional<estimator::ClonePolicyKind> clone_policy;
  std::optional<InitMode> init;
  std::optional<estimator::OnlineCalib> online_calib;
  std::optional<bool> imu_noise_from_data;      // --imu-noise measured | datasheet
  std::optional<bool> feature_noise_from_data;  // --feature-noise measured | configured
};

// The choices by flag name without dashes: "mode", "attitude", "clone-policy", "init",
// "online-calib", "imu-noise", "feature-noise".
const std::vector<std::string>& estimatorChoiceNames();
// Parses `value` into the choice `name` (errors name the flag and list the values).
Status setEstimatorChoice(EstimatorChoice* choice, std::string_view name, std::string_view value);

struct RunConfig {
  OdometryConfig config;
  // Where each key's value came from ("file", "file, mode dsvio", "mode dsvio", "flag --init");
  // keys at their built-in default are absent.
  std::map<std::string, std::string> origin;
};

// `file` empty: no config file. Errors: the file's (unknown key, bad value, naming file and line).
Expected<RunConfig> resolveRunConfig(const std::filesystem::path& file,
                                     const EstimatorChoice& choice);

// A config file over the defaults (its `mode` preset, then its keys); unknown keys and bad values
// fail naming the key.
Expected<OdometryConfig> loadOdometryConfig(const std::string& path);

// The configuration as YAML in the form of config/euroc.yaml, each value not at its default
// followed by a comment "# from: <origin>" (`dsvio run --print-config`). It reads back as a
// config file giving the same configuration.
std::string configYamlWithOrigins(const RunConfig& run);

}  // namespace dsvio::pipeline
