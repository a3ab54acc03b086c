#include "io/config_schema.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <sstream>

#include "io/csv.hpp"
#include "io/yaml_util.hpp"

namespace dsvio::io {
namespace {

long lineOf(const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

std::vector<std::string> splitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::string::size_type start = 0;
  for (;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// The known key or section closest to `key`, when it is close enough to be a typo.
std::string suggestion(const ConfigSchema& schema, const std::string& key) {
  std::set<std::string> candidates;
  for (const auto& e : schema.entries()) {
    candidates.insert(e.key);
    for (auto dot = e.key.find('.'); dot != std::string::npos; dot = e.key.find('.', dot + 1)) {
      candidates.insert(e.key.substr(0, dot));
    }
  }
  std::string best;
  size_t best_d = std::max<size_t>(2, key.size() / 4) + 1;
  for (const auto& c : candidates) {
    const size_t d = editDistance(key, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

std::string formatDouble(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it visibly a real number
  return s;
}

std::string quoteIfNeeded(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_of(":#{}[],&*!|>'\"%@`\n ") == std::string::npos;
  if (plain) return s;
  std::string out = "\"";
  for (char c : s) out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

struct ValueText {
  std::string operator()(double* v) const { return formatDouble(*v); }
  std::string operator()(int* v) const { return std::to_string(*v); }
  std::string operator()(std::uint64_t* v) const { return std::to_string(*v); }
  std::string operator()(bool* v) const { return *v ? "true" : "false"; }
  std::string operator()(std::string* v) const { return quoteIfNeeded(*v); }
  std::string operator()(std::vector<double>* v) const {
    std::string s = "[";
    for (size_t i = 0; i < v->size(); ++i) s += (i ? ", " : "") + formatDouble((*v)[i]);
    return s + "]";
  }
  std::string operator()(std::optional<double>* v) const {
    return v->has_value() ? formatDouble(**v) : "null";
  }
  std::string operator()(const ConfigSchema::Choice& c) const {
    const int i = c.get();
    return i >= 0 && i < static_cast<int>(c.names.size()) ? c.names[static_cast<size_t>(i)] : "?";
  }
};

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// Sets one schema variable from a YAML node.
class Setter {
 public:
  Setter(const std::string& where, const std::string& key, const YAML::Node& node)
      : where_(where), key_(key), node_(node) {}

  Status operator()(double* v) const { return number(v); }
  Status operator()(std::optional<double>* v) const {
    if (node_.IsNull()) {
      v->reset();
      return Status::ok();
    }
    double x = 0;
    DSVIO_RETURN_IF_ERROR(number(&x));
    *v = x;
    return Status::ok();
  }
  Status operator()(int* v) const {
    long long x = 0;
    if (!node_.IsScalar() || !parseInt64(node_.Scalar(), &x) || x < INT32_MIN || x > INT32_MAX) {
      return bad("an integer");
    }
    *v = static_cast<int>(x);
    return Status::ok();
  }
  Status operator()(std::uint64_t* v) const {
    long long x = 0;
    if (!node_.IsScalar() || !parseInt64(node_.Scalar(), &x) || x < 0) {
      return bad("a non-negative integer");
    }
    *v = static_cast<std::uint64_t>(x);
    return Status::ok();
  }
  Status operator()(bool* v) const {
    const std::string s = node_.IsScalar() ? node_.Scalar() : std::string();
    if (s == "true" || s == "True" || s == "yes") {
      *v = true;
    } else if (s == "false" || s == "False" || s == "no") {
      *v = false;
    } else {
      return bad("true or false");
    }
    return Status::ok();
  }
  Status operator()(std::string* v) const {
    if (!node_.IsScalar()) return bad("a string");
    *v = node_.Scalar();
    return Status::ok();
  }
  Status operator()(std::vector<double>* v) const {
    if (!node_.IsSequence()) return bad("a list of numbers");
    std::vector<double> out;
    for (const YAML::Node& item : node_) {
      double x = 0;
      if (!item.IsScalar() || !parseDouble(item.Scalar(), &x) || !std::isfinite(x)) {
        return bad("a list of finite numbers");
      }
      out.push_back(x);
    }
    *v = std::move(out);
    return Status::ok();
  }
  Status operator()(const ConfigSchema::Choice& c) const {
    const std::string s = node_.IsScalar() ? node_.Scalar() : std::string();
    const auto it = std::find(c.names.begin(), c.names.end(), s);
    if (it == c.names.end()) return bad("one of: " + joinNames(c.names));
    c.set(static_cast<int>(it - c.names.begin()));
    return Status::ok();
  }

 private:
  Status number(double* v) const {
    double x = 0;
    if (!node_.IsScalar() || !parseDouble(node_.Scalar(), &x) || !std::isfinite(x)) {
      return bad("a finite number");
    }
    *v = x;
    return Status::ok();
  }
  Status bad(const std::string& what) const {
    const std::string got = node_.IsScalar() ? " (got '" + node_.Scalar() + "')" : "";
    return makeError(where_, "'" + key_ + "' must be " + what + got, lineOf(node_));
  }

  const std::string& where_;
  const std::string& key_;
  const YAML::Node& node_;
};

Status checkSchema(const ConfigSchema& schema) {
  std::set<std::string> keys, closed_sections;
  std::vector<std::string> open;  // section path of the previous entry
  for (const auto& e : schema.entries()) {
    if (e.key.empty() || !keys.insert(e.key).second || schema.hasSection(e.key)) {
      return makeError("config schema", "key '" + e.key + "' is empty, repeated or a section");
    }
    std::vector<std::string> parts = splitKey(e.key);
    parts.pop_back();
    size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common]) {
      ++common;
    }
    std::string path;
    for (size_t i = 0; i < open.size(); ++i) {
      path += (i ? "." : "") + open[i];
      if (i >= common) closed_sections.insert(path);
    }
    path.clear();
    for (size_t i = 0; i < parts.size(); ++i) {
      path += (i ? "." : "") + parts[i];
      if (i >= common && closed_sections.count(path) != 0) {
        return makeError("config schema", "section '" + path + "' is registered in two places");
      }
    }
    open = parts;
  }
  return Status::ok();
}

Status applyMap(const yaml::Doc& doc, const YAML::Node& map, const std::string& prefix,
                const ConfigSchema& schema, std::vector<std::string>* keys_set) {
  std::set<std::string> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string name = it->first.IsScalar() ? it->first.Scalar() : std::string();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    const long line = lineOf(it->first);
    if (!seen.insert(name).second) {
      return makeError(doc.where, "duplicate key '" + key + "'", line);
    }
    if (const ConfigSchema::Entry* e = schema.find(key)) {
      DSVIO_RETURN_IF_ERROR(std::visit(Setter(doc.where, key, it->second), e->target));
      if (keys_set) keys_set->push_back(key);
    } else if (schema.hasSection(key)) {
      if (it->second.IsNull()) continue;  // an empty section
      if (!it->second.IsMap()) {
        return makeError(doc.where, "'" + key + "' must be a section of keys", line);
      }
      DSVIO_RETURN_IF_ERROR(applyMap(doc, it->second, key, schema, keys_set));
    } else {
      return makeError(doc.where, "unknown key '" + key + "'" + suggestion(schema, key), line);
    }
  }
  return Status::ok();
}

Status apply(const yaml::Doc& doc, const ConfigSchema& schema, std::vector<std::string>* keys_set) {
  DSVIO_RETURN_IF_ERROR(checkSchema(schema));
  if (!doc.root || doc.root.IsNull()) return Status::ok();  // empty file: all defaults
  if (!doc.root.IsMap()) {
    return makeError(doc.where, "the configuration must be a map of sections", lineOf(doc.root));
  }
  return applyMap(doc, doc.root, "", schema, keys_set);
}

}  // namespace

void ConfigSchema::add(std::string key, Target target, std::string comment) {
  entries_.push_back({std::move(key), std::move(target), std::move(comment)});
}

const ConfigSchema::Entry* ConfigSchema::find(const std::string& key) const {
  for (const auto& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

bool ConfigSchema::hasSection(const std::string& section) const {
  const std::string p = section + ".";
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const Entry& e) { return e.key.compare(0, p.size(), p) == 0; });
}

std::string ConfigSchema::toYaml(
    const std::function<std::string(const std::string& key)>& note) const {
  std::ostringstream out;
  std::vector<std::string> open;
  for (const auto& e : entries_) {
    std::vector<std::string> parts = splitKey(e.key);
    const std::string leaf = parts.back();
    parts.pop_back();
    size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common]) {
      ++common;
    }
    for (size_t i = common; i < parts.size(); ++i) {
      out << std::string(2 * i, ' ') << parts[i] << ":\n";
    }
    open = parts;
    out << std::string(2 * parts.size(), ' ') << leaf << ": " << std::visit(ValueText{}, e.target);
    if (!e.comment.empty()) out << "  # " << e.comment;
    const std::string extra = note ? note(e.key) : std::string();
    if (!extra.empty()) out << "  # " << extra;
    out << "\n";
  }
  return out.str();
}

Status readConfigFile(const std::filesystem::path& path, const ConfigSchema& schema,
                      std::vector<std::string>* keys_set) {
  auto doc = yaml::loadFile(path);
  if (!doc) return doc.error();
  return apply(*doc, schema, keys_set);
}

Status readConfigText(const std::string& text, const std::string& where, const ConfigSchema& schema,
                      std::vector<std::string>* keys_set) {
  auto doc = yaml::loadText(text, where);
  if (!doc) return doc.error();
  return apply(*doc, schema, keys_set);
}

}  // namespace dsvio::io
