// A trajectory scored against a recorded sequence's ground truth with our own evaluation
// (eval/evaluate.hpp, what `dsvio eval` runs): ATE after se3 and after posyaw alignment, and RPE
// over the requested segment lengths.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "eval/evaluate.hpp"
#include "io/stereo_sequence.hpp"

namespace dsvio::suite {

struct TrajectoryScore {
  std::optional<eval::EvalResult> se3, posyaw;
  std::string problem;  // why there is no ATE (no ground truth, too few poses, no overlap)
};

// `rpe_segments_m` empty: eval's defaults for the ground truth's path length.
TrajectoryScore evaluateTrajectory(const std::vector<StampedPose>& trajectory,
                                   const std::vector<StampedPose>& groundtruth,
                                   const std::vector<double>& rpe_segments_m = {});
TrajectoryScore evaluateTrajectory(const io::StereoSequence& sequence,
                                   const std::vector<StampedPose>& trajectory,
                                   const std::vector<double>& rpe_segments_m = {});

}  // namespace dsvio::suite
