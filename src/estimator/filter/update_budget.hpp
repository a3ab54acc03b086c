// A bound on the work of one frame's EKF update (the latency tail).
//
// Tracks born together (the first frame's, a re-detected region's) reach max_track_length on the
// same frame, and tracks lost together (a turn, an occlusion) end on the same frame: one update
// then stacks ~1000 rows, and the gating, the stacked QR and the update cost 3-4x a mean frame.
// Ended tracks and live tracks at the length limit can wait (the observations of a clone leaving
// the window cannot): they are taken oldest first (feature id order; ended before live, since
// only an ended track loses observations by waiting) until the frame's row budget is spent. The
// rest stay in the feature map and are due again on the next frame, ahead of younger ones.
// Nothing is lost by waiting: a live track keeps its observations, and an ended track that has
// an observation in a clone leaving the window is used whole with that clone's update (never in
// part). The budget was set on the real clip and replays, where it costs no accuracy
// (docs/cost.md).
#pragma once

#include <vector>

#include "estimator/filter/feature_map.hpp"

namespace dsvio::estimator {

// Rows a feature seen in `observations` stereo frames adds to the update: 4 per observation, less
// 3 for the feature position projected out.
inline int featureRows(int observations) { return 4 * observations - 3; }

struct DueTrack {
  FeatureId id = 0;
  int rows = 0;  // featureRows of its observations
};

// The tracks to be used on the frame of clone `current`, each list in id order.
struct DueTracks {
  std::vector<DueTrack> ended;       // not seen in `current`, min_track_length observations or more
  std::vector<FeatureId> too_short;  // not seen in `current`, fewer (to be dropped)
  std::vector<DueTrack> live;        // seen in `current`, max_track_length or more (0: none)
};
DueTracks dueTracks(const FeatureMap& features, CloneId current, int min_track_length,
                    int max_track_length);

struct BudgetSplit {
  std::vector<FeatureId> use;   // in the order given
  std::vector<FeatureId> wait;  // over the budget
  int rows = 0;                 // rows_so_far plus the rows of `use`
};
// Takes `due` in order while rows_so_far plus their rows stay within max_rows; from the first that
// does not fit on, all wait (strictly oldest first). max_rows <= 0: no budget. When nothing is in
// the update yet, the first track is taken even if it alone exceeds the budget (progress).
BudgetSplit splitByBudget(const std::vector<DueTrack>& due, int rows_so_far, int max_rows);

}  // namespace dsvio::estimator
