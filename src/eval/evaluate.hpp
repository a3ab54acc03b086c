// One call from two trajectories to all figures: associate, align, ATE, RPE (what `dsvio eval`
// runs). The pieces (associate.hpp, align.hpp, metrics.hpp) remain usable on their own.
#pragma once

#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"
#include "eval/align.hpp"
#include "eval/associate.hpp"
#include "eval/metrics.hpp"
#include "eval/report.hpp"

namespace dsvio::eval {

struct EvalOptions {
  AssociationOptions association;
  AlignOptions alignment;
  std::vector<double> rpe_segments_m;  // empty: defaultRpeSegments(ground-truth path length)
};

struct EvalResult {
  EvalReport report;
  Similarity alignment;           // applied to the estimate
  std::vector<PosePair> aligned;  // matched pairs, estimate aligned
};

Expected<EvalResult> evaluate(const std::vector<StampedPose>& estimate,
                              const std::vector<StampedPose>& groundtruth,
                              const EvalOptions& options = {});

}  // namespace dsvio::eval
