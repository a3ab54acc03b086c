// Timestamp association of an estimated trajectory with ground truth.
//
// For every estimate pose the ground truth is sampled at the estimate's stamp: interpolated between
// its two neighbours (linear position, slerp rotation) when both lie within the tolerance, else the
// nearer neighbour when that one does. Estimates outside ground truth's time span, or farther than
// the tolerance from every ground-truth pose, are dropped. Interpolating (instead of evo's nearest
// stamp) removes the up-to-half-a-period timing error that a 20 Hz estimate against 200 Hz ground
// truth would otherwise add to the ATE.
#pragma once

#include <vector>

#include "core/status.hpp"
#include "core/time.hpp"
#include "core/types.hpp"

namespace dsvio::eval {

struct AssociationOptions {
  TimeNs tolerance_ns = 5'000'000;  // max |t_est - t_gt| of a used ground-truth neighbour
};

// One estimate pose and ground truth at the same stamp. Both are poses of I in G (Hamilton);
// `estimate` is in the estimate's world frame until aligned.
struct PosePair {
  TimeNs t_ns = 0;
  Pose estimate;
  Pose groundtruth;
};

// Both inputs must be non-empty with strictly increasing stamps. Fails with
// "no timestamp overlap between estimate and ground truth (estimate spans A..B s, ground truth
// C..D s)" when no estimate pose can be matched. The result keeps the estimate's order.
Expected<std::vector<PosePair>> associate(const std::vector<StampedPose>& estimate,
                                          const std::vector<StampedPose>& groundtruth,
                                          const AssociationOptions& options = {});

// Ground truth linearly/slerp interpolated between a and b at t_ns (a.t_ns <= t_ns <= b.t_ns).
Pose interpolatePose(const StampedPose& a, const StampedPose& b, TimeNs t_ns);

}  // namespace dsvio::eval
