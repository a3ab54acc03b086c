// Internal helpers of the YAML calibration readers: loading a file (tolerating OpenCV's
// "%YAML:1.0" first line, which yaml-cpp rejects) and typed look-ups whose failures are one-line
// errors naming the file, the key and, where yaml-cpp knows it, the line.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "camera/camera_model.hpp"
#include "core/status.hpp"

namespace dsvio::io::yaml {

struct Doc {
  std::string where;  // file name for messages
  YAML::Node root;
};

// Reads and parses; a syntax error gives "FILE:LINE: YAML syntax error: ...".
Expected<Doc> loadFile(const std::filesystem::path& path);
// Same, from text (for the loaders' tests and in-memory use); `where` names the source.
Expected<Doc> loadText(std::string text, const std::string& where);

// `key_path` is the dotted name used in messages ("cam1.T_cn_cnm1").
bool has(const YAML::Node& map, const std::string& key);
Expected<YAML::Node> child(const Doc& doc, const YAML::Node& map, const std::string& key,
                           const std::string& key_path);
Expected<double> getDouble(const Doc& doc, const YAML::Node& map, const std::string& key,
                           const std::string& key_path);
Expected<std::string> getString(const Doc& doc, const YAML::Node& map, const std::string& key,
                                const std::string& key_path);
// A sequence of exactly `n` finite numbers (n == 0: any length).
Expected<std::vector<double>> getDoubles(const Doc& doc, const YAML::Node& map,
                                         const std::string& key, const std::string& key_path,
                                         std::size_t n);
// A 4x4 matrix as {rows: 4, cols: 4, data: [16]} (EuRoC/OpenCV), a list of 4 rows (Kalibr), or
// a flat row-major list of 16 numbers.
Expected<Eigen::Matrix4d> getMatrix4(const Doc& doc, const YAML::Node& map, const std::string& key,
                                     const std::string& key_path);

// Camera intrinsics shared by both formats: `resolution` [w, h], `camera_model` (pinhole, omni,
// ds or eucm; absent means pinhole), `intrinsics` of the model's length (pinhole: fu fv cu cv;
// omni: xi fu fv cu cv; ds: xi alpha fu fv cu cv; eucm: alpha beta fu fv cu cv),
// `distortion_model` (radtan, equidistant, fov, none) and its coefficients under `coeffs_key`.
// `prefix` is prepended to key names in messages ("cam0." or "").
Expected<CameraIntrinsics> getIntrinsics(const Doc& doc, const YAML::Node& map,
                                         const std::string& prefix, const std::string& coeffs_key);

}  // namespace dsvio::io::yaml
