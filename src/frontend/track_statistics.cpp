#include "frontend/track_statistics.hpp"

#include <algorithm>
#include <numeric>

#include "core/feature_ray.hpp"

namespace dsvio::frontend {

namespace {
template <typename T>
double quantile(std::vector<T> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  // Median of an even count: mean of the two middle values; other quantiles: nearest rank.
  if (q == 0.5 && v.size() % 2 == 0) {
    return 0.5 * (static_cast<double>(v[v.size() / 2 - 1]) + static_cast<double>(v[v.size() / 2]));
  }
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  return static_cast<double>(v[k]);
}
template <typename T>
double mean(const std::vector<T>& v) {
  if (v.empty()) return 0.0;
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}
}  // namespace

void TrackStatisticsAccumulator::add(const FeatureMeasurements& m, const FrameStats& stats,
                                     double time_ms, double cpu_ms) {
  features_.push_back(static_cast<int>(m.features.size()));
  times_ms_.push_back(time_ms);
  cpu_ms_.push_back(cpu_ms);
  for (const auto& f : m.features) {
    ++track_length_[f.id];
    if (!planeCoordinates(f.ray0)) ++beyond_60_;
    if (f.ray0.z() < 0.0) ++beyond_90_;
  }
  stereo_attempted_ += stats.stereo_attempted;
  stereo_matched_ += stats.stereo_matched;
  klt_ += stats.klt_lost;
  outside_ += stats.outside_lost;
  fb_ += stats.fb_rejected;
  stereo_lost_ += stats.stereo_lost;
  ransac_ += stats.ransac_rejected;
  pruned_ += stats.pruned;
  renewed_ += stats.renewed;
}

TrackStatistics TrackStatisticsAccumulator::summary() const {
  TrackStatistics s;
  s.frames = features_.size();
  if (s.frames == 0) return s;
  s.features_median = quantile(features_, 0.5);
  s.features_mean = mean(features_);
  s.features_min = *std::min_element(features_.begin(), features_.end());
  s.features_beyond_60deg = static_cast<double>(beyond_60_) / static_cast<double>(s.frames);
  s.features_beyond_90deg = static_cast<double>(beyond_90_) / static_cast<double>(s.frames);
  std::vector<int> lengths;
  lengths.reserve(track_length_.size());
  for (const auto& [id, n] : track_length_) lengths.push_back(n);
  s.tracks = lengths.size();
  s.track_length_median = quantile(lengths, 0.5);
  s.track_length_mean = mean(lengths);
  s.stereo_match_rate = stereo_attempted_ > 0 ? static_cast<double>(stereo_matched_) /
                                                    static_cast<double>(stereo_attempted_)
                                              : 0.0;
  s.time_mean_ms = mean(times_ms_);
  s.time_p50_ms = quantile(times_ms_, 0.5);
  s.time_p99_ms = quantile(times_ms_, 0.99);
  s.time_max_ms = *std::max_element(times_ms_.begin(), times_ms_.end());
  s.cpu_mean_ms = mean(cpu_ms_);
  s.cpu_p50_ms = quantile(cpu_ms_, 0.5);
  s.cpu_p99_ms = quantile(cpu_ms_, 0.99);
  s.cpu_max_ms = *std::max_element(cpu_ms_.begin(), cpu_ms_.end());
  const double frames = static_cast<double>(s.frames);
  s.lost_klt = static_cast<double>(klt_) / frames;
  s.lost_outside = static_cast<double>(outside_) / frames;
  s.lost_fb = static_cast<double>(fb_) / frames;
  s.lost_stereo = static_cast<double>(stereo_lost_) / frames;
  s.lost_ransac = static_cast<double>(ransac_) / frames;
  s.lost_pruned = static_cast<double>(pruned_) / frames;
  s.renewed = static_cast<double>(renewed_) / frames;
  return s;
}

}  // namespace dsvio::frontend
