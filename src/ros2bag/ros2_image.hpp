// ROS 2 image payloads to the estimator's 8-bit grayscale: raw sensor_msgs/msg/Image in mono8,
// mono16 (high byte, as the PNG reader reduces 16 bits), rgb8/bgr8/rgba8/bgra8 (luminance
// 0.299 R + 0.587 G + 0.114 B, rounded as OpenCV's 8-bit cvtColor), and
// sensor_msgs/msg/CompressedImage holding a PNG (io/png_codec) or a JPEG (libjpeg, decoded to
// gray).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/status.hpp"
#include "core/types.hpp"
#include "ros2bag/ros2_messages.hpp"

namespace dsvio::ros2 {

// Empty when a raw image with this head can be converted, else the reason (one line): an unknown
// encoding, a step shorter than a row, data that disagree with height * step.
std::string rawImageProblem(const ImageHead& head);

// The pixels of the message whose CDR payload is `cdr` (of `size` bytes) and whose head is `head`
// (decoded from the same bytes). `where` names the message in errors.
Expected<ImageU8> imageToGray(const ImageHead& head, const std::uint8_t* cdr, std::size_t size,
                              const std::string& where);

}  // namespace dsvio::ros2
