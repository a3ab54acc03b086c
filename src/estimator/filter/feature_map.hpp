// The estimator's feature tracks: per feature id, its stereo observations keyed by clone id, and
// the last triangulated position (a starting point for the next triangulation). Ordered maps keep
// every iteration deterministic.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "core/feature_measurements.hpp"
#include "estimator/state/msckf_types.hpp"

namespace dsvio::estimator {

using FeatureId = std::uint64_t;

struct StereoObservation {
  Eigen::Vector3d ray0 = Eigen::Vector3d::UnitZ();  // core/feature_ray.hpp
  Eigen::Vector3d ray1 = Eigen::Vector3d::UnitZ();
  bool has_ray1 = true;  // false: a cam0-only (monocular) observation
};

struct FeatureTrack {
  FeatureId id = 0;
  std::map<CloneId, StereoObservation> observations;
  std::optional<Eigen::Vector3d> p_FinG;
};

struct FrameAddResult {
  int added = 0;               // observations stored
  int continued = 0;           // of which continue an existing track
  int rejected = 0;            // non-finite or duplicate ids in the frame
  double tracking_rate = 0.0;  // continued / added (msckf_vio's tracking rate), 0 if none
};

class FeatureMap {
 public:
  FrameAddResult addFrame(CloneId clone, const FeatureMeasurements& frame);
  // Tracks with no observation in `clone` (their track ended).
  std::vector<FeatureId> tracksNotSeenIn(CloneId clone) const;

  const std::map<FeatureId, FeatureTrack>& tracks() const { return tracks_; }
  FeatureTrack* find(FeatureId id);
  void erase(FeatureId id) { tracks_.erase(id); }
  // Drops the observations of `clone` from every track; drops the tracks this leaves empty.
  void eraseClone(CloneId clone);
  size_t size() const { return tracks_.size(); }
  void clear() { tracks_.clear(); }

 private:
  std::map<FeatureId, FeatureTrack> tracks_;
};

}  // namespace dsvio::estimator
