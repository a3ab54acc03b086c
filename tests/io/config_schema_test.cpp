// io::ConfigSchema / readConfig*: keys set, missing keys keep defaults, unknown keys and wrong
// types refused with file, line and key, and toYaml reads back to the same values.
#include "io/config_schema.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "common/test_data.hpp"

namespace dsvio::io {
namespace {

enum class Colour { kRed, kGreen };

struct Settings {
  double rate = 1.5;
  int window = 20;
  bool gating = true;
  std::string name = "abc";
  std::vector<double> depths = {5.0, 1.5};
  std::optional<double> override_sigma;
  Colour colour = Colour::kRed;
  double nested_depth = 0.1;
  std::uint64_t seed = 42;
};

ConfigSchema schemaFor(Settings* s) {
  ConfigSchema schema;
  schema.add("estimator.rate", &s->rate, "Hz");
  schema.add("estimator.window", &s->window);
  schema.add("estimator.gating", &s->gating);
  schema.add("estimator.triangulation.min_depth_m", &s->nested_depth);
  schema.add("tracker.name", &s->name);
  schema.add("tracker.depths", &s->depths);
  schema.add("tracker.colour",
             ConfigSchema::Choice{{"red", "green"},
                                  [s] { return static_cast<int>(s->colour); },
                                  [s](int i) { s->colour = static_cast<Colour>(i); }});
  schema.add("imu.sigma", &s->override_sigma);
  schema.add("imu.seed", &s->seed);
  return schema;
}

// Which keys a file set (where a value came from), and a note per key in the YAML.
TEST(ConfigSchema, ReportsTheKeysSetAndWritesNotes) {
  Settings s;
  std::vector<std::string> keys;
  ASSERT_TRUE(readConfigText("imu:\n  seed: 3\nestimator:\n  window: 11\n  triangulation: {}\n",
                             "t.yaml", schemaFor(&s), &keys)
                  .isOk());
  EXPECT_EQ(keys, (std::vector<std::string>{"imu.seed", "estimator.window"}));
  const std::string yaml = schemaFor(&s).toYaml(
      [](const std::string& key) { return key == "estimator.rate" ? "from: x" : ""; });
  EXPECT_NE(yaml.find("  rate: 1.5  # Hz  # from: x\n  window: 11\n"), std::string::npos) << yaml;
}

TEST(ConfigSchema, SetsPresentKeysAndKeepsDefaultsForMissingOnes) {
  Settings s;
  const auto status = readConfigText(
      "estimator:\n  window: 11\n  triangulation:\n    min_depth_m: 0.25\n"
      "tracker:\n  colour: green\n  depths: [1, 2, 3]\nimu:\n  sigma: 0.5\n",
      "t.yaml", schemaFor(&s));
  ASSERT_TRUE(status.isOk()) << status.message();
  EXPECT_EQ(s.window, 11);
  EXPECT_EQ(s.nested_depth, 0.25);
  EXPECT_EQ(s.colour, Colour::kGreen);
  EXPECT_EQ(s.depths, (std::vector<double>{1, 2, 3}));
  ASSERT_TRUE(s.override_sigma.has_value());
  EXPECT_EQ(*s.override_sigma, 0.5);
  // Untouched keys keep their defaults.
  const Settings d;
  EXPECT_EQ(s.rate, d.rate);
  EXPECT_EQ(s.gating, d.gating);
  EXPECT_EQ(s.name, d.name);
}

TEST(ConfigSchema, EmptyFileAndNullOptionalKeepDefaults) {
  Settings s;
  s.override_sigma = 3.0;
  ASSERT_TRUE(readConfigText("", "empty.yaml", schemaFor(&s)).isOk());
  EXPECT_EQ(*s.override_sigma, 3.0);
  ASSERT_TRUE(readConfigText("imu:\n  sigma: null\n", "n.yaml", schemaFor(&s)).isOk());
  EXPECT_FALSE(s.override_sigma.has_value());
}

TEST(ConfigSchema, UnknownKeyIsNamedWithLineAndSuggestion) {
  Settings s;
  const auto status =
      readConfigText("estimator:\n  window: 3\n  windw: 4\n", "cfg.yaml", schemaFor(&s));
  ASSERT_FALSE(status.isOk());
  EXPECT_EQ(status.message(),
            "cfg.yaml:3: unknown key 'estimator.windw' (did you mean 'estimator.window'?)");
  const auto section = readConfigText("trackr:\n  name: x\n", "cfg.yaml", schemaFor(&s));
  ASSERT_FALSE(section.isOk());
  EXPECT_NE(section.message().find("cfg.yaml:1: unknown key 'trackr' (did you mean 'tracker'?)"),
            std::string::npos)
      << section.message();
  const auto far = readConfigText("zzzzzzzzzz: 1\n", "cfg.yaml", schemaFor(&s));
  ASSERT_FALSE(far.isOk());
  EXPECT_EQ(far.message(), "cfg.yaml:1: unknown key 'zzzzzzzzzz'");
}

TEST(ConfigSchema, WrongTypesDuplicatesAndBadChoicesAreRefused) {
  Settings s;
  auto expectError = [&](const std::string& text, const std::string& part) {
    const auto status = readConfigText(text, "c.yaml", schemaFor(&s));
    ASSERT_FALSE(status.isOk()) << text;
    EXPECT_NE(status.message().find(part), std::string::npos) << status.message();
  };
  expectError("estimator:\n  window: 2.5\n", "c.yaml:2: 'estimator.window' must be an integer");
  expectError("estimator:\n  rate: fast\n",
              "'estimator.rate' must be a finite number (got 'fast')");
  expectError("estimator:\n  rate: .nan\n", "must be a finite number");
  expectError("estimator:\n  gating: 1\n", "'estimator.gating' must be true or false");
  expectError("tracker:\n  colour: blue\n", "'tracker.colour' must be one of: red, green");
  expectError("imu:\n  seed: -1\n", "'imu.seed' must be a non-negative integer");
  expectError("tracker:\n  depths: 3\n", "'tracker.depths' must be a list of numbers");
  expectError("estimator: 3\n", "'estimator' must be a section of keys");
  expectError("estimator:\n  window: 3\n  window: 4\n",
              "c.yaml:3: duplicate key 'estimator.window'");
  expectError("[1, 2]\n", "must be a map of sections");
  expectError("estimator:\n  window: [3\n", "c.yaml");
}

TEST(ConfigSchema, ToYamlReadsBackToTheSameValues) {
  Settings a;
  a.rate = 0.1;  // not exactly representable: the text must round-trip
  a.window = 7;
  a.gating = false;
  a.name = "with space: and colon";
  a.depths = {1.0 / 3.0};
  a.override_sigma = 2.0;
  a.colour = Colour::kGreen;
  a.seed = 1234567890123ULL;
  const std::string yaml = schemaFor(&a).toYaml();
  EXPECT_NE(yaml.find("estimator:\n  rate: 0.1  # Hz\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("  triangulation:\n    min_depth_m: 0.1\n"), std::string::npos) << yaml;
  Settings b;
  ASSERT_TRUE(readConfigText(yaml, "dump.yaml", schemaFor(&b)).isOk()) << yaml;
  EXPECT_EQ(b.rate, a.rate);
  EXPECT_EQ(b.window, a.window);
  EXPECT_EQ(b.gating, a.gating);
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.depths, a.depths);
  EXPECT_EQ(b.override_sigma, a.override_sigma);
  EXPECT_EQ(b.colour, a.colour);
  EXPECT_EQ(b.seed, a.seed);
  Settings unset;
  EXPECT_NE(schemaFor(&unset).toYaml().find("sigma: null"), std::string::npos);
}

TEST(ConfigSchema, FileErrorsAndBadSchemas) {
  Settings s;
  const auto missing = readConfigFile("/nonexistent/cfg.yaml", schemaFor(&s));
  ASSERT_FALSE(missing.isOk());
  EXPECT_NE(missing.message().find("/nonexistent/cfg.yaml"), std::string::npos);
  const auto dir = test::scratchDir("config_schema_file");
  std::ofstream(dir / "c.yaml") << "estimator:\n  window: 9\n";
  ASSERT_TRUE(readConfigFile(dir / "c.yaml", schemaFor(&s)).isOk());
  EXPECT_EQ(s.window, 9);

  double x = 0, y = 0;
  ConfigSchema twice;
  twice.add("a.x", &x);
  twice.add("a.x", &y);
  EXPECT_FALSE(readConfigText("", "t", twice).isOk());
  ConfigSchema split;  // section 'a' opened twice would write invalid YAML
  split.add("a.x", &x);
  split.add("b.y", &y);
  split.add("a.z", &y);
  EXPECT_FALSE(readConfigText("", "t", split).isOk());
  ConfigSchema prefix;
  prefix.add("a", &x);
  prefix.add("a.b", &y);
  EXPECT_FALSE(readConfigText("", "t", prefix).isOk());
}

}  // namespace
}  // namespace dsvio::io
