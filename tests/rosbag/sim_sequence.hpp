// One rendered sequence for the CLI and node tests, made once per build tree with the dsvio binary:
// `dsvio sim --profile static-start --duration 8 --resolution-scale 0.5 --bag`. Static start, so
// the default static initialization works from the bag alone (bags carry no ground truth).
// Made in a private folder and renamed into place, so concurrent test processes never see half a
// sequence.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

#include "apps/run_cli.hpp"
#include "common/test_data.hpp"

namespace dsvio::test {

struct SimSequence {
  std::filesystem::path asl;       // EuRoC ASL folder
  std::filesystem::path bag;       // the same data as a ROS1 bag
  std::filesystem::path camchain;  // Kalibr calibration in the ASL folder (imu.yaml beside it)
};

inline SimSequence simSequence() {
  const auto root = std::filesystem::path(testPath("DSVIO_BINARY_DIR", DSVIO_TEST_BINARY_DIR)) /
                    "test_scratch" / "rosbag_sim_sequence";
  SimSequence s{root / "asl", root / "asl.bag", root / "asl" / "camchain-imucam.yaml"};
  if (std::filesystem::exists(s.bag)) return s;
  const auto tmp = root.string() + ".tmp" + std::to_string(getpid());
  std::filesystem::remove_all(tmp);
  std::filesystem::create_directories(tmp);
  const CliResult r = runDsvio("sim --output " + tmp +
                                   "/asl --profile static-start --duration 8 "
                                   "--resolution-scale 0.5 --seed 3 --bag " +
                                   tmp + "/asl.bag",
                               "rosbag_sim_" + std::to_string(getpid()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::error_code ec;
  std::filesystem::rename(tmp, root, ec);  // fails when another process was first: use theirs
  std::filesystem::remove_all(tmp, ec);
  return s;
}

}  // namespace dsvio::test
