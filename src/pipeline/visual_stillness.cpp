#include "pipeline/visual_stillness.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/feature_ray.hpp"

namespace dsvio::pipeline {
namespace {

constexpr size_t kMaxHistory = 2000;  // pairs kept (100 s at 20 Hz); judge() looks at a window

}  // namespace

std::string StillnessVerdict::message() const {
  return fmt::format("image motion {:.2f} px over {} frame pairs", max_median_px, frames_judged);
}

void VisualStillness::addFrame(const FeatureMeasurements& frame) {
  Points points;
  points.reserve(frame.features.size());
  for (const FeatureObservation& f : frame.features) {
    // Image motion on the normalized plane; rays off it do not count.
    const auto xy0 = planeCoordinates(f.ray0);
    if (f.ray0.allFinite() && xy0) points.emplace_back(f.id, *xy0);
  }
  std::sort(points.begin(), points.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  const int span = std::max(1, config_.span_frames);
  if (static_cast<int>(recent_.size()) == span) {
    // Common ids of the two sorted lists.
    const Points& old = recent_.front();
    std::vector<double> moved_px;
    auto a = old.begin();
    for (const auto& [id, xy] : points) {
      while (a != old.end() && a->first < id) ++a;
      if (a != old.end() && a->first == id) moved_px.push_back((xy - a->second).norm() * focal_px_);
    }
    PairMotion m;
    m.t_ns = frame.t_ns;
    m.common = static_cast<int>(moved_px.size());
    if (!moved_px.empty()) {
      const auto mid = moved_px.begin() + static_cast<std::ptrdiff_t>(moved_px.size() / 2);
      std::nth_element(moved_px.begin(), mid, moved_px.end());
      m.median_px = *mid;
    }
    history_.push_back(m);
    if (history_.size() > kMaxHistory) history_.pop_front();
    recent_.pop_front();
  }
  recent_.push_back(std::move(points));
}

StillnessVerdict VisualStillness::judge(TimeNs t_from_ns, TimeNs t_to_ns) const {
  StillnessVerdict v;
  for (const PairMotion& m : history_) {
    if (m.t_ns < t_from_ns || m.t_ns > t_to_ns || m.common < config_.min_features) continue;
    ++v.frames_judged;
    v.max_median_px = std::max(v.max_median_px, m.median_px);
  }
  v.still = config_.max_image_motion_px <= 0 || v.max_median_px <= config_.max_image_motion_px;
  return v;
}

void VisualStillness::clear() {
  recent_.clear();
  history_.clear();
}

}  // namespace dsvio::pipeline
