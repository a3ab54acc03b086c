// Conversions between ROS1 messages (sensor_msgs/Image, sensor_msgs/Imu, ros::Time) and dsvio's
// core types, shared by the bag reader/writer and the ROS node. This header includes ROS headers:
// only ROS-side code (src/rosbag/*.cpp, ros/, tests/rosbag) includes it; the layer's other public
// headers stay ROS-free.
#pragma once

#include <ros/time.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>

#include <string>

#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::bag {

// ROS1 time is unsigned (sec, nsec): negative stamps have no representation.
ros::Time toRosTime(TimeNs t_ns);
TimeNs fromRosTime(const ros::Time& t);

// mono8 only (the estimator's input); any other encoding, a step shorter than the width or a
// data size that disagrees with height * step is an error naming `where` (e.g. "bag: topic").
// Row padding (step > width) is dropped.
Expected<ImageU8> imageFromMsg(const sensor_msgs::Image& msg, const std::string& where);
// Moves the pixels out of `msg` when it has no row padding (the common case): no copy.
Expected<ImageU8> imageFromMsg(sensor_msgs::Image&& msg, const std::string& where);
sensor_msgs::Image imageToMsg(const ImageU8& image, TimeNs t_ns, const std::string& frame_id);

ImuSample imuFromMsg(const sensor_msgs::Imu& msg);
// Orientation is marked unknown (covariance[0] = -1, REP 145).
sensor_msgs::Imu imuToMsg(const ImuSample& sample, const std::string& frame_id);

// One line, e.g. "image encoding 'rgb8' is not mono8 (...)": the reason an image is refused.
std::string mono8Problem(const std::string& encoding, std::uint32_t width, std::uint32_t height,
                         std::uint32_t step, std::size_t data_bytes);

}  // namespace dsvio::bag
