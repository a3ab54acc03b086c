// Opening a ROS1 bag for reading with errors as values (rosbag throws). Internal to the layer and
// its ROS-side users; includes ROS headers.
#pragma once

#include <rosbag/bag.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "rosbag/bag_summary.hpp"

namespace dsvio::bag {

// The bag lives behind a pointer: rosbag::MessageInstance keeps the bag's address.
Expected<std::unique_ptr<rosbag::Bag>> openBagForReading(const std::filesystem::path& path);

// Topics of an open bag (type, count, bag-time span), sorted by name.
std::vector<TopicSummary> listTopics(const rosbag::Bag& bag);

}  // namespace dsvio::bag
