#include "estimator/filter/update_budget.hpp"

namespace dsvio::estimator {

DueTracks dueTracks(const FeatureMap& features, CloneId current, int min_track_length,
                    int max_track_length) {
  DueTracks out;
  for (const auto& [id, track] : features.tracks()) {
    const int n = static_cast<int>(track.observations.size());
    if (track.observations.count(current) == 0) {
      if (n >= min_track_length) {
        out.ended.push_back({id, featureRows(n)});
      } else {
        out.too_short.push_back(id);
      }
    } else if (max_track_length > 0 && n >= max_track_length) {
      out.live.push_back({id, featureRows(n)});
    }
  }
  return out;
}

BudgetSplit splitByBudget(const std::vector<DueTrack>& due, int rows_so_far, int max_rows) {
  BudgetSplit out;
  out.rows = rows_so_far;
  bool full = false;
  for (const DueTrack& d : due) {
    full = full || (max_rows > 0 && out.rows + d.rows > max_rows && out.rows > 0);
    if (full) {
      out.wait.push_back(d.id);
    } else {
      out.use.push_back(d.id);
      out.rows += d.rows;
    }
  }
  return out;
}

}  // namespace dsvio::estimator
