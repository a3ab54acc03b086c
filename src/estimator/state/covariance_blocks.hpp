// Rows and columns of a covariance by variable (StateCovariance's own helpers; not public API): an
// update over a few variables reads their rows of P, and marginalizing one drops its rows and
// columns. Offsets are the variables' positions in P.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "estimator/state/state_variable.hpp"

namespace dsvio::estimator {

// M[:, vars], stacked in the variables' order (total: their summed dimension).
inline Eigen::MatrixXd gatherCols(const Eigen::MatrixXd& M, const std::vector<int>& offsets,
                                  const VariableList& vars, int total) {
  Eigen::MatrixXd out(M.rows(), total);
  int c = 0;
  for (size_t i = 0; i < vars.size(); ++i) {
    out.middleCols(c, vars[i]->dim()) = M.middleCols(offsets[i], vars[i]->dim());
    c += vars[i]->dim();
  }
  return out;
}

// M[vars, :], stacked in the variables' order.
inline Eigen::MatrixXd gatherRows(const Eigen::MatrixXd& M, const std::vector<int>& offsets,
                                  const VariableList& vars, int total) {
  Eigen::MatrixXd out(total, M.cols());
  int r = 0;
  for (size_t i = 0; i < vars.size(); ++i) {
    out.middleRows(r, vars[i]->dim()) = M.middleRows(offsets[i], vars[i]->dim());
    r += vars[i]->dim();
  }
  return out;
}

// P without rows and columns [off, off + k): a variable marginalized.
inline Eigen::MatrixXd withoutBlock(const Eigen::MatrixXd& P, int off, int k) {
  const int n = static_cast<int>(P.rows());
  const int tail = n - off - k;
  Eigen::MatrixXd out(n - k, n - k);
  out.topLeftCorner(off, off) = P.topLeftCorner(off, off);
  if (tail > 0) {
    out.topRightCorner(off, tail) = P.topRightCorner(off, tail);
    out.bottomLeftCorner(tail, off) = P.bottomLeftCorner(tail, off);
    out.bottomRightCorner(tail, tail) = P.bottomRightCorner(tail, tail);
  }
  return out;
}

}  // namespace dsvio::estimator
