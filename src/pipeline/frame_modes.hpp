// How each processed frame was estimated, and the spans the filter ran on the IMU alone.
//
// A frame is `visual` when its estimator update used at least one feature, `inertial` when the
// filter had a state but no visual update (lens cap, black or featureless images, every track
// rejected): the pose is then the IMU propagation since the last update, with its growing
// covariance. `mono` frames had a visual update from cam0 alone (the right image absent, black,
// saturated or frozen: monocular MSCKF rows). `no_state` frames have no valid state (before
// initialization, after a reset). An outage is not a failure: the health check, not the lack of
// updates, decides a reset.
//
// Inertial-only spans: maximal runs of consecutive inertial frames of at least
// kMinListedInertialFrames frames (single frames without an update happen in normal tracking);
// the first kMaxListedInertialSpans are listed, all are counted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/time.hpp"

namespace dsvio::pipeline {

enum class FrameMode { kNoState, kVisual, kInertial, kMono };
const char* toString(FrameMode mode);  // "no_state", "visual", "inertial", "mono"

struct InertialSpan {
  TimeNs start_ns = 0;  // first inertial frame (IMU clock)
  TimeNs end_ns = 0;    // last inertial frame
  std::uint64_t frames = 0;
};

constexpr std::uint64_t kMinListedInertialFrames = 3;
constexpr std::size_t kMaxListedInertialSpans = 100;

class FrameModeLog {
 public:
  void add(TimeNs t_ns, FrameMode mode);

  std::uint64_t frames(FrameMode mode) const { return counts_[static_cast<int>(mode)]; }
  // Spans of at least kMinListedInertialFrames frames, the current one included while it lasts.
  const std::vector<InertialSpan>& inertialSpans() const { return spans_; }
  std::uint64_t inertialSpanCount() const { return span_count_; }
  std::uint64_t longestInertialFrames() const { return longest_; }

 private:
  std::uint64_t counts_[4] = {0, 0, 0, 0};
  InertialSpan current_;  // frames == 0: none open
  bool current_listed_ = false;
  std::vector<InertialSpan> spans_;
  std::uint64_t span_count_ = 0;
  std::uint64_t longest_ = 0;
};

}  // namespace dsvio::pipeline
