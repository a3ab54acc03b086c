// dsvio_bag_replay BAG [--rate R] [--wait S] [TOPIC...]: publishes a bag's topics in time order
// (rate 0: as fast as possible), then exits. Needs a running master (ROS_MASTER_URI).
#include <ros/ros.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "bag_replay.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "dsvio_bag_replay", ros::init_options::AnonymousName);
  dsvio::ros1::ReplayOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--rate" || a == "--wait") && i + 1 < argc) {
      char* end = nullptr;
      const double v = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(v >= 0)) {
        std::fprintf(stderr, "dsvio_bag_replay: error: %s needs a number >= 0\n", a.c_str());
        return 2;
      }
      (a == "--rate" ? options.rate : options.wait_for_subscribers_s) = v;
    } else if (a == "--help" || a == "-h") {
      std::printf("usage: dsvio_bag_replay BAG [--rate R (1)] [--wait S (0)] [TOPIC...]\n");
      return 0;
    } else if (options.bag.empty()) {
      options.bag = a;
    } else {
      options.topics.push_back(a);
    }
  }
  if (options.bag.empty()) {
    std::fprintf(stderr, "dsvio_bag_replay: error: no bag given (see --help)\n");
    return 2;
  }
  const auto stats = dsvio::ros1::replayBag(options);
  if (!stats) {
    std::fprintf(stderr, "dsvio_bag_replay: error: %s\n", stats.message().c_str());
    return 1;
  }
  std::fprintf(stderr, "dsvio_bag_replay: %zu messages in %.2f s\n", stats->messages,
               stats->wall_s);
  ros::WallDuration(0.5).sleep();  // let the last messages leave the publisher queues
  return 0;
}
