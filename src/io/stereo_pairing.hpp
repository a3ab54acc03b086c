// Pairs the two image streams of a stereo rig by identical stamps, as every reader (ASL folders,
// ROS 1 and ROS 2 bags) does: a left image without its right one is a frame with cam1 absent (run
// on cam0 alone), a right image without its left one is left out.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/time.hpp"

namespace dsvio::io {

struct StereoPairing {
  static constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);
  struct Frame {
    TimeNs t_ns;
    std::size_t left;   // index into the left stream
    std::size_t right;  // index into the right stream, kAbsent when cam1 has no image
  };
  std::vector<Frame> frames;
  std::vector<std::size_t> left_only;   // left images without a right one (frames with cam1 absent)
  std::vector<std::size_t> right_only;  // right images without a left one (left out)
};

// Both stamp lists must be strictly increasing (the readers check it first).
StereoPairing pairByStamp(const std::vector<TimeNs>& left_t_ns,
                          const std::vector<TimeNs>& right_t_ns);

// "WHERE: N image(s) have no OTHER image with the same stamp and are WHAT (first at T s)".
std::string unpairedImagesWarning(const std::string& where, std::size_t count, TimeNs first_t_ns,
                                  const char* other, const char* what);

}  // namespace dsvio::io
