#include "estimator/state/state_covariance.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <string>

#include "estimator/state/covariance_blocks.hpp"

namespace dsvio::estimator {
namespace {

constexpr const char* kWhere = "estimator/state";

}  // namespace

void StateCovariance::clear() {
  for (StateVariable* v : order_) v->offset_ = -1;
  order_.clear();
  P_.resize(0, 0);
}

void StateCovariance::reset(StateVariable* first, const Eigen::MatrixXd& P) {
  clear();
  order_.push_back(first);
  P_ = P;
  reindex();
}

bool StateCovariance::holds(const StateVariable* v) const {
  return std::find(order_.begin(), order_.end(), v) != order_.end();
}

void StateCovariance::reindex() {
  int off = 0;
  for (StateVariable* v : order_) {
    v->offset_ = off;
    off += v->dim();
  }
}

Status StateCovariance::insert(StateVariable* v, size_t at, const Eigen::MatrixXd& cross,
                               const Eigen::MatrixXd& self) {
  const int n = dim();
  const int k = v->dim();
  if (holds(v)) return makeError(kWhere, "insert: the variable is in the state already");
  if (at > order_.size() || cross.rows() != k || cross.cols() != n || self.rows() != k ||
      self.cols() != k) {
    return makeError(kWhere, "insert: covariance blocks of the wrong size");
  }
  const int off = at == order_.size() ? n : order_[at]->offset();
  if (off == n) {  // appending: resize in place
    P_.conservativeResize(n + k, n + k);
    P_.block(n, 0, k, n) = cross;
    P_.block(0, n, n, k) = cross.transpose();
    P_.block(n, n, k, k) = self;
  } else {
    const int tail = n - off;
    Eigen::MatrixXd P_new(n + k, n + k);
    P_new.topLeftCorner(off, off) = P_.topLeftCorner(off, off);
    P_new.block(off, 0, k, off) = cross.leftCols(off);
    P_new.block(0, off, off, k) = cross.leftCols(off).transpose();
    P_new.block(off, off, k, k) = self;
    P_new.topRightCorner(off, tail) = P_.topRightCorner(off, tail);
    P_new.bottomLeftCorner(tail, off) = P_.bottomLeftCorner(tail, off);
    P_new.bottomRightCorner(tail, tail) = P_.bottomRightCorner(tail, tail);
    P_new.block(off, off + k, k, tail) = cross.rightCols(tail);
    P_new.block(off + k, off, tail, k) = cross.rightCols(tail).transpose();
    P_.swap(P_new);
  }
  order_.insert(order_.begin() + static_cast<std::ptrdiff_t>(at), v);
  reindex();
  return Status::ok();
}

Status StateCovariance::remove(const StateVariable* v) {
  const auto it = std::find(order_.begin(), order_.end(), v);
  if (it == order_.end()) return makeError(kWhere, "remove: the variable is not in the state");
  P_ = withoutBlock(P_, v->offset(), v->dim());
  (*it)->offset_ = -1;
  order_.erase(it);
  reindex();
  return Status::ok();
}

Status StateCovariance::offsetsOf(const VariableList& vars, std::vector<int>* offsets,
                                  int* total_dim) const {
  offsets->clear();
  *total_dim = 0;
  for (const StateVariable* v : vars) {
    if (v == nullptr || !v->inState()) {
      return makeError(kWhere, "a variable of the update is not in the state");
    }
    offsets->push_back(v->offset());
    *total_dim += v->dim();
  }
  return Status::ok();
}

Eigen::MatrixXd StateCovariance::marginal(const VariableList& vars) const {
  std::vector<int> offsets;
  int m = 0;
  if (!offsetsOf(vars, &offsets, &m).isOk()) return Eigen::MatrixXd();
  // Variables that follow each other in P as in `vars` (a feature's clones, usually) are copied
  // as one run: a block per pair of runs, not per pair of variables.
  struct Run {
    int in_P, in_out, dim;
  };
  std::vector<Run> runs;
  int at = 0;
  for (size_t i = 0; i < vars.size(); ++i) {
    if (!runs.empty() && runs.back().in_P + runs.back().dim == offsets[i]) {
      runs.back().dim += vars[i]->dim();
    } else {
      runs.push_back({offsets[i], at, vars[i]->dim()});
    }
    at += vars[i]->dim();
  }
  Eigen::MatrixXd out(m, m);
  for (const Run& a : runs) {
    for (const Run& b : runs) {
      out.block(a.in_out, b.in_out, a.dim, b.dim) = P_.block(a.in_P, b.in_P, a.dim, b.dim);
    }
  }
  return out;
}

Eigen::MatrixXd StateCovariance::columns(const VariableList& vars) const {
  std::vector<int> offsets;
  int m = 0;
  if (!offsetsOf(vars, &offsets, &m).isOk()) return Eigen::MatrixXd();
  return gatherCols(P_, offsets, vars, m);
}

Status StateCovariance::update(const VariableList& vars, const Eigen::MatrixXd& H,
                               const Eigen::VectorXd& r, const Eigen::MatrixXd& R) {
  std::vector<int> offsets;
  int m = 0;
  DSVIO_RETURN_IF_ERROR(offsetsOf(vars, &offsets, &m));
  const int d = static_cast<int>(r.size());
  if (H.cols() != m || H.rows() != d || R.rows() != d || R.cols() != d) {
    return makeError(kWhere, "update: H " + std::to_string(H.rows()) + "x" +
                                 std::to_string(H.cols()) + ", r " + std::to_string(d) +
                                 ", variables " + std::to_string(m) + " do not match");
  }
  if (d == 0) return Status::ok();
  if (!H.allFinite() || !r.allFinite() || !R.allFinite()) {
    return makeError(kWhere, "update: non-finite Jacobian, residual or noise");
  }
  const Eigen::MatrixXd P_xB = gatherCols(P_, offsets, vars, m);  // n × m
  const Eigen::MatrixXd HP = H * P_xB.transpose();                // d × n  (= H P_Bx)
  Eigen::MatrixXd S = gatherCols(HP, offsets, vars, m) * H.transpose() + R;
  S = 0.5 * (S + S.transpose());
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) {
    return makeError(kWhere, "update: innovation covariance is not positive definite");
  }
  const Eigen::MatrixXd K = llt.solve(HP).transpose();  // n × d
  const Eigen::VectorXd dx = K * r;
  if (!dx.allFinite()) return makeError(kWhere, "update: non-finite correction");

  // Joseph form with A = I - K H_full, H_full nonzero only on the variables' columns:
  // P1 = A P = P - K (H P_Bx);  P2 = P1 Aᵀ = P1 - (P1_xB Hᵀ) Kᵀ;  P = P2 + K R Kᵀ.
  Eigen::MatrixXd P1 = P_;
  P1.noalias() -= K * HP;
  const Eigen::MatrixXd P1H = gatherCols(P1, offsets, vars, m) * H.transpose();  // n × d
  P1.noalias() -= P1H * K.transpose();
  P1.noalias() += K * R * K.transpose();
  P_ = 0.5 * (P1 + P1.transpose());
  applyCorrection(dx);
  return Status::ok();
}

void StateCovariance::applyCorrection(const Eigen::VectorXd& dx) {
  for (StateVariable* v : order_) v->applyCorrection(dx.segment(v->offset(), v->dim()));
}

}  // namespace dsvio::estimator
