#include "rosbag/bag_messages.hpp"

#include <utility>

namespace dsvio::bag {

namespace {
constexpr TimeNs kNsPerSec = 1000000000;
}

ros::Time toRosTime(TimeNs t_ns) {
  ros::Time t;
  t.sec = static_cast<std::uint32_t>(t_ns / kNsPerSec);
  t.nsec = static_cast<std::uint32_t>(t_ns % kNsPerSec);
  return t;
}

TimeNs fromRosTime(const ros::Time& t) {
  return static_cast<TimeNs>(t.sec) * kNsPerSec + static_cast<TimeNs>(t.nsec);
}

std::string mono8Problem(const std::string& encoding, std::uint32_t width, std::uint32_t height,
                         std::uint32_t step, std::size_t data_bytes) {
  if (encoding != "mono8") {
    return "image encoding '" + encoding + "' is not mono8 (dsvio reads 8-bit grayscale only)";
  }
  if (width == 0 || height == 0)
    return "image is empty (" + std::to_string(width) + "x" + std::to_string(height) + ")";
  if (step < width) {
    return "image step " + std::to_string(step) + " is shorter than its width " +
           std::to_string(width);
  }
  const std::size_t expected = static_cast<std::size_t>(step) * height;
  if (data_bytes != expected) {
    return "image data has " + std::to_string(data_bytes) + " bytes, height * step is " +
           std::to_string(expected);
  }
  return {};
}

Expected<ImageU8> imageFromMsg(const sensor_msgs::Image& msg, const std::string& where) {
  const std::string problem =
      mono8Problem(msg.encoding, msg.width, msg.height, msg.step, msg.data.size());
  if (!problem.empty()) return makeError(where, problem);
  ImageU8 image;
  image.width = static_cast<int>(msg.width);
  image.height = static_cast<int>(msg.height);
  image.pixels.resize(static_cast<std::size_t>(msg.width) * msg.height);
  for (std::uint32_t y = 0; y < msg.height; ++y) {
    const auto* row = msg.data.data() + static_cast<std::size_t>(y) * msg.step;
    std::copy(row, row + msg.width, image.pixels.data() + static_cast<std::size_t>(y) * msg.width);
  }
  return image;
}

Expected<ImageU8> imageFromMsg(sensor_msgs::Image&& msg, const std::string& where) {
  if (msg.step != msg.width)
    return imageFromMsg(static_cast<const sensor_msgs::Image&>(msg), where);
  const std::string problem =
      mono8Problem(msg.encoding, msg.width, msg.height, msg.step, msg.data.size());
  if (!problem.empty()) return makeError(where, problem);
  ImageU8 image;
  image.width = static_cast<int>(msg.width);
  image.height = static_cast<int>(msg.height);
  image.pixels = std::move(msg.data);
  return image;
}

sensor_msgs::Image imageToMsg(const ImageU8& image, TimeNs t_ns, const std::string& frame_id) {
  sensor_msgs::Image msg;
  msg.header.stamp = toRosTime(t_ns);
  msg.header.frame_id = frame_id;
  msg.height = static_cast<std::uint32_t>(image.height);
  msg.width = static_cast<std::uint32_t>(image.width);
  msg.encoding = "mono8";
  msg.is_bigendian = 0;
  msg.step = static_cast<std::uint32_t>(image.width);
  msg.data = image.pixels;
  return msg;
}

ImuSample imuFromMsg(const sensor_msgs::Imu& msg) {
  ImuSample s;
  s.t_ns = fromRosTime(msg.header.stamp);
  s.w_radps = {msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z};
  s.a_mps2 = {msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z};
  return s;
}

sensor_msgs::Imu imuToMsg(const ImuSample& sample, const std::string& frame_id) {
  sensor_msgs::Imu msg;
  msg.header.stamp = toRosTime(sample.t_ns);
  msg.header.frame_id = frame_id;
  msg.orientation.w = 1.0;
  msg.orientation_covariance[0] = -1.0;
  msg.angular_velocity.x = sample.w_radps.x();
  msg.angular_velocity.y = sample.w_radps.y();
  msg.angular_velocity.z = sample.w_radps.z();
  msg.linear_acceleration.x = sample.a_mps2.x();
  msg.linear_acceleration.y = sample.a_mps2.y();
  msg.linear_acceleration.z = sample.a_mps2.z();
  return msg;
}

}  // namespace dsvio::bag
