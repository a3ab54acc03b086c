// Which clones leave the sliding window. A policy sees the window after each new frame and, when
// the window is over its size, names the clones to marginalize; the estimator first uses their
// observations in an update, then removes them. Policies live in their own files (smsckf here; a
// keyframe policy can be added beside it) and are created by makeClonePolicy.
#pragma once

#include <memory>
#include <vector>

#include "estimator/filter/feature_map.hpp"
#include "estimator/state/msckf_types.hpp"
#include "estimator/state/value_list.hpp"

namespace dsvio::estimator {

struct CloneWindowView {
  ValueList<CloneState> clones;  // increasing id; the newest (just added) is last
  const FeatureMap& features;
  double tracking_rate = 0.0;  // of the newest frame
  int max_clones = 20;
};

class ClonePolicy {
 public:
  virtual ~ClonePolicy() = default;
  virtual const char* name() const = 0;
  // Called once per frame, after the new clone and its observations were added.
  virtual void onFrameAdded(const CloneWindowView& window) { (void)window; }
  // Clones to remove now, in increasing id order; empty while the window is within max_clones.
  // Never the newest clone.
  virtual std::vector<CloneId> selectClonesToRemove(const CloneWindowView& window) = 0;
};

enum class ClonePolicyKind { kSmsckf, kKeyframe };

struct SmsckfPolicyConfig {
  // S-MSCKF's EuRoC thresholds.
  double rotation_threshold_rad = 0.2618;
  double translation_threshold_m = 0.4;
  double tracking_rate_threshold = 0.5;
};

// DS-VIO's keyframe policy (keyframe_clone_policy.hpp).
struct KeyframePolicyConfig {
  double min_parallax_px = 10.0;  // at cam0's focal length (VINS-Mono: 10 px at focal 460)
  int min_tracked_features = 50;  // fewer features continued from the previous frame: keyframe
  bool compensate_rotation = true;
  int clones_per_removal = 2;
};

// focal_px: cam0 pixels per normalized unit (the keyframe policy's parallax is in pixels).
std::unique_ptr<ClonePolicy> makeClonePolicy(ClonePolicyKind kind, const SmsckfPolicyConfig& smsckf,
                                             const KeyframePolicyConfig& keyframe, double focal_px);

}  // namespace dsvio::estimator
