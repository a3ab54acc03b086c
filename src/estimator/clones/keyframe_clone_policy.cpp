#include "estimator/clones/keyframe_clone_policy.hpp"

#include <algorithm>

#include "core/feature_ray.hpp"
#include "core/rotation.hpp"

namespace dsvio::estimator {
namespace {

const CloneState* findIn(const ValueList<CloneState>& clones, CloneId id) {
  for (const CloneState& c : clones) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

}  // namespace

void KeyframeClonePolicy::onFrameAdded(const CloneWindowView& window) {
  const ValueList<CloneState>& clones = window.clones;
  if (clones.empty()) return;
  // Forget keyframes that left the window.
  for (auto it = keyframes_.begin(); it != keyframes_.end();) {
    it = findIn(clones, *it) == nullptr ? keyframes_.erase(it) : std::next(it);
  }
  const CloneState& newest = clones.back();
  const CloneState* key = have_keyframe_ ? findIn(clones, last_keyframe_) : nullptr;
  const CloneState* previous = clones.size() >= 2 ? &clones[clones.size() - 2] : nullptr;

  // R_C0key→C0new = R_GtoCnew R_GtoCkeyᵀ (identity without compensation).
  Eigen::Matrix3d R_keyToNew = Eigen::Matrix3d::Identity();
  if (key != nullptr && config_.compensate_rotation) {
    R_keyToNew = jplToRot(newest.q_GtoC0) * jplToRot(key->q_GtoC0).transpose();
  }
  double parallax_sum = 0.0;
  int parallax_count = 0, tracked = 0;
  for (const auto& [fid, track] : window.features.tracks()) {
    const auto now = track.observations.find(newest.id);
    if (now == track.observations.end()) continue;
    if (previous != nullptr && track.observations.count(previous->id) != 0) ++tracked;
    if (key == nullptr) continue;
    const auto then = track.observations.find(key->id);
    if (then == track.observations.end()) continue;
    // Parallax as image distance on the normalized plane: rays beyond it do not count.
    const auto xy_now = planeCoordinates(now->second.ray0);
    if (!xy_now || !planeCoordinates(then->second.ray0)) continue;
    const Eigen::Vector3d b = R_keyToNew * then->second.ray0;
    if (b.z() <= 1e-6) continue;  // rotated behind the camera: no meaningful image distance
    parallax_sum += (*xy_now - b.hnormalized()).norm();
    ++parallax_count;
  }
  last_parallax_ = parallax_count > 0 ? parallax_sum / parallax_count : -1.0;
  const bool keyframe = key == nullptr || parallax_count == 0 ||
                        tracked < config_.min_tracked_features ||
                        last_parallax_ >= min_parallax_normalized_;
  if (keyframe) {
    keyframes_.insert(newest.id);
    last_keyframe_ = newest.id;
    have_keyframe_ = true;
  }
}

std::vector<CloneId> KeyframeClonePolicy::selectClonesToRemove(const CloneWindowView& window) {
  const ValueList<CloneState>& c = window.clones;
  const int n = static_cast<int>(c.size());
  std::vector<CloneId> out;
  if (n <= window.max_clones) return out;
  const int count = std::min(std::max(n - window.max_clones, config_.clones_per_removal), n - 1);
  // Oldest non-keyframes first (never the newest), then the oldest keyframes.
  for (int i = 0; i + 1 < n && static_cast<int>(out.size()) < count; ++i) {
    if (!isKeyframe(c[i].id)) out.push_back(c[i].id);
  }
  for (int i = 0; i + 1 < n && static_cast<int>(out.size()) < count; ++i) {
    if (isKeyframe(c[i].id)) out.push_back(c[i].id);
  }
  std::sort(out.begin(), out.end());
  for (CloneId id : out) keyframes_.erase(id);
  return out;
}

}  // namespace dsvio::estimator
