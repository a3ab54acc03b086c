#include "bag_replay.hpp"

#include <ros/ros.h>
#include <rosbag/view.h>

#include <map>

#include "rosbag/bag_file.hpp"
#include "rosbag/bag_messages.hpp"
#include "rosbag/bag_summary.hpp"

namespace dsvio::ros1 {

Expected<ReplayStats> replayBag(const ReplayOptions& options) {
  auto bag = bag::openBagForReading(options.bag);
  if (!bag) return bag.error();
  const std::string where = options.bag.string();
  ReplayStats stats;
  try {
    const auto topics = bag::listTopics(**bag);
    std::vector<std::string> wanted = options.topics;
    if (wanted.empty()) {
      for (const auto& t : topics) wanted.push_back(t.topic);
    }
    for (const std::string& w : wanted) {
      bool found = false;
      for (const auto& t : topics) found = found || t.topic == w;
      if (!found) {
        return makeError(where,
                         "no topic " + w + " (the bag has " + bag::describeTopics(topics) + ")");
      }
    }
    rosbag::View view(**bag, rosbag::TopicQuery(wanted));
    ros::NodeHandle nh;
    std::map<std::string, ros::Publisher> publishers;
    for (const rosbag::ConnectionInfo* c : view.getConnections()) {
      if (publishers.count(c->topic) > 0) continue;
      ros::AdvertiseOptions opts(c->topic, options.queue_size, c->md5sum, c->datatype, c->msg_def);
      publishers[c->topic] = nh.advertise(opts);
    }
    const ros::WallTime wait_start = ros::WallTime::now();
    if (options.wait_for_subscribers_s > 0) {
      for (;;) {
        bool all = true;
        for (const auto& [topic, pub] : publishers) all = all && pub.getNumSubscribers() > 0;
        if (all) break;
        if (!ros::ok()) return makeError(where, "ROS shut down before the replay");
        if ((ros::WallTime::now() - wait_start).toSec() > options.wait_for_subscribers_s) {
          return makeError(where, "no subscriber on every topic after " +
                                      std::to_string(options.wait_for_subscribers_s) + " s");
        }
        ros::WallDuration(0.01).sleep();
      }
    }
    const ros::WallTime start = ros::WallTime::now();
    bool first = true;
    ros::Time t0;
    for (const rosbag::MessageInstance& m : view) {
      if (!ros::ok()) return makeError(where, "ROS shut down during the replay");
      if (first) t0 = m.getTime(), first = false;
      if (options.rate > 0) {
        const ros::WallTime due =
            start + ros::WallDuration((m.getTime() - t0).toSec() / options.rate);
        const ros::WallDuration ahead = due - ros::WallTime::now();
        if (ahead.toSec() > 0) ahead.sleep();
      }
      publishers[m.getTopic()].publish(m);
      ++stats.messages;
    }
    stats.wall_s = (ros::WallTime::now() - start).toSec();
  } catch (const std::exception& e) {
    return makeError(where, std::string("cannot replay: ") + e.what());
  }
  return stats;
}

}  // namespace dsvio::ros1
