#include "estimator/filter/feature_map.hpp"

namespace dsvio::estimator {

FrameAddResult FeatureMap::addFrame(CloneId clone, const FeatureMeasurements& frame) {
  FrameAddResult res;
  for (const FeatureObservation& f : frame.features) {
    if (!f.ray0.allFinite() || (f.has_ray1 && !f.ray1.allFinite())) {
      ++res.rejected;
      continue;
    }
    auto it = tracks_.find(f.id);
    if (it == tracks_.end()) {
      FeatureTrack t;
      t.id = f.id;
      it = tracks_.emplace(f.id, t).first;
    } else if (it->second.observations.count(clone) != 0) {
      ++res.rejected;  // the same id twice in one frame: keep the first
      continue;
    } else {
      ++res.continued;
    }
    it->second.observations[clone] = StereoObservation{f.ray0, f.ray1, f.has_ray1};
    ++res.added;
  }
  res.tracking_rate = res.added > 0 ? static_cast<double>(res.continued) / res.added : 0.0;
  return res;
}

std::vector<FeatureId> FeatureMap::tracksNotSeenIn(CloneId clone) const {
  std::vector<FeatureId> ids;
  for (const auto& [id, t] : tracks_) {
    if (t.observations.count(clone) == 0) ids.push_back(id);
  }
  return ids;
}

FeatureTrack* FeatureMap::find(FeatureId id) {
  auto it = tracks_.find(id);
  return it == tracks_.end() ? nullptr : &it->second;
}

void FeatureMap::eraseClone(CloneId clone) {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    // Tracks emptied by this removal go; tracks already empty (observations consumed while the
    // feature is still tracked) stay.
    if (it->second.observations.erase(clone) != 0 && it->second.observations.empty()) {
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
}

}  // namespace dsvio::estimator
