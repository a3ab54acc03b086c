#include "rosbag/bag_file.hpp"

#include <rosbag/view.h>

#include <algorithm>
#include <map>
#include <system_error>

#include "rosbag/bag_messages.hpp"

namespace dsvio::bag {

Expected<std::unique_ptr<rosbag::Bag>> openBagForReading(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return makeError(path.string(), "no such file");
  if (!std::filesystem::is_regular_file(path, ec)) return makeError(path.string(), "is not a file");
  auto bag = std::make_unique<rosbag::Bag>();
  try {
    bag->open(path.string(), rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    return makeError(path.string(), std::string("cannot read as a ROS1 bag: ") + e.what());
  }
  return bag;
}

std::vector<TopicSummary> listTopics(const rosbag::Bag& bag) {
  // One view over the whole bag: its connections give topic and type; a per-topic view counts.
  std::map<std::string, TopicSummary> by_topic;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) {
    TopicSummary& t = by_topic[c->topic];
    t.topic = c->topic;
    t.datatype = c->datatype;
  }
  std::vector<TopicSummary> topics;
  for (auto& [name, t] : by_topic) {
    rosbag::View view(bag, rosbag::TopicQuery(name));
    t.messages = view.size();
    if (t.messages > 0) {
      t.first_ns = fromRosTime(view.getBeginTime());
      t.last_ns = fromRosTime(view.getEndTime());
    }
    topics.push_back(t);
  }
  return topics;
}

Expected<BagSummary> summarizeBag(const std::filesystem::path& path) {
  auto bag = openBagForReading(path);
  if (!bag) return bag.error();
  BagSummary s;
  s.file = path;
  std::error_code ec;
  s.file_bytes = std::filesystem::file_size(path, ec);
  try {
    s.version = (*bag)->getMajorVersion() * 100 + (*bag)->getMinorVersion();
    s.topics = listTopics(**bag);
  } catch (const std::exception& e) {
    return makeError(path.string(), std::string("corrupt ROS1 bag: ") + e.what());
  }
  bool first = true;
  for (const TopicSummary& t : s.topics) {
    s.messages += t.messages;
    if (t.messages == 0) continue;
    s.first_ns = first ? t.first_ns : std::min(s.first_ns, t.first_ns);
    s.last_ns = first ? t.last_ns : std::max(s.last_ns, t.last_ns);
    first = false;
  }
  return s;
}

std::string describeTopics(const std::vector<TopicSummary>& topics) {
  if (topics.empty()) return "no topics";
  std::string s;
  for (const TopicSummary& t : topics) {
    if (!s.empty()) s += ", ";
    s += t.topic + " (" + t.datatype + ", " + std::to_string(t.messages) + ")";
  }
  return s;
}

}  // namespace dsvio::bag
