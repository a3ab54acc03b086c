#include "estimator/clones/clone_policy.hpp"

#include "estimator/clones/keyframe_clone_policy.hpp"
#include "estimator/clones/smsckf_clone_policy.hpp"

namespace dsvio::estimator {

std::unique_ptr<ClonePolicy> makeClonePolicy(ClonePolicyKind kind, const SmsckfPolicyConfig& smsckf,
                                             const KeyframePolicyConfig& keyframe,
                                             double focal_px) {
  switch (kind) {
    case ClonePolicyKind::kSmsckf:
      return std::make_unique<SmsckfClonePolicy>(smsckf);
    case ClonePolicyKind::kKeyframe:
      return std::make_unique<KeyframeClonePolicy>(keyframe, focal_px);
  }
  return std::make_unique<SmsckfClonePolicy>(smsckf);
}

}  // namespace dsvio::estimator
