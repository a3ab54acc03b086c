#include "pipeline/frame_modes.hpp"

#include <algorithm>

namespace dsvio::pipeline {

const char* toString(FrameMode mode) {
  switch (mode) {
    case FrameMode::kNoState:
      return "no_state";
    case FrameMode::kVisual:
      return "visual";
    case FrameMode::kInertial:
      return "inertial";
    case FrameMode::kMono:
      return "mono";
  }
  return "unknown";
}

void FrameModeLog::add(TimeNs t_ns, FrameMode mode) {
  ++counts_[static_cast<int>(mode)];
  if (mode != FrameMode::kInertial) {
    current_ = InertialSpan{};
    current_listed_ = false;
    return;
  }
  if (current_.frames == 0) current_.start_ns = t_ns;
  current_.end_ns = t_ns;
  ++current_.frames;
  longest_ = std::max(longest_, current_.frames);
  if (current_.frames < kMinListedInertialFrames) return;
  if (!current_listed_) {
    current_listed_ = true;
    ++span_count_;
    if (spans_.size() < kMaxListedInertialSpans) {
      spans_.push_back(current_);
      return;
    }
  }
  if (span_count_ <= spans_.size()) spans_.back() = current_;
}

}  // namespace dsvio::pipeline
