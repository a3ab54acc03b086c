#include "estimator/filter/health.hpp"

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

namespace dsvio::estimator {
namespace {

// Rounding in long runs leaves eigenvalues of about -1e-14 in the correlation matrix's dependent
// directions; a real loss of semidefiniteness is far larger.
constexpr double kCorrelationEigenTolerance = 1e-9;

HealthReport fail(HealthIssue issue, std::string message, double pos_std = 0.0) {
  HealthReport r;
  r.issue = issue;
  r.message = std::move(message);
  r.position_std_m = pos_std;
  return r;
}

}  // namespace

const char* toString(HealthIssue issue) {
  switch (issue) {
    case HealthIssue::kNone:
      return "healthy";
    case HealthIssue::kNonFiniteState:
      return "non-finite state";
    case HealthIssue::kNonFiniteCovariance:
      return "non-finite covariance";
    case HealthIssue::kCovarianceNotPd:
      return "covariance not positive semidefinite";
    case HealthIssue::kPositionUncertain:
      return "position uncertainty too large";
    case HealthIssue::kStarved:
      return "no visual updates";
  }
  return "unknown";
}

HealthReport checkHealth(const MsckfState& state, const HealthConfig& config,
                         int frames_without_update, bool test_definiteness) {
  if (!state.initialized()) return fail(HealthIssue::kNonFiniteState, "not initialized");
  if (!state.finite()) return fail(HealthIssue::kNonFiniteState, "non-finite state estimate");
  const Eigen::MatrixXd& P = state.covariance();
  if (!P.allFinite()) return fail(HealthIssue::kNonFiniteCovariance, "non-finite covariance");
  const double scale = std::max(1e-300, P.diagonal().cwiseAbs().maxCoeff());
  const double min_variance = P.diagonal().minCoeff();
  // One pass over the strict lower triangle: the asymmetry and the largest correlation (a
  // correlation beyond ±(1 + ε) is a 2 × 2 minor with an eigenvalue below -ε).
  const int n = static_cast<int>(P.rows());
  const Eigen::VectorXd inv_sd = P.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  double asym = 0.0;
  double max_correlation = 0.0;
  for (int j = 0; j < n; ++j) {
    for (int i = j + 1; i < n; ++i) {
      asym = std::max(asym, std::abs(P(i, j) - P(j, i)));
      max_correlation = std::max(max_correlation, std::abs(P(i, j)) * inv_sd(i) * inv_sd(j));
    }
  }
  if (asym > 1e-9 * scale || min_variance <= 0.0) {
    return fail(HealthIssue::kCovarianceNotPd,
                fmt::format("covariance is not symmetric positive semidefinite (asym {:.2e}, "
                            "min variance {:.2e}, scale {:.2e})",
                            asym, min_variance, scale));
  }
  // Right after augmentation P is only semidefinite (a clone is a function of the IMU state and
  // the calibration). The pivots of an LDLᵀ of such a matrix are not a usable test: after a pivot
  // that should be zero comes out as rounding, the later ones are divided by it, and with the
  // calibration states' small variances (s², rad²) they came out near -1e-10 on real runs whose
  // smallest eigenvalue was -3e-20. So test the correlation matrix C = D^-1/2 P D^-1/2 (unit
  // diagonal, unit-free): C + ε I is positive definite, which Cholesky decides stably, exactly
  // when no eigenvalue of C is below -ε.
  const bool indefinite = [&] {
    if (max_correlation > 1.0 + kCorrelationEigenTolerance) return true;
    if (!test_definiteness) return false;
    Eigen::MatrixXd C = inv_sd.asDiagonal() * P * inv_sd.asDiagonal();
    C.diagonal().array() += kCorrelationEigenTolerance;
    return Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>>(C).info() != Eigen::Success;
  }();
  if (indefinite) {
    return fail(HealthIssue::kCovarianceNotPd,
                fmt::format("covariance is not positive semidefinite (its correlation matrix has "
                            "an eigenvalue below -{:.0e}; scale {:.2e})",
                            kCorrelationEigenTolerance, scale));
  }
  const Eigen::Matrix3d P_pos = state.imuPoseCovariance().bottomRightCorner<3, 3>();
  const double pos_std = std::sqrt(std::max(
      0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P_pos).eigenvalues().maxCoeff()));
  if (pos_std > config.max_position_std_m) {
    return fail(
        HealthIssue::kPositionUncertain,
        fmt::format("position std {:.3f} m above {:.3f} m", pos_std, config.max_position_std_m),
        pos_std);
  }
  if (config.max_frames_without_update > 0 &&
      frames_without_update > config.max_frames_without_update) {
    return fail(HealthIssue::kStarved,
                fmt::format("{} frames without a visual update", frames_without_update), pos_std);
  }
  HealthReport ok;
  ok.position_std_m = pos_std;
  return ok;
}

}  // namespace dsvio::estimator
