// Bag input for the CLI (`dsvio run --bag`, `dsvio info --bag`): a bag's stereo image and IMU
// topics as an io::StereoSequence. ROS 2 bags (a rosbag2 folder, an .mcap or a .db3) are read by
// src/ros2bag, always built; ROS1 bags need the optional rosbag layer (src/rosbag, built when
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
  // Empty: EuRoC's names (/cam0/image_raw, /cam1/image_raw, /imu0) in a ROS1 bag, the only
  // choice (ros2::chooseTopics) in a ROS 2 bag.
  std::string cam0_topic;
  std::string cam1_topic;
  std::string imu_topic;
  // ROS 2 only: a gyroscope and an accelerometer on two Imu topics, merged (both or neither).
  std::string gyro_topic;
  std::string accel_topic;
  // EuRoC bags carry no calibration: a Kalibr camchain-imucam.yaml (+ imu.yaml beside it or
  // given here) is required.
  std::filesystem::path camchain;
  std::filesystem::path imu_yaml;
};

Expected<std::unique_ptr<io::StereoSequence>> openBagSequence(const BagInputOptions& options);

// Whether `bag` is a ROS 2 bag (a folder, an .mcap or a .db3) rather than a ROS1 .bag.
bool isRos2Bag(const std::filesystem::path& bag);

}  // namespace dsvio::app
