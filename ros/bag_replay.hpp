// Publishes a ROS1 bag's messages in bag-time order on their topics (a small `rosbag play`, so the
// node can be fed without rosbag's tools). Each topic is advertised with the type, MD5 and
// definition recorded in the bag; the message bytes go out as stored.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/status.hpp"

namespace dsvio::ros1 {

struct ReplayOptions {
  std::filesystem::path bag;
  std::vector<std::string> topics;  // empty: every topic
  double rate = 1.0;                // 1 = recorded speed, 2 = twice as fast, 0 = no pacing
  // Wait (wall time) until every topic has a subscriber before the first message; 0: don't.
  double wait_for_subscribers_s = 0.0;
  std::uint32_t queue_size = 10000;  // per publisher: with rate 0 nothing is dropped
};

struct ReplayStats {
  std::size_t messages = 0;
  double wall_s = 0.0;
};

// Needs ros::init() and a master. Returns early with an error when ROS shuts down.
Expected<ReplayStats> replayBag(const ReplayOptions& options);

}  // namespace dsvio::ros1
