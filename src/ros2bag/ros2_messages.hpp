// The three ROS 2 message types a stereo-inertial bag holds, decoded from their CDR bytes
// (ros2bag/cdr.hpp) without any ROS library: sensor_msgs/msg/Image, sensor_msgs/msg/CompressedImage
// and sensor_msgs/msg/Imu. Images are decoded to their head (stamp, size, encoding and where the
// pixel bytes are in the payload), so an index of a long bag holds no pixels;
// ros2bag/ros2_image.hpp turns the bytes into grayscale. Stamps are the messages' header stamps.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::ros2 {

constexpr const char* kImageType = "sensor_msgs/msg/Image";
constexpr const char* kCompressedImageType = "sensor_msgs/msg/CompressedImage";
constexpr const char* kImuType = "sensor_msgs/msg/Imu";

enum class ImageKind { kRaw, kCompressed };

struct ImageHead {
  ImageKind kind = ImageKind::kRaw;
  TimeNs t_ns = 0;  // header.stamp
  // kRaw: sensor_msgs/msg/Image's fields; kCompressed: width/height/step 0, `format` set.
  std::uint32_t height = 0, width = 0, step = 0;
  std::string encoding;  // kRaw, e.g. "mono8"
  bool big_endian = false;
  std::string format;           // kCompressed, e.g. "png", "mono8; jpeg compressed mono8"
  std::size_t data_offset = 0;  // the pixel (or compressed) bytes within the CDR payload
  std::size_t data_bytes = 0;
};

// `where` names the message in errors ("bag.mcap: topic /cam0/image_raw").
Expected<ImageHead> decodeImageHead(const std::uint8_t* cdr, std::size_t size,
                                    const std::string& where);
Expected<ImageHead> decodeCompressedImageHead(const std::uint8_t* cdr, std::size_t size,
                                              const std::string& where);
// sensor_msgs/msg/Imu: header.stamp, angular_velocity [rad/s], linear_acceleration [m/s²].
Expected<ImuSample> decodeImu(const std::uint8_t* cdr, std::size_t size, const std::string& where);

}  // namespace dsvio::ros2
