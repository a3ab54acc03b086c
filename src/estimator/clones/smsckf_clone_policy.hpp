// S-MSCKF's clone removal (msckf_vio's findRedundantCamStates idea): when the window is full, two
// clones go. The 4th newest clone is the key; the two clones after it (3rd and 2nd newest) are
// candidates. Each candidate close to the key (rotation AND translation below thresholds) while
// tracking is good is redundant and is removed; for each candidate that is not, the oldest clone
// is removed instead. The newest clone always stays.
#pragma once

#include "estimator/clones/clone_policy.hpp"

namespace dsvio::estimator {

class SmsckfClonePolicy : public ClonePolicy {
 public:
  explicit SmsckfClonePolicy(const SmsckfPolicyConfig& config) : config_(config) {}
  const char* name() const override { return "smsckf"; }
  std::vector<CloneId> selectClonesToRemove(const CloneWindowView& window) override;

 private:
  SmsckfPolicyConfig config_;
};

}  // namespace dsvio::estimator
