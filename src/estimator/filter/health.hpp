// Filter health: is the estimate still usable? Reports non-finite state or covariance, a
// covariance that lost positive definiteness (or symmetry), an exploding position uncertainty,
// and, only when asked for, starvation (too many frames without a visual update: off by default,
// since a filter coasting on the IMU through a vision outage is healthy while its covariance says
// so). The caller (the pipeline) decides to reset and re-initialize; the estimator itself never
// emits a NaN pose.
#pragma once

#include <string>

#include "estimator/state/msckf_state.hpp"

namespace dsvio::estimator {

struct HealthConfig {
  double max_position_std_m = 2.0;    // largest 1σ of the position (largest eigenvalue)
  int max_frames_without_update = 0;  // starvation check; 0: off
  // The pipeline runs the full semidefiniteness test (a Cholesky of the covariance's correlation
  // matrix: most of the check's cost) on every this many-th frame and after a failed update; the
  // frames between test finiteness, symmetry, variances and correlations. 1: every frame.
  int definiteness_every_frames = 4;
};

enum class HealthIssue {
  kNone,
  kNonFiniteState,
  kNonFiniteCovariance,
  kCovarianceNotPd,
  kPositionUncertain,
  kStarved
};
const char* toString(HealthIssue issue);

struct HealthReport {
  HealthIssue issue = HealthIssue::kNone;
  std::string message;  // empty when healthy
  double position_std_m = 0.0;
  bool healthy() const { return issue == HealthIssue::kNone; }
};

// frames_without_update: EstimatorStats::frames_without_update (pass 0 to skip that check).
// test_definiteness false: only the correlations' bound |ρ| ≤ 1 of the semidefiniteness test
// (every 2 × 2 principal minor), not the Cholesky.
HealthReport checkHealth(const MsckfState& state, const HealthConfig& config,
                         int frames_without_update = 0, bool test_definiteness = true);

}  // namespace dsvio::estimator
