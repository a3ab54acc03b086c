// ROS1 bag input for the CLI (`dsvio run --bag`, `dsvio info --bag`): a bag's stereo image and IMU
// topics as an io::StereoSequence. Needs the optional rosbag layer (src/rosbag, built when
// Debian's ROS bag libraries are found); without it openBagSequence says so.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "core/status.hpp"
#include "io/stereo_sequence.hpp"

namespace dsvio::app {

struct BagInputOptions {
  std::filesystem::path bag;
  std::string cam0_topic = "/cam0/image_raw";
  std::string cam1_topic = "/cam1/image_raw";
  std::string imu_topic = "/imu0";
  // EuRoC bags carry no calibration: a Kalibr camchain-imucam.yaml (+ imu.yaml beside it or
  // given here) is required.
  std::filesystem::path camchain;
  std::filesystem::path imu_yaml;
};

Expected<std::unique_ptr<io::StereoSequence>> openBagSequence(const BagInputOptions& options);

}  // namespace dsvio::app
