// Figures of a tracker run over a sequence: features per frame, track lengths, stereo match rate
// and per-frame processing time, wall clock and CPU (measured by the caller around
// StereoTracker::track, so image decoding is excluded; CPU time is what one core spends, robust to
// other load on the machine).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "core/feature_measurements.hpp"
#include "frontend/stereo_tracker.hpp"

namespace dsvio::frontend {

struct TrackStatistics {
  std::size_t frames = 0;
  double features_median = 0.0;  // output features per frame
  double features_mean = 0.0;
  int features_min = 0;
  // Features per frame (mean) whose left ray is more than 60° / 90° off the optical axis (wide
  // lenses: off the normalized plane / behind the image plane).
  double features_beyond_60deg = 0.0, features_beyond_90deg = 0.0;
  std::size_t tracks = 0;            // distinct ids
  double track_length_median = 0.0;  // frames per id
  double track_length_mean = 0.0;
  double stereo_match_rate = 0.0;  // matched / attempted, all frames pooled
  double time_mean_ms = 0.0;
  double time_p50_ms = 0.0;
  double time_p99_ms = 0.0;
  double time_max_ms = 0.0;
  double cpu_mean_ms = 0.0;  // zero when no CPU times were given
  double cpu_p50_ms = 0.0;
  double cpu_p99_ms = 0.0;
  double cpu_max_ms = 0.0;
  // Why tracks end, per frame (mean over frames): temporal KLT failure (of which leaving the
  // image), forward-backward check, right-image match, RANSAC, grid culling, renewal at the
  // length cap (the id changes, the corner stays).
  double lost_klt = 0.0, lost_outside = 0.0, lost_fb = 0.0, lost_stereo = 0.0, lost_ransac = 0.0,
         lost_pruned = 0.0, renewed = 0.0;
};

class TrackStatisticsAccumulator {
 public:
  void add(const FeatureMeasurements& measurements, const FrameStats& stats, double time_ms,
           double cpu_ms = 0.0);
  TrackStatistics summary() const;
  const std::vector<double>& frameTimesMs() const { return times_ms_; }
  const std::vector<double>& frameCpuMs() const { return cpu_ms_; }
  const std::vector<int>& featuresPerFrame() const { return features_; }

 private:
  std::vector<int> features_;
  std::vector<double> times_ms_;
  std::vector<double> cpu_ms_;
  std::map<std::uint64_t, int> track_length_;
  long long stereo_attempted_ = 0, stereo_matched_ = 0, beyond_60_ = 0, beyond_90_ = 0;
  long long klt_ = 0, outside_ = 0, fb_ = 0, stereo_lost_ = 0, ransac_ = 0, pruned_ = 0,
            renewed_ = 0;
};

}  // namespace dsvio::frontend
