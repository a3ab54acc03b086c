#include "estimator/state/msckf_state.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <string>

namespace dsvio::estimator {
namespace {

constexpr const char* kWhere = "estimator/msckf_state";

ImuNullState nullOf(const ImuState& imu) {
  ImuNullState n;
  n.q_GtoI = imu.q_GtoI;
  n.v_IinG = imu.v_IinG;
  n.p_IinG = imu.p_IinG;
  return n;
}

}  // namespace

Eigen::Matrix<double, 6, kImuErrorDim> cloneJacobian(const ImuState& imu,
                                                     const Eigen::Isometry3d& T_C0toI) {
  const Eigen::Matrix3d R_GtoI = jplToRot(imu.q_GtoI);
  const Eigen::Matrix3d R_ItoC0 = T_C0toI.linear().transpose();
  const Eigen::Vector3d p_C0inI = T_C0toI.translation();
  Eigen::Matrix<double, 6, kImuErrorDim> J = Eigen::Matrix<double, 6, kImuErrorDim>::Zero();
  J.block<3, 3>(0, kOffTheta) = R_ItoC0;
  // p_C0inG = p_IinG + R_GtoIᵀ p_C0inI and R_GtoIᵀ = R̂ᵀ (I + [δθ]×) give -R̂ᵀ [p_C0inI]× δθ.
  J.block<3, 3>(3, kOffTheta) = -R_GtoI.transpose() * skew(p_C0inI);
  J.block<3, 3>(3, kOffP) = Eigen::Matrix3d::Identity();
  return J;
}

void cameraPoseFromImu(const ImuState& imu, const Eigen::Isometry3d& T_C0toI, QuatJpl* q_GtoC0,
                       Eigen::Vector3d* p_C0inG) {
  const Eigen::Matrix3d R_GtoI = jplToRot(imu.q_GtoI);
  const Eigen::Matrix3d R_ItoC0 = T_C0toI.linear().transpose();
  *q_GtoC0 = rotToJpl(R_ItoC0 * R_GtoI);
  *p_C0inG = imu.p_IinG + R_GtoI.transpose() * T_C0toI.translation();
}

Status MsckfState::initialize(const ImuState& imu, const Mat15& P_imu) {
  if (!P_imu.allFinite() || !imu.q_GtoI.allFinite() || !imu.v_IinG.allFinite() ||
      !imu.p_IinG.allFinite() || !imu.b_g.allFinite() || !imu.b_a.allFinite()) {
    return makeError(kWhere, "initialize: non-finite initial state or covariance");
  }
  const Mat15 P_sym = 0.5 * (P_imu + P_imu.transpose());
  if (Eigen::LLT<Mat15>(P_sym).info() != Eigen::Success) {
    return makeError(kWhere, "initialize: initial covariance is not positive definite");
  }
  clear();
  imu_->value = imu;
  imu_->value.q_GtoI = jplNormalize(imu.q_GtoI);
  imu_null_ = nullOf(imu_->value);
  cov_.reset(imu_.get(), P_sym);
  initialized_ = true;
  return Status::ok();
}

void MsckfState::clear() {
  cov_.clear();
  added_.clear();
  clones_.clear();
  listClones();
  imu_->value = ImuState();
  imu_null_ = ImuNullState();
  initialized_ = false;
}

void MsckfState::listClones() {
  std::vector<const CloneState*> values;
  values.reserve(clones_.size());
  for (const auto& c : clones_) values.push_back(&c->value);
  clone_values_ = ValueList<CloneState>(std::move(values));
}

const CloneState* MsckfState::findClone(CloneId id) const {
  for (const auto& c : clones_) {
    if (c->value.id == id) return &c->value;
  }
  return nullptr;
}

const StateVariable* MsckfState::cloneVariable(CloneId id) const {
  for (const auto& c : clones_) {
    if (c->value.id == id) return c.get();
  }
  return nullptr;
}

VariableList MsckfState::cloneVariables(const std::vector<CloneId>& ids) const {
  VariableList out;
  out.reserve(ids.size());
  for (CloneId id : ids) out.push_back(cloneVariable(id));
  return out;
}

void MsckfState::propagate(const ImuState& new_imu, const Mat15& Phi, const Mat15& Q) {
  imu_->value = new_imu;
  imu_null_ = nullOf(new_imu);
  cov_.propagateFirst<kImuErrorDim>(Phi, Q);
}

Status MsckfState::remove(const StateVariable* variable) {
  const auto it = std::find_if(added_.begin(), added_.end(),
                               [variable](const Added& a) { return a.variable.get() == variable; });
  if (it == added_.end()) return makeError(kWhere, "remove: not a variable added to this state");
  DSVIO_RETURN_IF_ERROR(cov_.remove(variable));
  added_.erase(it);
  return Status::ok();
}

Status MsckfState::augmentClone(CloneId id, const Eigen::Isometry3d& T_C0toI) {
  return augmentClone(id, T_C0toI, {imu_.get()}, cloneJacobian(imu_->value, T_C0toI));
}

Status MsckfState::augmentClone(CloneId id, const Eigen::Isometry3d& T_C0toI,
                                const VariableList& from, const Eigen::MatrixXd& J) {
  if (!initialized_) return makeError(kWhere, "augmentClone: state not initialized");
  if (!clones_.empty() && id <= clones_.back()->value.id) {
    return makeError(kWhere, "augmentClone: clone id " + std::to_string(id) +
                                 " is not after the newest clone " +
                                 std::to_string(clones_.back()->value.id));
  }
  // `from` leads the state, so its rows are P's first k.
  int k = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    if (i >= cov_.variables().size() || from[i] != cov_.variables()[i] ||
        (i > 0 && i > added_.size())) {
      return makeError(kWhere,
                       "augmentClone: J must be over the IMU and the first added variables");
    }
    k += from[i]->dim();
  }
  if (J.rows() != kCloneErrorDim || J.cols() != k) {
    return makeError(kWhere, "augmentClone: J does not match its variables");
  }
  CloneState c;
  c.id = id;
  c.t_ns = imu_->value.t_ns;
  cameraPoseFromImu(imu_->value, T_C0toI, &c.q_GtoC0, &c.p_C0inG);
  c.q_GtoC0_null = c.q_GtoC0;
  c.p_C0inG_null = c.p_C0inG;

