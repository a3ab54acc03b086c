// Trajectory error metrics on associated (and usually aligned) pose pairs.
//
// ATE: per pair the position error |p_gt − p_est| [m] and rotation error angle(R_gt^T R_est) [deg].
//
// RPE over distance segments, following evo's and rpg_trajectory_evaluation's convention: for each
// start pair i, j is the first pair whose ground-truth path length from i is at least d metres.
// With relative motions Q = T_gt,i⁻¹·T_gt,j and P = T_est,i⁻¹·T_est,j the error is E = Q⁻¹·P;
// translation error = |t_P − t_Q| (norm of E's translation, in metres; = rpg's norm since rotating
// does not change it), rotation error = angle(R_E) [deg], percentage = translation error / d · 100.
// Computed on the aligned estimate, a sim3 scale thus scales the estimate's relative translations
// (as rpg does). Start poses whose remaining path is shorter than d contribute nothing.
#pragma once

#include <cstddef>
#include <vector>

#include "eval/associate.hpp"

namespace dsvio::eval {

struct ErrorStats {
  size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;  // mean of the two middle values for an even count
  double max = 0.0;
};

// Statistics of a list of non-negative errors (all zero for an empty list).
ErrorStats computeStats(std::vector<double> errors);

struct AteResult {
  ErrorStats position_m;
  double rot_rmse_deg = 0.0;
  std::vector<double> position_errors_m;  // per pair, for plots
  std::vector<double> rotation_errors_deg;
};

AteResult computeAte(const std::vector<PosePair>& aligned_pairs);

// Roll and pitch error without any alignment: per pair the angle between the world's up axis
// as the true and as the estimated body frame see it (R_gtᵀ e_z against R_estᵀ e_z), RMS in
// degrees. Unchanged by any translation and yaw between the two world frames, so unlike the
// rotation error after se3 it holds no tilt of the fitted alignment (which a short or level
// path lets millimetres of position error set). Both world frames' z must be along gravity,
// as a VIO's is; a ground-truth frame that is not level (a motion-capture room's, by a fraction
// of a degree) adds its tilt to every pose's figure, where se3 alignment would remove it.
double tiltRmseDeg(const std::vector<PosePair>& pairs);

struct RpeSegment {
  double segment_m = 0.0;
  size_t count = 0;  // number of (i, j) comparisons
  double trans_rmse_m = 0.0;
  double trans_mean_m = 0.0;
  double trans_median_m = 0.0;
  double trans_pct = 0.0;  // mean translation error in % of segment_m
  double rot_rmse_deg = 0.0;
};

// Ground-truth path length of the pairs (sum of consecutive position distances) [m].
double groundTruthPathLength(const std::vector<PosePair>& pairs);

// 1, 2, 5, 10 m where the path holds at least one full segment; when it holds none, 10/20/30/40 %
// of its length. Empty for a path of zero length.
std::vector<double> defaultRpeSegments(double path_length_m);

// One entry per requested segment length, in the given order (count 0 when nothing fits).
std::vector<RpeSegment> computeRpe(const std::vector<PosePair>& aligned_pairs,
                                   const std::vector<double>& segments_m);

}  // namespace dsvio::eval
