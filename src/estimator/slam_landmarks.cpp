#include "estimator/slam_landmarks.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>

namespace dsvio::estimator {

bool landmarkInitSystem(const MsckfState& state, const FeatureTrack& track,
                        const std::vector<CloneId>& clones, const Eigen::Vector3d& p_FinG,
                        const FeatureJacobianOptions& options, LandmarkInitSystem* out) {
  const int m = static_cast<int>(clones.size());
  if (m < 2) return false;
  Eigen::MatrixXd H_x = Eigen::MatrixXd::Zero(4 * m, 6 * m);
  Eigen::MatrixXd H_f(4 * m, 3);
  Eigen::VectorXd r(4 * m);
  for (int i = 0; i < m; ++i) {
    const CloneState* clone = state.findClone(clones[i]);
    const auto obs = track.observations.find(clones[i]);
    if (clone == nullptr || obs == track.observations.end()) return false;
    StereoJacobians J;
    if (!stereoJacobians(*clone, p_FinG, obs->second.xy0, obs->second.xy1, options.T_C0toC1, &J)) {
      return false;
    }
    if (options.observability_constraint) {
      constrainMeasurementJacobian(*clone, p_FinG, options.g_G, &J);
    }
    H_x.block<4, 6>(4 * i, 6 * i) = J.H_x;
    H_f.middleRows<4>(4 * i) = J.H_f;
    r.segment<4>(4 * i) = J.residual;
  }
  // H_f = Q [T; 0]: Qᵀ splits the system into 3 rows with the landmark (T invertible) and the
  // 4m - 3 rows without it (the same as projectFeature's).
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(H_f);
  H_x.applyOnTheLeft(qr.householderQ().adjoint());
  r.applyOnTheLeft(qr.householderQ().adjoint());
  const Eigen::Matrix3d T = qr.matrixQR().topRows<3>().triangularView<Eigen::Upper>();
  // A near-singular T (rays almost parallel) would make the initial covariance meaningless.
  const double t_min = T.diagonal().cwiseAbs().minCoeff();
  if (!(t_min > 1e-9 * T.diagonal().cwiseAbs().maxCoeff())) return false;
  const int rows = 4 * m - 3;
  out->msckf.id = track.id;
  out->msckf.clones = clones;
  out->msckf.H_x = H_x.bottomRows(rows);
  out->msckf.r = r.tail(rows);
  out->blocks.clear();
  for (CloneId id : clones) out->blocks.push_back(StateBlock::clone(id));
  out->H_x = H_x.topRows<3>();
  out->H_f = T;
  out->r = r.head<3>();
  out->p_FinG = p_FinG;
  return true;
}

bool landmarkJacobians(const CloneState& clone, const LandmarkState& landmark,
                       const StereoObservation& obs, const FeatureJacobianOptions& options,
                       StereoJacobians* out) {
  if (!stereoJacobians(clone, landmark.p_FinG, obs.xy0, obs.xy1, options.T_C0toC1, out)) {
    return false;
  }
  if (options.observability_constraint) {
    constrainMeasurementJacobian(clone, landmark.p_FinG_first, options.g_G, out);
  }
  return true;
}

void SlamLandmarks::clear() {
  seen_.clear();
  gated_.clear();
  pending_.clear();
  stats_.landmarks = 0;
}

void SlamLandmarks::takeObservations(const MsckfState& state, CloneId current,
                                     FeatureMap* features) {
  seen_.clear();
  for (const LandmarkState& l : state.landmarks()) {
    FeatureTrack* t = features->find(l.id);
    if (t == nullptr) continue;
    const auto it = t->observations.find(current);
    if (it == t->observations.end()) continue;
    const StereoObservation o = it->second;
    seen_[l.id] = o;
    t->observations.clear();
    t->observations[current] = o;
  }
}

bool SlamLandmarks::holds(const MsckfState& state, LandmarkId id) const {
  if (state.findLandmark(id) != nullptr) return true;
  for (const Pending& p : pending_) {
    if (p.track.id == id) return true;
  }
  return false;
}

void SlamLandmarks::addPending(const FeatureTrack& track, std::vector<CloneId> clones,
                               const Eigen::Vector3d& p_FinG) {
  pending_.push_back({track, std::move(clones), p_FinG});
}

Status SlamLandmarks::finishFrame(MsckfState* state, CloneId current,
                                  const FeatureJacobianOptions& options, double sigma2, bool gating,
                                  Chi2Table* chi2) {
  Status status = Status::ok();
  const CloneState* clone = state->findClone(current);
  std::vector<LandmarkId> drop;
  std::vector<LandmarkId> used;
  std::vector<StereoJacobians> jac;
  for (const LandmarkState& l : state->landmarks()) {
    const auto it = seen_.find(l.id);
    StereoJacobians J;
    if (clone == nullptr || it == seen_.end() || !landmarkJacobians(*clone, l, it->second, options, &J)) {
      drop.push_back(l.id);
      continue;
    }
    if (gating) {
      const Eigen::MatrixXd P =
          state->marginalCovariance({StateBlock::clone(current), StateBlock::landmark(l.id)});
      Eigen::Matrix<double, 4, 9> H;
      H << J.H_x, J.H_f;
      Eigen::Matrix4d S = H * P * H.transpose();
      S.diagonal().array() += sigma2;
      const double gamma = J.residual.dot(S.ldlt().solve(J.residual));
      if (!(gamma <= chi2->quantile(4))) {
        ++stats_.rejected_gating;
        if (++gated_[l.id] >= 2) drop.push_back(l.id);
        continue;
      }
    }
    gated_.erase(l.id);
    used.push_back(l.id);
    jac.push_back(J);
  }
  if (!used.empty()) {
    const int k = static_cast<int>(used.size());
    std::vector<StateBlock> blocks{StateBlock::clone(current)};
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(4 * k, kCloneErrorDim + kLandmarkErrorDim * k);
    Eigen::VectorXd r(4 * k);
    for (int i = 0; i < k; ++i) {
      blocks.push_back(StateBlock::landmark(used[i]));
      H.block<4, 6>(4 * i, 0) = jac[i].H_x;
      H.block<4, 3>(4 * i, kCloneErrorDim + kLandmarkErrorDim * i) = jac[i].H_f;
      r.segment<4>(4 * i) = jac[i].residual;
    }
    status = state->ekfUpdate(blocks, H, r, sigma2);
    if (status.isOk()) {
      stats_.observations_used += used.size();
    } else {
      ++stats_.updates_failed;
    }
  }
  for (LandmarkId id : drop) {
    if (state->removeLandmark(id).isOk()) ++stats_.marginalized;
    gated_.erase(id);
  }
  for (const Pending& p : pending_) {
    LandmarkInitSystem sys;
    if (!landmarkInitSystem(*state, p.track, p.clones, p.p_FinG, options, &sys)) continue;
    LandmarkState l;
    l.id = p.track.id;
    l.p_FinG = p.p_FinG;
    l.p_FinG_first = p.p_FinG;
    const Status s = state->addLandmark(l, sys.blocks, sys.H_x, sys.H_f, sys.r, sigma2);
    if (s.isOk()) {
      ++stats_.promoted;
    } else if (status.isOk()) {
      status = s;
    }
  }
  pending_.clear();
  seen_.clear();
  stats_.landmarks = static_cast<int>(state->landmarks().size());
  return status;
}

}  // namespace dsvio::estimator
