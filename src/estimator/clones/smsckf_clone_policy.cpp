#include "estimator/clones/smsckf_clone_policy.hpp"

#include <algorithm>

#include "core/rotation.hpp"

namespace dsvio::estimator {

std::vector<CloneId> SmsckfClonePolicy::selectClonesToRemove(const CloneWindowView& window) {
  const ValueList<CloneState>& c = window.clones;
  const int n = static_cast<int>(c.size());
  std::vector<CloneId> out;
  if (n <= window.max_clones) return out;
  constexpr int kRemove = 2;
  // Too small a window for the key/candidate scheme: drop the oldest ones.
  if (n < 7) {
    for (int i = 0; i < std::min(n - window.max_clones, n - 1); ++i) out.push_back(c[i].id);
    return out;
  }
  const int key = n - 4;
  const Eigen::Matrix3d R_key = jplToRot(c[key].q_GtoC0);
  int candidate = key + 1;
  int oldest = 0;
  for (int k = 0; k < kRemove; ++k) {
    const double angle = logSO3(jplToRot(c[candidate].q_GtoC0) * R_key.transpose()).norm();
    const double distance = (c[candidate].p_C0inG - c[key].p_C0inG).norm();
    const bool redundant = angle < config_.rotation_threshold_rad &&
                           distance < config_.translation_threshold_m &&
                           window.tracking_rate > config_.tracking_rate_threshold;
    if (redundant) {
      out.push_back(c[candidate++].id);
    } else {
      out.push_back(c[oldest++].id);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace dsvio::estimator
