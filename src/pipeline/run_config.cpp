#include "pipeline/run_config.hpp"

#include <algorithm>

#include "core/log.hpp"
#include "io/config_schema.hpp"

namespace dsvio::pipeline {
namespace {

template <typename T>
Status parsedInto(Expected<T> parsed, std::optional<T>* out) {
  if (!parsed) return parsed.error();
  *out = *parsed;
  return Status::ok();
}

Status parsedFlag(std::string_view value, const char* yes, const char* no, const char* flag,
                  std::optional<bool>* out) {
  if (value != yes && value != no) {
    return makeError(flag, "unknown value '" + std::string(value) + "' (" + yes + ", " + no + ")");
  }
  *out = value == yes;
  return Status::ok();
}

void mark(RunConfig* run, const std::vector<std::string>& keys, const std::string& origin) {
  for (const std::string& k : keys) run->origin[k] = origin;
}

// Whether the setting changes `config` (seen through the schema).
bool changes(const PresetSetting& setting, OdometryConfig config) {
  const std::string before = configSchema(&config).toYaml();
  setting.set(&config);
  return configSchema(&config).toYaml() != before;
}

// A file that sets every key its preset changes to something else (a full copy of
// config/euroc.yaml with only `mode` edited) gets nothing from the preset: say so.
void warnIfPresetOverridden(Preset preset, const OdometryConfig& config,
                            const std::filesystem::path& file) {
  bool preset_changes_defaults = false;
  for (const PresetSetting& s : presetSettings(preset)) {
    if (!changes(s, OdometryConfig{})) continue;
    preset_changes_defaults = true;
    if (!changes(s, config)) return;  // the file keeps this one of the preset's values
  }
  if (!preset_changes_defaults) return;
  logger()->warn(
      "{}: the file's keys override all of `mode: {}` (dsvio run --print-config shows "
      "each value's source)",
      file.string(), toString(preset));
}

// Layers 2 and 3 (run_config.hpp); `skip_file_mode`: --mode replaces the file's preset.
Status applyFile(const std::filesystem::path& file, bool skip_file_mode, RunConfig* run) {
  // A first read learns the file's `mode`, whose preset goes under the file's keys.
  OdometryConfig probe;
  std::vector<std::string> keys;
  DSVIO_RETURN_IF_ERROR(io::readConfigFile(file, configSchema(&probe), &keys));
  if (!skip_file_mode && std::find(keys.begin(), keys.end(), "mode") != keys.end()) {
    std::vector<std::string> preset_keys;
    applyPreset(probe.mode, &run->config, &preset_keys);
    mark(run, preset_keys, "file, mode " + toString(probe.mode));
  }
  keys.clear();
  DSVIO_RETURN_IF_ERROR(io::readConfigFile(file, configSchema(&run->config), &keys));
  mark(run, keys, "file");
  if (!skip_file_mode) warnIfPresetOverridden(run->config.mode, run->config, file);
  return checkOdometryConfig(run->config, file.string());
}

// Layer 5.
void applyFlags(const EstimatorChoice& c, RunConfig* run) {
  OdometryConfig& config = run->config;
  if (c.attitude) {
    config.attitude.mode = *c.attitude;
    run->origin["attitude.mode"] = "flag --attitude";
  }
  if (c.clone_policy) {
    config.msckf.clone_policy = *c.clone_policy;
    run->origin["estimator.clone_policy"] = "flag --clone-policy";
  }
  if (c.init) {
    config.init = *c.init;
    run->origin["init.mode"] = "flag --init";
  }
  if (c.online_calib) {
    config.msckf.calib.mode = *c.online_calib;
    run->origin["estimator.online_calib"] = "flag --online-calib";
  }
  if (c.imu_noise_from_data) {
    config.msckf.noise_from_data.enabled = *c.imu_noise_from_data;
    run->origin["imu.noise_from_data"] = "flag --imu-noise";
  }
  if (c.feature_noise_from_data) {
    config.msckf.feature_noise_from_data.enabled = *c.feature_noise_from_data;
    run->origin["estimator.feature_noise_from_data"] = "flag --feature-noise";
  }
}

}  // namespace

const std::vector<std::string>& estimatorChoiceNames() {
  static const std::vector<std::string> names = {
      "mode", "attitude", "clone-policy", "init", "online-calib", "imu-noise", "feature-noise"};
  return names;
}

Status setEstimatorChoice(EstimatorChoice* c, std::string_view name, std::string_view value) {
  if (name == "mode") return parsedInto(parsePreset(value), &c->mode);
  if (name == "attitude") return parsedInto(parseAttitudeMode(value), &c->attitude);
  if (name == "clone-policy") return parsedInto(parseClonePolicy(value), &c->clone_policy);
  if (name == "init") return parsedInto(parseInitMode(value), &c->init);
  if (name == "online-calib") {
    return parsedInto(estimator::parseOnlineCalib(value), &c->online_calib);
  }
  if (name == "imu-noise") {
    return parsedFlag(value, "measured", "datasheet", "--imu-noise", &c->imu_noise_from_data);
  }
  if (name == "feature-noise") {
    return parsedFlag(value, "measured", "configured", "--feature-noise",
                      &c->feature_noise_from_data);
  }
  return makeError(std::string(name), "not an estimator choice");
}

Expected<RunConfig> resolveRunConfig(const std::filesystem::path& file,
                                     const EstimatorChoice& choice) {
  RunConfig run;
  if (!file.empty()) DSVIO_RETURN_IF_ERROR(applyFile(file, choice.mode.has_value(), &run));
  if (choice.mode) {
    std::vector<std::string> keys;
    applyPreset(*choice.mode, &run.config, &keys);
    mark(&run, keys, "mode " + toString(*choice.mode));
    run.origin["mode"] = "flag --mode";
  }
  applyFlags(choice, &run);
  return run;
}

Expected<OdometryConfig> loadOdometryConfig(const std::string& path) {
  auto run = resolveRunConfig(path, {});
  if (!run) return run.error();
  return std::move(run->config);
}

std::string configYamlWithOrigins(const RunConfig& run) {
  OdometryConfig config = run.config;
  return configSchema(&config).toYaml([&run](const std::string& key) {
    const auto it = run.origin.find(key);
    return it == run.origin.end() ? std::string() : "from: " + it->second;
  });
}

}  // namespace dsvio::pipeline
