// The one finite-difference helper every Jacobian test uses (Basalt's idea): central differences
// of f around x, with an optional custom perturbation (e.g. a rotation's right/left increment).
#pragma once

#include <Eigen/Core>
#include <functional>

namespace dsvio::test {

// J(:, i) ≈ (f(x ⊞ h e_i) - f(x ⊞ -h e_i)) / 2h, with ⊞ = plus (default: vector addition).
template <int Rows, int Cols, typename X>
Eigen::Matrix<double, Rows, Cols> numericJacobian(
    const std::function<Eigen::Matrix<double, Rows, 1>(const X&)>& f, const X& x,
    const std::function<X(const X&, const Eigen::Matrix<double, Cols, 1>&)>& plus,
    double h = 1e-6) {
  const int cols = Cols;
  Eigen::Matrix<double, Rows, Cols> J;
  for (int i = 0; i < cols; ++i) {
    Eigen::Matrix<double, Cols, 1> d = Eigen::Matrix<double, Cols, 1>::Zero();
    d(i) = h;
    const Eigen::Matrix<double, Rows, 1> fp = f(plus(x, d));
    d(i) = -h;
    const Eigen::Matrix<double, Rows, 1> fm = f(plus(x, d));
    J.col(i) = (fp - fm) / (2.0 * h);
  }
  return J;
}

// Vector-space version: x is an Eigen column vector.
template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> numericJacobian(
    const std::function<Eigen::Matrix<double, Rows, 1>(const Eigen::Matrix<double, Cols, 1>&)>& f,
    const Eigen::Matrix<double, Cols, 1>& x, double h = 1e-6) {
  using V = Eigen::Matrix<double, Cols, 1>;
  return numericJacobian<Rows, Cols, V>(
      f, x, [](const V& a, const V& d) -> V { return a + d; }, h);
}

}  // namespace dsvio::test

// EXPECT that two matrices agree to an absolute tolerance, printing both on failure.
#define EXPECT_MATRIX_NEAR(A, B, tol)                                                      \
  do {                                                                                     \
    const Eigen::MatrixXd a_ = (A), b_ = (B);                                              \
    ASSERT_EQ(a_.rows(), b_.rows());                                                       \
    ASSERT_EQ(a_.cols(), b_.cols());                                                       \
    EXPECT_LE((a_ - b_).cwiseAbs().maxCoeff(), (tol)) << "A =\n" << a_ << "\nB =\n" << b_; \
  } while (0)
