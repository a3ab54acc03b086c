#include "eval/report.hpp"

#include <cstdio>

namespace dsvio::eval {

nlohmann::json EvalReport::toJson() const {
  nlohmann::json j;
  j["ate_rmse_m"] = ate_rmse_m;
  j["ate_mean_m"] = ate_mean_m;
  j["ate_median_m"] = ate_median_m;
  j["ate_max_m"] = ate_max_m;
  j["rot_rmse_deg"] = rot_rmse_deg;
  j["tilt_rmse_deg"] = tilt_rmse_deg;
  nlohmann::json segments = nlohmann::json::array();
  for (const RpeSegment& s : rpe) {
    segments.push_back({{"segment_m", s.segment_m},
                        {"count", s.count},
                        {"trans_rmse_m", s.trans_rmse_m},
                        {"trans_mean_m", s.trans_mean_m},
                        {"trans_median_m", s.trans_median_m},
                        {"trans_pct", s.trans_pct},
                        {"rot_rmse_deg", s.rot_rmse_deg}});
  }
  j["rpe"] = segments;
  j["matched"] = matched;
  j["align"] = alignModeName(align);
  if (align == AlignMode::kSim3) j["scale"] = scale;
  j["estimate_poses"] = estimate_poses;
  j["groundtruth_poses"] = groundtruth_poses;
  return j;
}

std::string formatReportTable(const EvalReport& r) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof(line), "poses      estimate %zu, ground truth %zu, matched %zu\n",
                r.estimate_poses, r.groundtruth_poses, r.matched);
  out += line;
  std::snprintf(line, sizeof(line), "align      %s", alignModeName(r.align).c_str());
  out += line;
  if (r.align == AlignMode::kSim3) {
    std::snprintf(line, sizeof(line), " (scale %.6f)", r.scale);
    out += line;
  }
  out += "\n";
  std::snprintf(line, sizeof(line),
                "ATE [m]    rmse %.4f  mean %.4f  median %.4f  max %.4f\n"
                "rot [deg]  rmse %.3f\n"
                "tilt [deg] rmse %.3f  (roll and pitch, before alignment)\n",
                r.ate_rmse_m, r.ate_mean_m, r.ate_median_m, r.ate_max_m, r.rot_rmse_deg,
                r.tilt_rmse_deg);
  out += line;
  if (r.rpe.empty()) return out;
  out += "RPE  segment[m]  count  rmse[m]  mean[m]  median[m]  drift[%]  rot[deg]\n";
  for (const RpeSegment& s : r.rpe) {
    std::snprintf(line, sizeof(line), "     %10.2f  %5zu  %7.4f  %7.4f  %9.4f  %8.3f  %8.3f\n",
                  s.segment_m, s.count, s.trans_rmse_m, s.trans_mean_m, s.trans_median_m,
                  s.trans_pct, s.rot_rmse_deg);
    out += line;
  }
  return out;
}

}  // namespace dsvio::eval
