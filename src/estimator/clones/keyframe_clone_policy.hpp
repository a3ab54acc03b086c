// DS-VIO's keyframe-based clone removal (paper §V, VINS-Mono's two keyframe criteria). Each new
// clone is classified when it arrives: it is a keyframe when
//   - the mean parallax of the features it shares with the last keyframe exceeds
//     min_parallax_px (VINS-Mono: 10 px at focal 460), divided by cam0's focal length, or
//   - fewer than min_tracked_features of its features continue a track from the previous clone
//     (tracking quality), or it shares no feature with the last keyframe, or it is the first clone.
// Parallax is measured in the left camera's normalized image plane. With compensate_rotation the
// keyframe's bearing is first rotated into the new camera with the clones' estimated relative
// rotation, so pure rotation gives no parallax (VINS-Mono uses the raw, uncompensated parallax).
//
// When the window exceeds max_clones, the policy removes clones_per_removal clones (default 2, as
// S-MSCKF: the estimator uses a removed clone's observations only for tracks seen in two or more
// of the removed clones): the oldest non-keyframes first, then the oldest keyframes; never the
// newest clone.
#pragma once

#include <set>

#include "estimator/clones/clone_policy.hpp"

namespace dsvio::estimator {

class KeyframeClonePolicy : public ClonePolicy {
 public:
  // focal_px: cam0 pixels per normalized unit.
  KeyframeClonePolicy(const KeyframePolicyConfig& config, double focal_px)
      : config_(config), min_parallax_normalized_(config.min_parallax_px / focal_px) {}
  const char* name() const override { return "keyframe"; }
  void onFrameAdded(const CloneWindowView& window) override;
  std::vector<CloneId> selectClonesToRemove(const CloneWindowView& window) override;

  bool isKeyframe(CloneId id) const { return keyframes_.count(id) != 0; }
  // Mean parallax of the last classified frame to the last keyframe (normalized), -1 if none.
  double lastParallax() const { return last_parallax_; }

 private:
  KeyframePolicyConfig config_;
  double min_parallax_normalized_;
  std::set<CloneId> keyframes_;  // of the clones still in the window
  CloneId last_keyframe_ = 0;
  bool have_keyframe_ = false;
  double last_parallax_ = -1.0;
};

}  // namespace dsvio::estimator
