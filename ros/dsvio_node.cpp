// dsvio_node: the stereo VIO as a ROS1 node (see odometry_node.hpp for topics and parameters).
#include <ros/ros.h>

#include <cstdio>

#include <cstdio>

#include "odometry_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "dsvio");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  auto node = dsvio::ros1::OdometryNode::create(nh, private_nh);
  if (!node) {
    ROS_FATAL("dsvio: %s", node.message().c_str());
    return 1;
  }
  ros::spin();
  const auto& s = (*node)->stats();
  // After ros::spin() the logging is shut down: stderr.
  std::fprintf(
      stderr,
      "dsvio_node: %lu IMU, %lu images, %lu stereo frames, %lu poses, %lu unpaired images dropped, "
      "%lu refused\n",
      static_cast<unsigned long>(s.imu), static_cast<unsigned long>(s.images),
      static_cast<unsigned long>(s.frames), static_cast<unsigned long>(s.outputs),
      static_cast<unsigned long>(s.unpaired_dropped), static_cast<unsigned long>(s.refused));
  return 0;
}
