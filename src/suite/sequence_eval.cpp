#include "suite/sequence_eval.hpp"

namespace dsvio::suite {

std::vector<StampedPose> groundTruthPoses(const io::StereoSequence& sequence) {
  std::vector<StampedPose> gt;
  gt.reserve(sequence.groundTruth().size());
  for (const auto& g : sequence.groundTruth()) gt.push_back({g.t_ns, g.pose});
  return gt;
}

TrajectoryScore evaluateTrajectory(const std::vector<StampedPose>& trajectory,
                                   const std::vector<StampedPose>& groundtruth,
                                   const std::vector<double>& rpe_segments_m) {
  TrajectoryScore a;
  if (groundtruth.empty()) {
    a.problem = "the dataset has no ground truth";
    return a;
  }
  if (trajectory.size() < eval::kMinPosesForAlignment) {
    a.problem = "too few poses to align";
    return a;
  }
  eval::EvalOptions options;
  options.rpe_segments_m = rpe_segments_m;
  options.alignment.mode = eval::AlignMode::kSe3;
  auto se3 = eval::evaluate(trajectory, groundtruth, options);
  options.alignment.mode = eval::AlignMode::kPosYaw;
  auto posyaw = eval::evaluate(trajectory, groundtruth, options);
  if (!se3 || !posyaw) {
    a.problem = se3 ? posyaw.message() : se3.message();
    return a;
  }
  a.se3 = std::move(*se3);
  a.posyaw = std::move(*posyaw);
  return a;
}

TrajectoryScore evaluateTrajectory(const io::StereoSequence& sequence,
                                   const std::vector<StampedPose>& trajectory,
                                   const std::vector<double>& rpe_segments_m) {
  if (sequence.groundTruth().empty()) {
    TrajectoryScore a;
    a.problem = "the dataset has no ground truth";
    return a;
  }
  return evaluateTrajectory(trajectory, groundTruthPoses(sequence), rpe_segments_m);
}

}  // namespace dsvio::suite
