// MsckfEstimator's SLAM landmarks (slam_landmarks.hpp): promotion of a due live track.
#include "estimator/msckf/msckf_estimator.hpp"

namespace dsvio::estimator {

bool MsckfEstimator::promoteToLandmark(FeatureTrack* track, CloneId current,
                                       std::vector<ProjectedFeature>* accepted) {
  const auto now = track->observations.find(current);
  if (!slam_.hasRoom() || now == track->observations.end() || slam_.holds(track->id)) {
    return false;
  }
  std::vector<CloneId> clones;
  for (const auto& [cid, o] : track->observations) {
    if (state_.findClone(cid) != nullptr) clones.push_back(cid);
  }
  // On any failure the MSCKF path (useTrack) takes the track and counts the rejection.
  const std::optional<Eigen::Vector3d> before = track->p_FinG;
  LandmarkInitSystem sys;
  if (!triangulate(track) ||
      !landmarkInitSystem(state_, *track, clones, *track->p_FinG, jacobianOptions(), &sys) ||
      !passesGate(sys.msckf)) {
    track->p_FinG = before;
    return false;
  }
  accepted->push_back(std::move(sys.msckf));
  slam_.addPending(*track, clones, *track->p_FinG);
  // The track goes on (same id) with only its newest observation: from now on its observations
  // update the landmark (SlamLandmarks::takeObservations).
  const StereoObservation last = now->second;
  track->observations.clear();
  track->observations[current] = last;
  return true;
}

}  // namespace dsvio::estimator
