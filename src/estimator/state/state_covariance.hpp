// The covariance of the filter's error state, and the one place that knows where each variable
// sits in it (OpenVINS' StateHelper idea, our own form). Variables (state_variable.hpp) are kept
// in order; each one's offset is the sum of the dimensions before it and is updated whenever a
// variable is inserted or removed. Updaters hand in a Jacobian over a short list of variables and
// never see an index; the covariance knows no kinds of state.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/status.hpp"
#include "estimator/state/state_variable.hpp"

namespace dsvio::estimator {

class StateCovariance {
 public:
  // No variables.
  void clear();
  // One variable with covariance P (dim × dim, symmetric).
  void reset(StateVariable* first, const Eigen::MatrixXd& P);

  int dim() const { return static_cast<int>(P_.rows()); }
  const Eigen::MatrixXd& matrix() const { return P_; }
  const std::vector<StateVariable*>& variables() const { return order_; }
  bool holds(const StateVariable* v) const;

  // Inserts v before variables()[at] (at == variables().size(): appends), with its covariance
  // with the current state `cross` (v.dim() × dim(), in the current order) and its own `self`.
  Status insert(StateVariable* v, size_t at, const Eigen::MatrixXd& cross,
                const Eigen::MatrixXd& self);
  // Marginalizes v: drops its rows and columns.
  Status remove(const StateVariable* v);

  // Propagation of the first variable with a fixed-size Φ (N × N) and Q:
  // P_00 <- Φ P_00 Φᵀ + Q (exactly symmetric), P_0x <- Φ P_0x.
  template <int N>
  void propagateFirst(const Eigen::Matrix<double, N, N>& Phi, const Eigen::Matrix<double, N, N>& Q);

  // Covariance of the listed variables, stacked in the given order (empty when one is not held).
  Eigen::MatrixXd marginal(const VariableList& vars) const;
  // P[:, vars] (dim() × their summed dimension), stacked in the given order (empty likewise).
  Eigen::MatrixXd columns(const VariableList& vars) const;

  // EKF update with r ≈ H [x̃_v1; x̃_v2; ...] + n, n ~ N(0, R), H's columns over `vars` in that
  // order. Joseph form P <- (I-KH) P (I-KH)ᵀ + K R Kᵀ, evaluated in O(n² rows) using the sparsity
  // of H, then symmetrized; every variable gets its part of the correction. Errors (state
  // unchanged) on size mismatch, variables not held, S not PD or a non-finite correction.
  Status update(const VariableList& vars, const Eigen::MatrixXd& H, const Eigen::VectorXd& r,
                const Eigen::MatrixXd& R);
  // The same with R = sigma2 · I, as P - K S Kᵀ (state_covariance_isotropic.cpp).
  Status update(const VariableList& vars, const Eigen::MatrixXd& H, const Eigen::VectorXd& r,
                double sigma2);

 private:
  // Offsets of `vars` and their summed dimension; an error when one is not held.
  Status offsetsOf(const VariableList& vars, std::vector<int>* offsets, int* total_dim) const;
  void reindex();
  void applyCorrection(const Eigen::VectorXd& dx);

  std::vector<StateVariable*> order_;
  Eigen::MatrixXd P_;
};

template <int N>
void StateCovariance::propagateFirst(const Eigen::Matrix<double, N, N>& Phi,
                                     const Eigen::Matrix<double, N, N>& Q) {
  using MatN = Eigen::Matrix<double, N, N>;
  const int n = dim();
  const MatN P_00 = P_.topLeftCorner<N, N>();
  P_.topLeftCorner<N, N>() = Phi * P_00 * Phi.transpose() + Q;
  if (n > N) {
    // Φ P_0x by 3 × 3 blocks: an IMU error state's Φ is mostly zero and identity blocks (the
    // biases' rows, the velocity's and position's own columns), which this skips and adds.
    static_assert(N % 3 == 0, "Φ in 3 × 3 blocks");
    const int nc = n - N;
    const auto P_0x = P_.topRightCorner(N, nc);
    Eigen::Matrix<double, N, Eigen::Dynamic> out(N, nc);
    for (int bi = 0; bi < N / 3; ++bi) {
      auto row = out.template middleRows<3>(3 * bi);
      row.setZero();
      for (int bj = 0; bj < N / 3; ++bj) {
        const Eigen::Matrix3d B = Phi.template block<3, 3>(3 * bi, 3 * bj);
        if (B.isZero(0.0)) continue;
        if (B.isIdentity(0.0)) {
          row += P_0x.template middleRows<3>(3 * bj);
        } else {
          row.noalias() += B * P_0x.template middleRows<3>(3 * bj);
        }
      }
    }
    P_.topRightCorner(N, nc) = out;
    P_.bottomLeftCorner(nc, N) = out.transpose();
  }
  // Keep P exactly symmetric (Φ P Φᵀ rounding).
  const MatN P_00_new = P_.topLeftCorner<N, N>();
  P_.topLeftCorner<N, N>() = 0.5 * (P_00_new + P_00_new.transpose());
}

}  // namespace dsvio::estimator
