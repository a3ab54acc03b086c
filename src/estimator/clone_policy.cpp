#include "estimator/clone_policy.hpp"

#include "estimator/smsckf_clone_policy.hpp"

namespace dsvio::estimator {

std::unique_ptr<ClonePolicy> makeClonePolicy(ClonePolicyKind kind,
                                             const SmsckfPolicyConfig& smsckf) {
  switch (kind) {
    case ClonePolicyKind::kSmsckf:
      return std::make_unique<SmsckfClonePolicy>(smsckf);
  }
  return std::make_unique<SmsckfClonePolicy>(smsckf);
}

}  // namespace dsvio::estimator
