// The filter's first state taken from a dataset's ground truth (`--init groundtruth`): for
// evaluation only, and reported as such. The state at time t is interpolated between the ground
// truth rows around t (position and velocity linearly, orientation by slerp). A pose-only ground
// truth (8 columns, as the real MH_01 subset) has no velocity: it is the central difference of the
// interpolated positions over ±velocity_half_window_s (one-sided at the ends). Missing biases are
// zero, with the larger "unknown" uncertainty in the covariance.
#pragma once

#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"
#include "estimator/state/msckf_types.hpp"
#include "pipeline/filter_start.hpp"
#include "pipeline/odometry_config.hpp"

namespace dsvio::pipeline {

// The start from the ground truth, and what it had to make up.
struct InitialState : FilterStart {
  bool velocity_from_positions = false;  // differentiated (no velocity column)
  bool biases_known = false;             // from the ground truth (else zero)
};

// Pose (and velocity, biases where present) interpolated at t_ns. Fails when t_ns is outside the
// ground truth's time span or the ground truth has fewer than two rows.
Expected<GroundTruthState> interpolateGroundTruth(const std::vector<GroundTruthState>& gt,
                                                  TimeNs t_ns);

// The initial state at t_ns (ground truth sorted by time, as io reads it).
Expected<InitialState> groundTruthInitialState(const std::vector<GroundTruthState>& gt, TimeNs t_ns,
                                               const GroundTruthInitConfig& config);

}  // namespace dsvio::pipeline
