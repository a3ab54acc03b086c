// Reading the estimator/pipeline configuration YAML (config/euroc.yaml and files like it).
//
// io sits above the layers whose settings the file holds (frontend, estimator, pipeline), so it
// does not know their structs. The owner of the settings describes them once as a ConfigSchema:
// dotted keys ("estimator.window") bound to its variables. readConfigFile then
//   - sets every key the file holds, leaving missing keys at the variables' current values (the
//     defaults);
//   - refuses a key the schema does not know ("FILE:LINE: unknown key 'estimator.windw' (did you
//     mean 'estimator.window'?)"), so that a typo never passes silently, and a value of the wrong
//     type or outside a choice list, naming file, line and key.
// The same schema writes the current values back as YAML (toYaml), which makes the defaults
// printable and lets a test compare a file against them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/status.hpp"

namespace dsvio::io {

class ConfigSchema {
 public:
  // An enumeration shown as names: get() gives the index of the current value in `names`.
  struct Choice {
    std::vector<std::string> names;
    std::function<int()> get;
    std::function<void(int)> set;
  };
  // optional<double>: `null` or absent leaves it unset (e.g. "take it from the calibration").
  using Target = std::variant<double*, int*, std::uint64_t*, bool*, std::string*,
                              std::vector<double>*, std::optional<double>*, Choice>;
  struct Entry {
    std::string key;  // dotted path
    Target target;
    std::string comment;  // written by toYaml after the value
  };

  // Keys are unique; registering one twice, or a key that is a prefix section of another
  // ("a" and "a.b"), is a programming error reported by readConfig*.
  void add(std::string key, Target target, std::string comment = {});
  const std::vector<Entry>& entries() const { return entries_; }
  const Entry* find(const std::string& key) const;
  // True when some key starts with "<section>.".
  bool hasSection(const std::string& section) const;

  // The current values as nested YAML, in registration order. `note` (optional) gives a
  // trailing comment per key ("" for none), written after the entry's own comment.
  std::string toYaml(const std::function<std::string(const std::string& key)>& note = {}) const;

 private:
  std::vector<Entry> entries_;
};

// Applies a YAML file (or text; `where` names it in messages) to the schema's variables. On error
// some variables may already be set: callers read into a copy and keep it only on success.
// `keys_set` (optional) gets the keys the file holds, in file order (where a value came from).
Status readConfigFile(const std::filesystem::path& path, const ConfigSchema& schema,
                      std::vector<std::string>* keys_set = nullptr);
Status readConfigText(const std::string& text, const std::string& where, const ConfigSchema& schema,
                      std::vector<std::string>* keys_set = nullptr);

}  // namespace dsvio::io
