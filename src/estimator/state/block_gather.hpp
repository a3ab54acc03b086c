// Rows and columns of the state covariance by block (MsckfState's own helpers; not public API):
// an update over a few blocks reads their rows of P, and marginalizing a block drops its rows and
// columns. Offsets are the blocks' positions in P (MsckfState::blockOffsets).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "estimator/state/msckf_types.hpp"

namespace dsvio::estimator {

// M[:, blocks], stacked in the blocks' order (total: their summed dimension).
inline Eigen::MatrixXd gatherCols(const Eigen::MatrixXd& M, const std::vector<int>& offsets,
                                  const std::vector<StateBlock>& blocks, int total) {
  Eigen::MatrixXd out(M.rows(), total);
  int c = 0;
  for (size_t i = 0; i < blocks.size(); ++i) {
    out.middleCols(c, blocks[i].dim()) = M.middleCols(offsets[i], blocks[i].dim());
    c += blocks[i].dim();
  }
  return out;
}

// M[blocks, :], stacked in the blocks' order.
inline Eigen::MatrixXd gatherRows(const Eigen::MatrixXd& M, const std::vector<int>& offsets,
                                  const std::vector<StateBlock>& blocks, int total) {
  Eigen::MatrixXd out(total, M.cols());
  int r = 0;
  for (size_t i = 0; i < blocks.size(); ++i) {
    out.middleRows(r, blocks[i].dim()) = M.middleRows(offsets[i], blocks[i].dim());
    r += blocks[i].dim();
  }
  return out;
}

// P without rows and columns [off, off + k): a block marginalized.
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
