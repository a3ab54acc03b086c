// Where the tests find the real EuRoC subsets and a scratch folder. Tests needing real data call
// eurocDir(name) and GTEST_SKIP() with its message when it is absent.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace dsvio::test {

// The environment variable `name` if set, else the path CMake compiled in.
inline std::string testPath(const char* name, const char* compiled_in) {
  const char* env = std::getenv(name);
  return env != nullptr ? std::string(env) : std::string(compiled_in);
}

// Unpacked real sequence (e.g. "MH_01_easy_0to10s"), or nullopt when ../shared is absent.
inline std::optional<std::filesystem::path> eurocDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(testPath("DSVIO_EUROC_DIR", DSVIO_TEST_EUROC_DIR)) / name;
  if (!std::filesystem::exists(dir / ".complete")) return std::nullopt;
  return dir;
}

inline std::optional<std::filesystem::path> sharedDataDir() {
  const std::filesystem::path root = testPath("DSVIO_SHARED_DATA_DIR", DSVIO_TEST_SHARED_DATA_DIR);
  if (!std::filesystem::exists(root)) return std::nullopt;
  return root;
}

// A file of ../shared/data/trajectories (e.g. "euroc_MH_01_easy.txt"), or nullopt when absent.
inline std::optional<std::filesystem::path> sharedTrajectory(const std::string& file_name) {
  const auto shared = sharedDataDir();
  if (!shared) return std::nullopt;
  const std::filesystem::path file = *shared / "trajectories" / file_name;
  if (!std::filesystem::exists(file)) return std::nullopt;
  return file;
}

// A fresh, empty folder under <build>/test_scratch, one per test name.
// `base` made unique to the running test: CTest runs each test in its own process, in parallel,
// so a fixture each process builds for itself needs a folder of its own.
inline std::string perTest(const std::string& base) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return info ? base + "_" + info->name() : base;
}

// A folder under the build tree's test_scratch/, created if absent, its files kept.
inline std::filesystem::path scratchFolder(const std::string& test_name) {
  const std::filesystem::path dir =
      std::filesystem::path(testPath("DSVIO_BINARY_DIR", DSVIO_TEST_BINARY_DIR)) / "test_scratch" /
      test_name;
  std::filesystem::create_directories(dir);
  return dir;
}

// The same folder, emptied.
inline std::filesystem::path scratchDir(const std::string& test_name) {
  const std::filesystem::path dir = scratchFolder(test_name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace dsvio::test

#define DSVIO_REQUIRE_EUROC(var, name)                                                        \
  const auto var##_opt = ::dsvio::test::eurocDir(name);                                       \
  if (!var##_opt)                                                                             \
    GTEST_SKIP() << "real EuRoC subset " << name << " not available (../shared/data absent)"; \
  const std::filesystem::path var = *var##_opt
