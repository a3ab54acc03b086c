#include "estimator/state/msckf_state.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "estimator/state/block_gather.hpp"
#include "estimator/state/calib_jacobians.hpp"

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
  imu_ = imu;
  imu_.q_GtoI = jplNormalize(imu.q_GtoI);
  imu_null_ = nullOf(imu_);
  clones_.clear();
  landmarks_.clear();
  calib_time_ = calib_extrinsics_ = false;
  calib_.dt_s = 0.0;
  P_ = P_sym;
  initialized_ = true;
  return Status::ok();
}

const CloneState* MsckfState::findClone(CloneId id) const {
  for (const CloneState& c : clones_) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

void MsckfState::propagate(const ImuState& new_imu, const Mat15& Phi, const Mat15& Q) {
  imu_ = new_imu;
  imu_null_ = nullOf(new_imu);
  const int n = dim();
  const Mat15 P_II = P_.topLeftCorner<kImuErrorDim, kImuErrorDim>();
  P_.topLeftCorner<kImuErrorDim, kImuErrorDim>() = Phi * P_II * Phi.transpose() + Q;
  if (n > kImuErrorDim) {
    const int nc = n - kImuErrorDim;
    const Eigen::MatrixXd P_IC = Phi * P_.topRightCorner(kImuErrorDim, nc);
    P_.topRightCorner(kImuErrorDim, nc) = P_IC;
    P_.bottomLeftCorner(nc, kImuErrorDim) = P_IC.transpose();
  }
  // Keep P exactly symmetric (Φ P Φᵀ rounding).
  const Mat15 P_II_new = P_.topLeftCorner<kImuErrorDim, kImuErrorDim>();
  P_.topLeftCorner<kImuErrorDim, kImuErrorDim>() = 0.5 * (P_II_new + P_II_new.transpose());
}

Status MsckfState::setCalibration(const CalibState& mean, bool estimate_time,
                                  bool estimate_extrinsics, const Eigen::MatrixXd& P_calib) {
  if (!initialized_) return makeError(kWhere, "setCalibration: state not initialized");
  if (!clones_.empty() || !landmarks_.empty() || calibDim() != 0) {
    return makeError(kWhere, "setCalibration: only right after initialize");
  }
  const int d =
      (estimate_time ? kCalibTimeDim : 0) + (estimate_extrinsics ? kCalibExtrinsicDim : 0);
  if (P_calib.rows() != d || P_calib.cols() != d || !P_calib.allFinite() ||
      !mean.q_ItoC0.allFinite() || !mean.p_C0inI.allFinite() || !std::isfinite(mean.dt_s)) {
    return makeError(kWhere, "setCalibration: non-finite mean or covariance of the wrong size");
  }
  if (d > 0 && Eigen::LLT<Eigen::MatrixXd>(P_calib).info() != Eigen::Success) {
    return makeError(kWhere, "setCalibration: prior covariance is not positive definite");
  }
  calib_ = mean;
  calib_.q_ItoC0 = jplNormalize(mean.q_ItoC0);
  calib_time_ = estimate_time;
  calib_extrinsics_ = estimate_extrinsics;
  P_.conservativeResize(kImuErrorDim + d, kImuErrorDim + d);
  P_.rightCols(d).setZero();
  P_.bottomRows(d).setZero();
  P_.bottomRightCorner(d, d) = 0.5 * (P_calib + P_calib.transpose());
  return Status::ok();
}

void MsckfState::dropTimeShift() {
  if (!calib_time_) return;
  const int off = kImuErrorDim;
  const int n = dim();
  const int tail = n - off - 1;
  Eigen::MatrixXd P_new(n - 1, n - 1);
  P_new.topLeftCorner(off, off) = P_.topLeftCorner(off, off);
  P_new.topRightCorner(off, tail) = P_.topRightCorner(off, tail);
  P_new.bottomLeftCorner(tail, off) = P_.bottomLeftCorner(tail, off);
  P_new.bottomRightCorner(tail, tail) = P_.bottomRightCorner(tail, tail);
  P_.swap(P_new);
  calib_time_ = false;
  calib_.dt_s = 0.0;
}

Status MsckfState::augmentClone(CloneId id, const Eigen::Isometry3d& T_C0toI) {
  if (calibDim() != 0) {
    return makeError(kWhere, "augmentClone: with calibration states use augmentClone(id, w)");
  }
  return augmentWith(id, T_C0toI, cloneJacobian(imu_, T_C0toI));
}

Status MsckfState::augmentClone(CloneId id, const Eigen::Vector3d& w_IinI) {
  const CloneJacobians Jc = cloneJacobians(imu_, calib_, w_IinI);
  Eigen::MatrixXd J(kCloneErrorDim, landmarkOffset0());
  J.leftCols<kImuErrorDim>() = Jc.imu;
  int c = kImuErrorDim;
  if (calib_time_) J.col(c++) = Jc.time;
  if (calib_extrinsics_) J.middleCols<kCalibExtrinsicDim>(c) = Jc.extrinsic;
  return augmentWith(id, calib_.T_C0toI(), J);
}

Status MsckfState::augmentWith(CloneId id, const Eigen::Isometry3d& T_C0toI,
                               const Eigen::MatrixXd& J) {
  if (!initialized_) return makeError(kWhere, "augmentClone: state not initialized");
  if (!clones_.empty() && id <= clones_.back().id) {
    return makeError(kWhere, "augmentClone: clone id " + std::to_string(id) +
                                 " is not after the newest clone " +
                                 std::to_string(clones_.back().id));
  }
  CloneState c;
  c.id = id;
  c.t_ns = imu_.t_ns;
  cameraPoseFromImu(imu_, T_C0toI, &c.q_GtoC0, &c.p_C0inG);
  c.q_GtoC0_null = c.q_GtoC0;
  c.p_C0inG_null = c.p_C0inG;

  const int k = landmarkOffset0();
  const int n = dim();
  const Eigen::MatrixXd JP = J * P_.topRows(k);  // 6 × n
  const Mat6 JPJt = JP.leftCols(k) * J.transpose();
  P_.conservativeResize(n + kCloneErrorDim, n + kCloneErrorDim);
  P_.block(n, 0, kCloneErrorDim, n) = JP;
  P_.block(0, n, n, kCloneErrorDim) = JP.transpose();
  P_.block<kCloneErrorDim, kCloneErrorDim>(n, n) = 0.5 * (JPJt + JPJt.transpose());
  clones_.push_back(c);
  return Status::ok();
}

Status MsckfState::removeClone(CloneId id) {
  const int off = offsetOf(StateBlock::clone(id));
  if (off < 0) return makeError(kWhere, "removeClone: unknown clone " + std::to_string(id));
  P_ = withoutBlock(P_, off, kCloneErrorDim);
  for (auto it = clones_.begin(); it != clones_.end(); ++it) {
    if (it->id == id) {
      clones_.erase(it);
      break;
    }
  }
  return Status::ok();
}

int MsckfState::offsetOf(const StateBlock& block) const {
  switch (block.kind) {
    case StateBlock::Kind::kImu:
      return 0;
    case StateBlock::Kind::kCalibTime:
      return calib_time_ ? kImuErrorDim : -1;
    case StateBlock::Kind::kCalibExtrinsic:
      return calib_extrinsics_ ? kImuErrorDim + (calib_time_ ? kCalibTimeDim : 0) : -1;
    case StateBlock::Kind::kLandmark:
      for (size_t i = 0; i < landmarks_.size(); ++i) {
        if (landmarks_[i].id == block.clone_id) {
          return landmarkOffset0() + kLandmarkErrorDim * static_cast<int>(i);
        }
      }
      return -1;
    case StateBlock::Kind::kClone:
      break;
  }
  for (size_t i = 0; i < clones_.size(); ++i) {
    if (clones_[i].id == block.clone_id) {
      return cloneOffset0() + kCloneErrorDim * static_cast<int>(i);
    }
  }
  return -1;
}

Status MsckfState::blockOffsets(const std::vector<StateBlock>& blocks, std::vector<int>* offsets,
                                int* total_dim) const {
  offsets->clear();
  *total_dim = 0;
  for (const StateBlock& b : blocks) {
    const int off = offsetOf(b);
    if (off < 0) {
      return makeError(kWhere, "unknown state block (clone " + std::to_string(b.clone_id) + ")");
    }
    offsets->push_back(off);
    *total_dim += b.dim();
  }
  return Status::ok();
}

Eigen::MatrixXd MsckfState::marginalCovariance(const std::vector<StateBlock>& blocks) const {
  std::vector<int> offsets;
  int m = 0;
  if (!blockOffsets(blocks, &offsets, &m).isOk()) return Eigen::MatrixXd();
  std::vector<int> dims;
  for (const StateBlock& b : blocks) dims.push_back(b.dim());
  Eigen::MatrixXd out(m, m);
  int r = 0;
  for (size_t i = 0; i < blocks.size(); ++i) {
    int c = 0;
    for (size_t j = 0; j < blocks.size(); ++j) {
      out.block(r, c, dims[i], dims[j]) = P_.block(offsets[i], offsets[j], dims[i], dims[j]);
      c += dims[j];
    }
    r += dims[i];
  }
  return out;
}

Mat6 MsckfState::imuPoseCovariance() const {
  Mat6 C;
  C.topLeftCorner<3, 3>() = P_.block<3, 3>(kOffTheta, kOffTheta);
  C.topRightCorner<3, 3>() = P_.block<3, 3>(kOffTheta, kOffP);
  C.bottomLeftCorner<3, 3>() = P_.block<3, 3>(kOffP, kOffTheta);
  C.bottomRightCorner<3, 3>() = P_.block<3, 3>(kOffP, kOffP);
  return C;
}

Eigen::Matrix3d MsckfState::velocityCovariance() const { return P_.block<3, 3>(kOffV, kOffV); }

Status MsckfState::ekfUpdate(const std::vector<StateBlock>& blocks, const Eigen::MatrixXd& H,
                             const Eigen::VectorXd& r, const Eigen::MatrixXd& R) {
  if (!initialized_) return makeError(kWhere, "ekfUpdate: state not initialized");
  std::vector<int> offsets;
  int m = 0;
  DSVIO_RETURN_IF_ERROR(blockOffsets(blocks, &offsets, &m));
  const int d = static_cast<int>(r.size());
  if (H.cols() != m || H.rows() != d || R.rows() != d || R.cols() != d) {
    return makeError(kWhere, "ekfUpdate: H " + std::to_string(H.rows()) + "x" +
                                 std::to_string(H.cols()) + ", r " + std::to_string(d) +
                                 ", blocks " + std::to_string(m) + " do not match");
  }
  if (d == 0) return Status::ok();
  if (!H.allFinite() || !r.allFinite() || !R.allFinite()) {
    return makeError(kWhere, "ekfUpdate: non-finite Jacobian, residual or noise");
  }
  const Eigen::MatrixXd P_xB = gatherCols(P_, offsets, blocks, m);  // n × m
  const Eigen::MatrixXd P_BB = gatherRows(P_xB, offsets, blocks, m);
  const Eigen::MatrixXd HP = H * P_xB.transpose();  // d × n  (= H P_Bx)
  Eigen::MatrixXd S = gatherCols(HP, offsets, blocks, m) * H.transpose() + R;
  S = 0.5 * (S + S.transpose());
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) {
    return makeError(kWhere, "ekfUpdate: innovation covariance is not positive definite");
  }
  const Eigen::MatrixXd K = llt.solve(HP).transpose();  // n × d
  const Eigen::VectorXd dx = K * r;
  if (!dx.allFinite()) return makeError(kWhere, "ekfUpdate: non-finite correction");

  // Joseph form with A = I - K H_full, H_full nonzero only on the block columns:
  // P1 = A P = P - K (H P_Bx);  P2 = P1 Aᵀ = P1 - (P1_xB Hᵀ) Kᵀ;  P = P2 + K R Kᵀ.
  Eigen::MatrixXd P1 = P_;
  P1.noalias() -= K * HP;
  const Eigen::MatrixXd P1H = gatherCols(P1, offsets, blocks, m) * H.transpose();  // n × d
  P1.noalias() -= P1H * K.transpose();
  P1.noalias() += K * R * K.transpose();
  P_ = 0.5 * (P1 + P1.transpose());
  applyCorrection(dx);
  return Status::ok();
}

