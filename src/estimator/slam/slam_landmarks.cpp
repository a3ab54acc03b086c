#include "estimator/slam/slam_landmarks.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <utility>

#include "core/rotation.hpp"
#include "estimator/filter/calib_measurement.hpp"

namespace dsvio::estimator {

bool landmarkInitSystem(const MsckfState& state, const FeatureTrack& track,
                        const std::vector<CloneId>& clones, const Eigen::Vector3d& p_FinG,
                        const FeatureJacobianOptions& options, LandmarkInitSystem* out) {
  FeatureSystem sys;
  if (!featureSystem(state, track, clones, p_FinG, options, &sys)) return false;
  // A near-singular R_f (rays almost parallel) would make the initial covariance meaningless.
  const Eigen::Vector3d t = sys.R_f.diagonal().cwiseAbs();
  if (!(t.minCoeff() > 1e-9 * t.maxCoeff())) return false;
  splitProjection(track.id, options, sys, &out->msckf);
  out->H_f = sys.R_f;
  out->r = sys.r.head<3>();
  out->p_FinG = p_FinG;
  return true;
}

bool landmarkJacobians(const CloneState& clone, const LandmarkState& landmark,
                       const StereoObservation& obs, const FeatureJacobianOptions& options,
                       StereoJacobians* out, Eigen::MatrixXd* H_c) {
  if (!obs.has_ray1) return false;  // landmarks are updated from stereo observations only
  Eigen::Vector3d ray0 = obs.ray0, ray1 = obs.ray1;
  if (options.calib != nullptr) {
    const Eigen::Vector3d p_C0 = jplToRot(clone.q_GtoC0) * (landmark.p_FinG - clone.p_C0inG);
    const CalibRows c = calibRows(*options.calib, p_C0, obs.ray0, obs.ray1, true);
    if (H_c != nullptr) *H_c = c.H_c;
    ray0.head<2>() -= c.shift.head<2>();  // the shift is on the plane, zero off it
    ray1.head<2>() -= c.shift.tail<2>();
  }
  if (!stereoJacobians(clone, landmark.p_FinG, ray0, ray1, options.T_C0toC1, out)) return false;
  if (options.observability_constraint) {
    constrainMeasurementJacobian(clone, landmark.p_FinG_first, options.g_G, out);
  }
  return true;
}

void SlamLandmarks::clear() {
  in_state_.clear();
  listLandmarks();
  seen_.clear();
  gated_.clear();
  pending_.clear();
  stats_.landmarks = 0;
}

void SlamLandmarks::listLandmarks() {
  std::vector<const LandmarkState*> values;
  values.reserve(in_state_.size());
  for (const LandmarkVariable* l : in_state_) values.push_back(&l->value);
  landmark_values_ = ValueList<LandmarkState>(std::move(values));
}

const LandmarkState* SlamLandmarks::find(LandmarkId id) const {
  for (const LandmarkVariable* l : in_state_) {
    if (l->value.id == id) return &l->value;
  }
  return nullptr;
}

Status SlamLandmarks::marginalize(LandmarkId id, MsckfState* state) {
  const auto it = std::find_if(in_state_.begin(), in_state_.end(),
                               [id](const LandmarkVariable* l) { return l->value.id == id; });
  if (it == in_state_.end()) return makeError("estimator/slam_landmarks", "unknown landmark");
  DSVIO_RETURN_IF_ERROR(state->remove(*it));
  in_state_.erase(it);
  listLandmarks();
  return Status::ok();
}

void SlamLandmarks::takeObservations(CloneId current, FeatureMap* features) {
  seen_.clear();
  for (const LandmarkState& l : landmarks()) {
    FeatureTrack* t = features->find(l.id);
    if (t == nullptr) continue;
    const auto it = t->observations.find(current);
    if (it == t->observations.end()) {
      features->erase(l.id);  // lost: its one observation went into the landmark already
      continue;
    }
    const StereoObservation o = it->second;
    seen_[l.id] = o;
    t->observations.clear();
    t->observations[current] = o;
  }
}

bool SlamLandmarks::holds(LandmarkId id) const {
  if (find(id) != nullptr) return true;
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
  const StateVariable* clone_var = state->cloneVariable(current);
  std::vector<LandmarkId> drop;
  std::vector<const LandmarkVariable*> used;
  std::vector<StereoJacobians> jac;
  std::vector<Eigen::MatrixXd> jac_c;
  const VariableList calib_vars = options.calib != nullptr ? options.calib->vars : VariableList{};
  const int calib_cols = options.calib != nullptr ? options.calib->cols() : 0;
  for (const LandmarkVariable* var : in_state_) {
    const LandmarkState& l = var->value;
    const auto it = seen_.find(l.id);
    StereoJacobians J;
    Eigen::MatrixXd H_c;
    if (clone == nullptr || it == seen_.end() ||
        !landmarkJacobians(*clone, l, it->second, options, &J, &H_c)) {
      drop.push_back(l.id);
      continue;
    }
    if (gating) {
      VariableList gate_vars{clone_var, var};
      gate_vars.insert(gate_vars.end(), calib_vars.begin(), calib_vars.end());
      const Eigen::MatrixXd P = state->marginalCovariance(gate_vars);
      Eigen::MatrixXd H(4, kCloneErrorDim + kLandmarkErrorDim + calib_cols);
      H.leftCols<kCloneErrorDim>() = J.H_x;
      H.middleCols<kLandmarkErrorDim>(kCloneErrorDim) = J.H_f;
      if (calib_cols > 0) H.rightCols(calib_cols) = H_c;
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
    used.push_back(var);
    jac.push_back(J);
    jac_c.push_back(std::move(H_c));
  }
  if (!used.empty()) {
    const int k = static_cast<int>(used.size());
    VariableList vars{clone_var};
    const int landmark_cols = kCloneErrorDim + kLandmarkErrorDim * k;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(4 * k, landmark_cols + calib_cols);
    Eigen::VectorXd r(4 * k);
    for (int i = 0; i < k; ++i) {
      vars.push_back(used[i]);
      H.block<4, 6>(4 * i, 0) = jac[i].H_x;
      H.block<4, 3>(4 * i, kCloneErrorDim + kLandmarkErrorDim * i) = jac[i].H_f;
      if (calib_cols > 0) H.block(4 * i, landmark_cols, 4, calib_cols) = jac_c[i];
      r.segment<4>(4 * i) = jac[i].residual;
    }
    vars.insert(vars.end(), calib_vars.begin(), calib_vars.end());
    status = state->ekfUpdate(vars, H, r, sigma2);
    if (status.isOk()) {
      stats_.observations_used += used.size();
    } else {
      ++stats_.updates_failed;
    }
  }
  for (LandmarkId id : drop) {
    if (marginalize(id, state).isOk()) ++stats_.marginalized;
    gated_.erase(id);
  }
  for (const Pending& p : pending_) {
    LandmarkInitSystem sys;
    if (!landmarkInitSystem(*state, p.track, p.clones, p.p_FinG, options, &sys)) continue;
    LandmarkState l;
    l.id = p.track.id;
    l.p_FinG = p.p_FinG;
    l.p_FinG_first = p.p_FinG;
    VariableList from = state->cloneVariables(p.clones);
    from.insert(from.end(), sys.msckf.calib_vars.begin(), sys.msckf.calib_vars.end());
    const Expected<LandmarkVariable*> added =
        initializeLandmark(state, l, from, sys.msckf.removed, sys.H_f, sys.r, sigma2);
    if (added) {
      in_state_.push_back(*added);
      listLandmarks();
      ++stats_.promoted;
    } else if (status.isOk()) {
      status = added.error();
    }
  }
  pending_.clear();
  seen_.clear();
  stats_.landmarks = static_cast<int>(in_state_.size());
  return status;
}

}  // namespace dsvio::estimator
