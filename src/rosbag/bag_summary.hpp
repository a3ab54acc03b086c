// What a ROS1 bag holds, for `dsvio info --bag` and for error messages that name the topics a
// user could have meant: per topic its message type, count and time span (bag receipt time).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/time.hpp"

namespace dsvio::bag {

struct TopicSummary {
  std::string topic;
  std::string datatype;  // e.g. "sensor_msgs/Image"
  std::size_t messages = 0;
  TimeNs first_ns = 0;  // bag time of the first and last message
  TimeNs last_ns = 0;
};

struct BagSummary {
  std::filesystem::path file;
  std::uintmax_t file_bytes = 0;
  int version = 0;  // 200 for ROS1 bags v2.0
  std::size_t messages = 0;
  TimeNs first_ns = 0;
  TimeNs last_ns = 0;
  std::vector<TopicSummary> topics;  // sorted by topic name
};

Expected<BagSummary> summarizeBag(const std::filesystem::path& bag);

// "/cam0/image_raw (sensor_msgs/Image, 100), /imu0 (sensor_msgs/Imu, 2000)", or "no topics".
std::string describeTopics(const std::vector<TopicSummary>& topics);

}  // namespace dsvio::bag