void MsckfState::applyCorrection(const Eigen::VectorXd& dx) {
  imu_.q_GtoI = jplMultiply(jplFromSmallAngle(dx.segment<3>(kOffTheta)), imu_.q_GtoI);  // δq ⊗ q̂
  imu_.b_g += dx.segment<3>(kOffBg);
  imu_.v_IinG += dx.segment<3>(kOffV);
  imu_.b_a += dx.segment<3>(kOffBa);
  imu_.p_IinG += dx.segment<3>(kOffP);
  int c = kImuErrorDim;
  if (calib_time_) calib_.dt_s += dx(c++);
  if (calib_extrinsics_) {
    const CalibState before = calib_;
    calib_.q_ItoC0 = jplMultiply(jplFromSmallAngle(dx.segment<3>(c)), calib_.q_ItoC0);
    calib_.p_C0inI += dx.segment<3>(c + 3);
    if (rebase_clone_nulls_) rebaseCloneNulls(before, calib_, &clones_);
  }
  for (size_t i = 0; i < landmarks_.size(); ++i) {
    landmarks_[i].p_FinG +=
        dx.segment<3>(landmarkOffset0() + kLandmarkErrorDim * static_cast<int>(i));
  }
  for (size_t i = 0; i < clones_.size(); ++i) {
    const int off = cloneOffset0() + kCloneErrorDim * static_cast<int>(i);
    clones_[i].q_GtoC0 = jplMultiply(jplFromSmallAngle(dx.segment<3>(off)), clones_[i].q_GtoC0);
    clones_[i].p_C0inG += dx.segment<3>(off + 3);
  }
}

}  // namespace dsvio::estimator
