// Writes a stereo-inertial sequence (an ASL folder, a simulation) as a ROS1 bag with EuRoC's
// layout: sensor_msgs/Image mono8 on the two camera topics, sensor_msgs/Imu on the IMU topic,
// header stamps = the sequence's stamps, bag time = header stamp, messages in time order (IMU
// first at equal stamps). No ROS installation beyond the bag library is needed at run time.
//
// The bag is written as FILE.partial and renamed to FILE when complete, so an interrupted write
// never leaves a bag that looks whole.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>

#include "core/status.hpp"
#include "io/stereo_sequence.hpp"
#include "rosbag/bag_sequence.hpp"

namespace dsvio::bag {

struct BagWriteOptions {
  BagTopics topics;
  bool lz4 = false;        // compress chunks (smaller, slower to read)
  bool overwrite = false;  // replace an existing FILE (only once the new one is complete)
  std::function<void(std::size_t done, std::size_t total)> progress;  // stereo frames written
};

struct BagWriteSummary {
  std::size_t frames = 0;
  std::size_t imu_samples = 0;
};

Expected<BagWriteSummary> writeBag(const io::StereoSequence& sequence,
                                   const std::filesystem::path& file,
                                   const BagWriteOptions& options = {});

}  // namespace dsvio::bag
