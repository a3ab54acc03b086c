// Inputs the robustness tests share across test processes: a folder under the build tree that is
// not wiped between tests, a file lock so that the first process makes a shared input and the
// others wait and reuse it, and the small rendered sequence (made with the sim library, so this
// header needs no dsvio binary).
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include "common/test_data.hpp"
#include "sim/simulate.hpp"

namespace dsvio::test {

namespace fs = std::filesystem;

// <build>/test_scratch/robustness_shared: not wiped between tests (unlike scratchDir).
inline fs::path robustnessSharedDir() {
  const fs::path dir = fs::path(testPath("DSVIO_BINARY_DIR", DSVIO_TEST_BINARY_DIR)) /
                       "test_scratch" / "robustness_shared";
  fs::create_directories(dir);
  return dir;
}

// Runs `make` under an exclusive lock on <shared>/<name>.lock unless <shared>/<name>.done exists.
// Returns "" or the failure text of `make` (which is then retried by the next caller).
inline std::string onceUnderLock(const std::string& name,
                                 const std::function<std::string()>& make) {
  const fs::path shared = robustnessSharedDir();
  const fs::path done = shared / (name + ".done");
  const int fd = ::open((shared / (name + ".lock")).c_str(), O_CREAT | O_RDWR, 0644);
  if (fd < 0) return "cannot open the lock file";
  ::flock(fd, LOCK_EX);
  std::string failure;
  if (!fs::exists(done)) {
    failure = make();
    if (failure.empty()) {
      std::FILE* f = std::fopen(done.c_str(), "w");
      if (f != nullptr) std::fclose(f);
    }
  }
  ::flock(fd, LOCK_UN);
  ::close(fd);
  return failure;
}

// 4 s of the mav profile at half resolution (80 stereo frames, 800 IMU rows, seed 5): for checks
// of the written files (no odometry run).
inline fs::path smallSequence(std::string* failure) {
  const fs::path seq = robustnessSharedDir() / "small";
  *failure = onceUnderLock("small", [&]() -> std::string {
    sim::SimConfig config;
    config.profile = "mav";
    config.duration_s = 4.0;
    config.seed = 5;
    config.rig = sim::scaledRig(sim::eurocDefaultRig(), 0.5);
    config.overwrite = true;
    const auto r = sim::simulate(config, seq);
    return r.isOk() ? "" : "sim::simulate failed: " + r.message();
  });
  return seq;
}

}  // namespace dsvio::test
