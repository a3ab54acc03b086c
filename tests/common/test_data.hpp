// Where the tests find the real EuRoC subsets and a scratch folder. Tests needing real data call
// eurocDir(name) and GTEST_SKIP() with its message when it is absent.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace dsvio::test {

// Unpacked real sequence (e.g. "MH_01_easy_0to10s"), or nullopt when ../shared is absent.
inline std::optional<std::filesystem::path> eurocDir(const std::string& name) {
  const char* root = std::getenv("DSVIO_EUROC_DIR");
  if (root == nullptr) return std::nullopt;
  const std::filesystem::path dir = std::filesystem::path(root) / name;
  if (!std::filesystem::exists(dir / ".complete")) return std::nullopt;
  return dir;
}

inline std::optional<std::filesystem::path> sharedDataDir() {
  const char* root = std::getenv("DSVIO_SHARED_DATA_DIR");
  if (root == nullptr || !std::filesystem::exists(root)) return std::nullopt;
  return std::filesystem::path(root);
}

// A fresh, empty folder under DSVIO_BINARY_DIR/test_scratch (or the temp dir), one per test name.
inline std::filesystem::path scratchDir(const std::string& test_name) {
  const char* bin = std::getenv("DSVIO_BINARY_DIR");
  const std::filesystem::path base = bin ? std::filesystem::path(bin) / "test_scratch"
                                         : std::filesystem::temp_directory_path() / "dsvio_test";
  const std::filesystem::path dir = base / test_name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace dsvio::test

#define DSVIO_REQUIRE_EUROC(var, name)                                                     \
  const auto var##_opt = ::dsvio::test::eurocDir(name);                                     \
  if (!var##_opt) GTEST_SKIP() << "real EuRoC subset " << name << " not available (../shared/data absent)"; \
  const std::filesystem::path var = *var##_opt
