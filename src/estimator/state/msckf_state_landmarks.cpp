// MsckfState's SLAM landmark blocks (landmark_state.hpp): delayed initialization from a
// linearized measurement, marginalization. They sit between the calibration and the clones.
#include <Eigen/LU>
#include <string>

#include "estimator/state/block_gather.hpp"
#include "estimator/state/msckf_state.hpp"

namespace dsvio::estimator {
namespace {

constexpr const char* kWhere = "estimator/msckf_state";

}  // namespace

const LandmarkState* MsckfState::findLandmark(LandmarkId id) const {
  for (const LandmarkState& l : landmarks_) {
    if (l.id == id) return &l;
  }
  return nullptr;
}

Status MsckfState::addLandmark(const LandmarkState& landmark, const std::vector<StateBlock>& blocks,
                               const Eigen::MatrixXd& H_x, const Eigen::Matrix3d& H_f,
                               const Eigen::Vector3d& r, double sigma2) {
  if (!initialized_) return makeError(kWhere, "addLandmark: state not initialized");
  if (findLandmark(landmark.id) != nullptr) {
    return makeError(kWhere, "addLandmark: landmark " + std::to_string(landmark.id) + " exists");
  }
  std::vector<int> offsets;
  int m = 0;
  DSVIO_RETURN_IF_ERROR(blockOffsets(blocks, &offsets, &m));
  if (H_x.rows() != kLandmarkErrorDim || H_x.cols() != m) {
    return makeError(kWhere, "addLandmark: H_x does not match the blocks");
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(H_f);
  if (!lu.isInvertible() || !H_x.allFinite() || !r.allFinite() || !landmark.p_FinG.allFinite()) {
    return makeError(kWhere, "addLandmark: singular H_f or non-finite input");
  }
  const Eigen::Matrix3d Hf_inv = lu.inverse();
  const int n = dim();
  const Eigen::MatrixXd P_xB = gatherCols(P_, offsets, blocks, m);  // P[:, blocks]
  const Eigen::MatrixXd P_BB = gatherRows(P_xB, offsets, blocks, m);
  const Eigen::MatrixXd A = Hf_inv * H_x;              // 3 × m
  const Eigen::MatrixXd P_Fx = -A * P_xB.transpose();  // 3 × n
  Eigen::Matrix3d P_FF = A * P_BB * A.transpose() + sigma2 * Hf_inv * Hf_inv.transpose();
  P_FF = 0.5 * (P_FF + P_FF.transpose());
  if (!P_Fx.allFinite() || !P_FF.allFinite()) {
    return makeError(kWhere, "addLandmark: non-finite covariance");
  }

  // Insert after the existing landmarks (before the clones).
  const int off = cloneOffset0();
  const int k = kLandmarkErrorDim;
  const int tail = n - off;
  Eigen::MatrixXd P_new(n + k, n + k);
  P_new.topLeftCorner(off, off) = P_.topLeftCorner(off, off);
  P_new.block(off, 0, k, off) = P_Fx.leftCols(off);
  P_new.block(0, off, off, k) = P_Fx.leftCols(off).transpose();
  P_new.block(off, off, k, k) = P_FF;
  if (tail > 0) {
    P_new.topRightCorner(off, tail) = P_.topRightCorner(off, tail);
    P_new.bottomLeftCorner(tail, off) = P_.bottomLeftCorner(tail, off);
    P_new.bottomRightCorner(tail, tail) = P_.bottomRightCorner(tail, tail);
    P_new.block(off, off + k, k, tail) = P_Fx.rightCols(tail);
    P_new.block(off + k, off, tail, k) = P_Fx.rightCols(tail).transpose();
  }
  P_.swap(P_new);
  LandmarkState l = landmark;
  l.p_FinG += Hf_inv * r;
  landmarks_.push_back(l);
  return Status::ok();
}

Status MsckfState::removeLandmark(LandmarkId id) {
  const int off = offsetOf(StateBlock::landmark(id));
  if (off < 0) return makeError(kWhere, "removeLandmark: unknown landmark " + std::to_string(id));
  P_ = withoutBlock(P_, off, kLandmarkErrorDim);
  for (auto it = landmarks_.begin(); it != landmarks_.end(); ++it) {
    if (it->id == id) {
      landmarks_.erase(it);
      break;
    }
  }
  return Status::ok();
}

}  // namespace dsvio::estimator
