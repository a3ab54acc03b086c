// MsckfEstimator's SLAM landmarks (slam_landmarks.hpp): promotion of a due live track.
#include "estimator/msckf_estimator.hpp"

namespace dsvio::estimator {

FeatureJacobianOptions MsckfEstimator::jacobianOptions() const {
  FeatureJacobianOptions opt;
  opt.T_C0toC1 = config_.T_C0toC1;
  opt.observability_constraint = config_.observability_constraint;
  opt.g_G = propagator_.gravity();
  return opt;
}

bool MsckfEstimator::promoteToLandmark(FeatureTrack* track, CloneId current,
                                       std::vector<ProjectedFeature>* accepted) {
  const auto now = track->observations.find(current);
  if (!slam_.hasRoom(state_) || now == track->observations.end() ||
      slam_.holds(state_, track->id)) {
    return false;
  }
  std::vector<TrackObservation> obs;
  std::vector<CloneId> clones;
  for (const auto& [cid, o] : track->observations) {
    const CloneState* c = state_.findClone(cid);
    if (c == nullptr) continue;
    obs.push_back({c->q_GtoC0, c->p_C0inG, o.xy0, o.xy1});
    clones.push_back(cid);
  }
  const Eigen::Vector3d* guess = track->p_FinG ? &*track->p_FinG : nullptr;
  const TriangulationResult tri =
      triangulateTrack(obs, config_.T_C0toC1, config_.triangulation, guess);
  if (!tri.ok()) return false;  // the MSCKF path counts the rejection
  LandmarkInitSystem sys;
  if (!landmarkInitSystem(state_, *track, clones, tri.p_FinG, jacobianOptions(), &sys)) {
    return false;
  }
  if (config_.chi2_gating) {
    const double sigma2 = config_.feature_sigma * config_.feature_sigma;
    const double gamma = mahalanobisDistance(state_, sys.msckf, sigma2);
    if (!(gamma <= chi2_.quantile(static_cast<int>(sys.msckf.r.size())))) return false;
  }
  track->p_FinG = tri.p_FinG;
  accepted->push_back(std::move(sys.msckf));
  slam_.addPending(*track, clones, tri.p_FinG);
  // The track goes on (same id) with only its newest observation: from now on its observations
  // update the landmark (SlamLandmarks::takeObservations).
  const StereoObservation last = now->second;
  track->observations.clear();
  track->observations[current] = last;
  return true;
}

}  // namespace dsvio::estimator
