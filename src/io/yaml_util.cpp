#include "io/yaml_util.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "io/csv.hpp"

namespace dsvio::io::yaml {
namespace {

long lineOf(const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

// A finite number from a scalar node (parsed locale-independently from its text).
bool scalarToDouble(const YAML::Node& node, double* value) {
  if (!node.IsScalar()) return false;
  return parseDouble(node.Scalar(), value) && std::isfinite(*value);
}

Expected<std::vector<double>> toDoubles(const Doc& doc, const YAML::Node& seq,
                                        const std::string& key_path, std::size_t n) {
  if (!seq.IsSequence()) {
    return makeError(doc.where, "'" + key_path + "' must be a list of numbers", lineOf(seq));
  }
  std::vector<double> out;
  for (const YAML::Node& item : seq) {
    double v = 0;
    if (!scalarToDouble(item, &v)) {
      return makeError(doc.where, "'" + key_path + "' holds a value that is not a finite number",
                       lineOf(item));
    }
    out.push_back(v);
  }
  if (n > 0 && out.size() != n) {
    return makeError(doc.where,
                     "'" + key_path + "' must have " + std::to_string(n) + " values, has " +
                         std::to_string(out.size()),
                     lineOf(seq));
  }
  return out;
}

}  // namespace

Expected<Doc> loadText(std::string text, const std::string& where) {
  // OpenCV's FileStorage writes "%YAML:1.0", which is not a YAML directive; blank the first line
  // (keeping line numbers) whatever %YAML form it has.
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  if (text.compare(0, 5, "%YAML") == 0) {
    const size_t eol = text.find('\n');
    text.erase(0, eol == std::string::npos ? text.size() : eol);
  }
  try {
    return Doc{where, YAML::Load(text)};
  } catch (const YAML::Exception& e) {
    return makeError(where, "YAML syntax error: " + e.msg, e.mark.is_null() ? 0 : e.mark.line + 1);
  }
}

Expected<Doc> loadFile(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return makeError(path.string(), "cannot open file");
  std::stringstream buffer;
  buffer << file.rdbuf();
  return loadText(buffer.str(), path.string());
}

bool has(const YAML::Node& map, const std::string& key) {
  return map.IsMap() && map[key].IsDefined() && !map[key].IsNull();
}

Expected<YAML::Node> child(const Doc& doc, const YAML::Node& map, const std::string& key,
                           const std::string& key_path) {
  if (!has(map, key)) return makeError(doc.where, "missing key '" + key_path + "'");
  return map[key];
}

Expected<double> getDouble(const Doc& doc, const YAML::Node& map, const std::string& key,
                           const std::string& key_path) {
  auto node = child(doc, map, key, key_path);
  if (!node) return node.error();
  double v = 0;
  if (!scalarToDouble(*node, &v)) {
    return makeError(doc.where, "'" + key_path + "' is not a finite number", lineOf(*node));
  }
  return v;
}

Expected<std::string> getString(const Doc& doc, const YAML::Node& map, const std::string& key,
                                const std::string& key_path) {
  auto node = child(doc, map, key, key_path);
  if (!node) return node.error();
  if (!node->IsScalar()) {
    return makeError(doc.where, "'" + key_path + "' must be a text value", lineOf(*node));
  }
  return node->Scalar();
}

Expected<std::vector<double>> getDoubles(const Doc& doc, const YAML::Node& map,
                                         const std::string& key, const std::string& key_path,
                                         std::size_t n) {
  auto node = child(doc, map, key, key_path);
  if (!node) return node.error();
  return toDoubles(doc, *node, key_path, n);
}

Expected<Eigen::Matrix4d> getMatrix4(const Doc& doc, const YAML::Node& map, const std::string& key,
                                     const std::string& key_path) {
  auto node = child(doc, map, key, key_path);
  if (!node) return node.error();
  std::vector<double> values;
  if (node->IsMap()) {  // {rows, cols, data}
    auto rows = getDouble(doc, *node, "rows", key_path + ".rows");
    if (!rows) return rows.error();
    auto cols = getDouble(doc, *node, "cols", key_path + ".cols");
    if (!cols) return cols.error();
    if (*rows != 4 || *cols != 4) {
      return makeError(doc.where, "'" + key_path + "' must be 4x4", lineOf(*node));
    }
    auto data = getDoubles(doc, *node, "data", key_path + ".data", 16);
    if (!data) return data.error();
    values = *data;
  } else if (node->IsSequence() && node->size() == 4 && (*node)[0].IsSequence()) {
    for (const YAML::Node& row : *node) {
      auto r = toDoubles(doc, row, key_path, 4);
      if (!r) return r.error();
      values.insert(values.end(), r->begin(), r->end());
    }
  } else {
    auto flat = toDoubles(doc, *node, key_path, 16);
    if (!flat) return flat.error();
    values = *flat;
  }
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T(r, c) = values[static_cast<size_t>(4 * r + c)];
  }
  if (T.row(3).transpose() != Eigen::Vector4d(0, 0, 0, 1)) {
    return makeError(doc.where, "'" + key_path + "' last row must be [0, 0, 0, 1]", lineOf(*node));
  }
  return T;
}

Expected<CameraIntrinsics> getIntrinsics(const Doc& doc, const YAML::Node& map,
                                         const std::string& prefix, const std::string& coeffs_key) {
  CameraIntrinsics K;
  if (has(map, "camera_model")) {
    auto model = getString(doc, map, "camera_model", prefix + "camera_model");
    if (!model) return model.error();
    const auto projection = parseProjectionModel(*model);
    if (!projection) {
      return makeError(doc.where,
                       "unsupported camera_model '" + *model + "' (pinhole, omni, ds or eucm)",
                       lineOf(map["camera_model"]));
    }
    K.projection = *projection;
  }
  auto resolution = getDoubles(doc, map, "resolution", prefix + "resolution", 2);
  if (!resolution) return resolution.error();
  for (double v : *resolution) {
    if (v != std::floor(v) || v <= 0 || v > 1e5) {
      return makeError(doc.where, "'" + prefix + "resolution' must be two positive integers",
                       lineOf(map["resolution"]));
    }
  }
  K.width = static_cast<int>((*resolution)[0]);
  K.height = static_cast<int>((*resolution)[1]);
  auto f = getDoubles(doc, map, "intrinsics", prefix + "intrinsics", 0);
  if (!f) return f.error();
  const int n_intrinsics = intrinsicsCount(K.projection);
  if (static_cast<int>(f->size()) != n_intrinsics) {
    static const char* const kLayout[] = {"fx fy cx cy", "xi fx fy cx cy", "xi alpha fx fy cx cy",
                                          "alpha beta fx fy cx cy"};
    return makeError(doc.where,
                     "'" + prefix + "intrinsics' must have " + std::to_string(n_intrinsics) +
                         " values for camera_model " + toString(K.projection) + " (" +
                         kLayout[static_cast<int>(K.projection)] + "), has " +
                         std::to_string(f->size()),
                     lineOf(map["intrinsics"]));
  }
  setKalibrIntrinsics(K, f->data());

  auto model_name = getString(doc, map, "distortion_model", prefix + "distortion_model");
  if (!model_name) return model_name.error();
  const auto model = parseDistortionModel(*model_name);
  if (!model) {
    return makeError(doc.where,
                     "unsupported distortion_model '" + *model_name +
                         "' (radtan/radial-tangential, equidistant, fov or none)",
                     lineOf(map["distortion_model"]));
  }
  K.distortion = *model;
  if (K.distortion != DistortionModel::kNone || has(map, coeffs_key)) {
    auto d = getDoubles(doc, map, coeffs_key, prefix + coeffs_key, 0);
    if (!d) return d.error();
    const int n_coeffs = distortionCoeffCount(K.distortion);
    // "none" with an empty list or 4 zeros (EuRoC's sensor.yaml files carry 4 numbers).
    const bool none_ok =
        K.distortion == DistortionModel::kNone &&
        (d->empty() || (d->size() == 4 && *std::max_element(d->begin(), d->end()) == 0.0 &&
                        *std::min_element(d->begin(), d->end()) == 0.0));
    if (static_cast<int>(d->size()) != n_coeffs && !none_ok) {
      return makeError(doc.where,
                       "'" + prefix + coeffs_key + "' must have " + std::to_string(n_coeffs) +
                           " values for distortion_model " + toString(K.distortion) + ", has " +
                           std::to_string(d->size()),
                       lineOf(map[coeffs_key]));
    }
    for (size_t i = 0; i < d->size() && i < K.coeffs.size(); ++i) K.coeffs[i] = (*d)[i];
  }
  DSVIO_RETURN_IF_ERROR(validate(K, doc.where));
  return K;
}

}  // namespace dsvio::io::yaml
