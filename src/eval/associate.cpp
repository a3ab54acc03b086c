#include "eval/associate.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "core/pose_interpolation.hpp"

namespace dsvio::eval {
namespace {

std::string formatSpan(const std::vector<StampedPose>& poses) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%.3f..%.3f s", nsToSec(poses.front().t_ns),
                nsToSec(poses.back().t_ns));
  return buf;
}

Status checkIncreasing(const std::vector<StampedPose>& poses, const char* name) {
  if (poses.empty()) return Error{std::string(name) + " trajectory is empty"};
  for (size_t i = 1; i < poses.size(); ++i) {
    if (poses[i].t_ns <= poses[i - 1].t_ns) {
      return Error{std::string(name) + " timestamps are not increasing at pose " +
                   std::to_string(i + 1) + " (t = " + formatNsAsSeconds(poses[i].t_ns) + " s)"};
    }
  }
  return Status::ok();
}

}  // namespace

Pose interpolatePose(const StampedPose& a, const StampedPose& b, TimeNs t_ns) {
  if (b.t_ns <= a.t_ns) return a.pose;
  return dsvio::interpolatePose(a.pose, b.pose, interpolationFraction(a.t_ns, b.t_ns, t_ns));
}

Expected<std::vector<PosePair>> associate(const std::vector<StampedPose>& estimate,
                                          const std::vector<StampedPose>& groundtruth,
                                          const AssociationOptions& options) {
  DSVIO_RETURN_IF_ERROR(checkIncreasing(estimate, "estimate"));
  DSVIO_RETURN_IF_ERROR(checkIncreasing(groundtruth, "ground truth"));
  if (options.tolerance_ns < 0) return Error{"association tolerance must not be negative"};

  const TimeNs tol = options.tolerance_ns;
  std::vector<PosePair> pairs;
  pairs.reserve(estimate.size());
  auto next = groundtruth.begin();  // first ground truth with t >= current estimate stamp
  for (const StampedPose& est : estimate) {
    if (est.t_ns < groundtruth.front().t_ns || est.t_ns > groundtruth.back().t_ns) continue;
    next = std::lower_bound(next, groundtruth.end(), est.t_ns,
                            [](const StampedPose& g, TimeNs t) { return g.t_ns < t; });
    PosePair pair;
    pair.t_ns = est.t_ns;
    pair.estimate = est.pose;
    if (next->t_ns == est.t_ns) {
      pair.groundtruth = next->pose;
      pairs.push_back(pair);
      continue;
    }
    const StampedPose& after = *next;
    const StampedPose& before = *(next - 1);  // exists: est.t_ns > front and next->t_ns > est.t_ns
    const bool before_ok = est.t_ns - before.t_ns <= tol;
    const bool after_ok = after.t_ns - est.t_ns <= tol;
    if (before_ok && after_ok) {
      pair.groundtruth = interpolatePose(before, after, est.t_ns);
    } else if (before_ok) {
      pair.groundtruth = before.pose;
    } else if (after_ok) {
      pair.groundtruth = after.pose;
    } else {
      continue;
    }
    pairs.push_back(pair);
  }
  if (pairs.empty()) {
    // Spans that overlap but share no stamp within the tolerance get the tolerance named.
    const bool spans_overlap = estimate.front().t_ns <= groundtruth.back().t_ns &&
                               groundtruth.front().t_ns <= estimate.back().t_ns;
    char tol_text[64] = "";
    if (spans_overlap) {
      std::snprintf(tol_text, sizeof(tol_text), " within the %g ms tolerance",
                    static_cast<double>(tol) * 1e-6);
    }
    return Error{std::string("no timestamp overlap between estimate and ground truth") + tol_text +
                 " (estimate spans " + formatSpan(estimate) + ", ground truth " +
                 formatSpan(groundtruth) + ")"};
  }
  return pairs;
}

}  // namespace dsvio::eval