  const Eigen::MatrixXd JP = J * cov_.matrix().topRows(k);  // 6 × n
  const Mat6 JPJt = JP.leftCols(k) * J.transpose();
  auto clone = std::make_unique<CloneVariable>(c);
  DSVIO_RETURN_IF_ERROR(
      cov_.insert(clone.get(), cov_.variables().size(), JP, 0.5 * (JPJt + JPJt.transpose())));
  clones_.push_back(std::move(clone));
  listClones();
  return Status::ok();
}

Status MsckfState::removeClone(CloneId id) {
  const auto it = std::find_if(clones_.begin(), clones_.end(),
                               [id](const auto& c) { return c->value.id == id; });
  if (it == clones_.end()) {
    return makeError(kWhere, "removeClone: unknown clone " + std::to_string(id));
  }
  DSVIO_RETURN_IF_ERROR(cov_.remove(it->get()));
  clones_.erase(it);
  listClones();
  return Status::ok();
}

void MsckfState::moveCloneNulls(
    const std::function<void(QuatJpl* q_GtoC0_null, Eigen::Vector3d* p_C0inG_null)>& move) {
  for (auto& c : clones_) move(&c->value.q_GtoC0_null, &c->value.p_C0inG_null);
}

Eigen::MatrixXd MsckfState::covarianceColumns(const VariableList& vars) const {
  return cov_.columns(vars);
}

Mat6 MsckfState::imuPoseCovariance() const {
  const Eigen::MatrixXd& P = cov_.matrix();
  Mat6 C;
  C.topLeftCorner<3, 3>() = P.block<3, 3>(kOffTheta, kOffTheta);
  C.topRightCorner<3, 3>() = P.block<3, 3>(kOffTheta, kOffP);
  C.bottomLeftCorner<3, 3>() = P.block<3, 3>(kOffP, kOffTheta);
  C.bottomRightCorner<3, 3>() = P.block<3, 3>(kOffP, kOffP);
  return C;
}

Eigen::Matrix3d MsckfState::velocityCovariance() const {
  return cov_.matrix().block<3, 3>(kOffV, kOffV);
}

bool MsckfState::finite() const {
  for (const StateVariable* v : cov_.variables()) {
    if (!v->finite()) return false;
  }
  return true;
}

Status MsckfState::ekfUpdate(const VariableList& vars, const Eigen::MatrixXd& H,
                             const Eigen::VectorXd& r, const Eigen::MatrixXd& R) {
  if (!initialized_) return makeError(kWhere, "ekfUpdate: state not initialized");
  DSVIO_RETURN_IF_ERROR(cov_.update(vars, H, r, R));
  afterCorrection();
  return Status::ok();
}

Status MsckfState::ekfUpdate(const VariableList& vars, const Eigen::MatrixXd& H,
                             const Eigen::VectorXd& r, double sigma2) {
  if (!initialized_) return makeError(kWhere, "ekfUpdate: state not initialized");
  DSVIO_RETURN_IF_ERROR(cov_.update(vars, H, r, sigma2));
  afterCorrection();
  return Status::ok();
}

void MsckfState::afterCorrection() {
  for (const Added& a : added_) {
    if (a.after_correction) a.after_correction(*this);
  }
}

}  // namespace dsvio::estimator
