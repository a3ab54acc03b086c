// Feeding a recorded sequence into one or more odometry instances: IMU samples and frames merged
// in time order, each frame decoded once and handed to every instance (each keeps its own timing
// and trajectory). Shared by `dsvio run`, `dsvio demo` and the evaluation suite (suite/), so all
// of them process a sequence the same way.
#pragma once

#include <cstddef>
#include <functional>
#include <utility>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"
#include "io/stereo_sequence.hpp"
#include "pipeline/odometry.hpp"

namespace dsvio::pipeline {

// One pipeline instance fed by feedSequence, with what it produced.
struct OdometryRun {
  explicit OdometryRun(Odometry o) : odometry(std::move(o)) {}
  Odometry odometry;
  std::vector<double> frontend_ms, estimator_ms, total_ms;  // per output frame
  std::vector<double> frontend_cpu_ms, estimator_cpu_ms, total_cpu_ms;
  std::vector<FrameMode> modes;                                          // per output frame
  std::vector<StampedPose> trajectory;                                   // every valid pose
  std::vector<std::pair<TimeNs, estimator::CalibEstimate>> calib_track;  // online calibration
  std::function<Status(const StampedPose&)> on_pose;  // e.g. the TUM writer; may be empty
  // Every output with a pose, after on_pose (e.g. the MCAP writer); may be empty.
  std::function<Status(const OdometryOutput&)> on_output;
  // Poses at IMU rate (set it and call odometry.enableImuRatePoses(true)); may be empty.
  std::function<Status(const ImuRatePose&)> on_imu_pose;
};

struct FeedResult {
  std::vector<double> decode_ms;  // per frame, decoded once for all runs
  std::vector<double> wait_ms;    // per frame, the feeding thread waiting for its decode
  size_t decode_failures = 0;
};

// Called after each frame with (frames done, frames in total).
using FeedProgress = std::function<void(size_t, size_t)>;

// Merges the sequence's IMU and frames in time order into every run; each frame is decoded once
// and handed to all runs, `prefetch_depth` pairs decoded ahead on a second thread
// (io/stereo_prefetch.hpp; 0: none). A frame that cannot be decoded is skipped and counted.
// Errors: an on_pose failure.
Expected<FeedResult> feedSequence(const io::StereoSequence& sequence,
                                  const std::vector<OdometryRun*>& runs,
                                  const FeedProgress& progress = {}, size_t prefetch_depth = 2);

}  // namespace dsvio::pipeline
