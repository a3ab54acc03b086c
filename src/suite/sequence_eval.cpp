#include "suite/sequence_eval.hpp"

namespace dsvio::suite {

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
  TrajectoryScore a;
  if (!sequence.hasGroundTruth()) {
    a.problem = "the dataset has no ground truth";
    return a;
  }
  if (trajectory.size() < eval::kMinPosesForAlignment) {
    a.problem = "too few poses to align";
    return a;
  }
  // Only the poses the association uses: a long sequence's ground truth is not held whole.
  std::vector<TimeNs> stamps;
  stamps.reserve(trajectory.size());
  for (const StampedPose& p : trajectory) stamps.push_back(p.t_ns);
  auto gt = sequence.groundTruthPoses(stamps);
  if (!gt) {
    a.problem = gt.message();
    return a;
  }
  a = evaluateTrajectory(trajectory, *gt, rpe_segments_m);
  if (a.se3) {
    a.se3->report.groundtruth_poses = a.posyaw->report.groundtruth_poses =
        sequence.groundTruthRows();
  }
  return a;
}

}  // namespace dsvio::suite
