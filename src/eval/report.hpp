// The figures of one evaluation, as JSON (the `dsvio eval --json` file) and as a short text table
// (what `dsvio eval` prints).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/align.hpp"
#include "eval/metrics.hpp"

namespace dsvio::eval {

struct EvalReport {
  AlignMode align = AlignMode::kSe3;
  double scale = 1.0;  // estimate -> ground truth scale (1 unless sim3)
  size_t estimate_poses = 0;
  size_t groundtruth_poses = 0;
  size_t matched = 0;
  double ate_rmse_m = 0.0;
  double ate_mean_m = 0.0;
  double ate_median_m = 0.0;
  double ate_max_m = 0.0;
  double rot_rmse_deg = 0.0;
  double tilt_rmse_deg = 0.0;  // before alignment (tiltRmseDeg)
  std::vector<RpeSegment> rpe;

  // Keys: ate_rmse_m, ate_mean_m, ate_median_m, ate_max_m, rot_rmse_deg, tilt_rmse_deg, rpe (array
  // of {segment_m, count, trans_rmse_m, trans_mean_m, trans_median_m, trans_pct, rot_rmse_deg}),
  // matched, align, scale (sim3 only), estimate_poses, groundtruth_poses.
  nlohmann::json toJson() const;
};

// A few lines: counts, ATE figures, one RPE row per segment length.
std::string formatReportTable(const EvalReport& report);

}  // namespace dsvio::eval
