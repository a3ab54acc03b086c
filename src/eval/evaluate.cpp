#include "eval/evaluate.hpp"

namespace dsvio::eval {

Expected<EvalResult> evaluate(const std::vector<StampedPose>& estimate,
                              const std::vector<StampedPose>& groundtruth,
                              const EvalOptions& options) {
  auto pairs = associate(estimate, groundtruth, options.association);
  if (!pairs) return pairs.error();
  auto S = computeAlignment(*pairs, options.alignment);
  if (!S) return S.error();

  EvalResult r;
  r.alignment = *S;
  r.aligned = applyAlignment(*pairs, *S);
  const AteResult ate = computeAte(r.aligned);
  const std::vector<double> segments = options.rpe_segments_m.empty()
                                           ? defaultRpeSegments(groundTruthPathLength(r.aligned))
                                           : options.rpe_segments_m;

  EvalReport& rep = r.report;
  rep.align = options.alignment.mode;
  rep.scale = S->s;
  rep.estimate_poses = estimate.size();
  rep.groundtruth_poses = groundtruth.size();
  rep.matched = r.aligned.size();
  rep.ate_rmse_m = ate.position_m.rmse;
  rep.ate_mean_m = ate.position_m.mean;
  rep.ate_median_m = ate.position_m.median;
  rep.ate_max_m = ate.position_m.max;
  rep.rot_rmse_deg = ate.rot_rmse_deg;
  rep.tilt_rmse_deg = tiltRmseDeg(*pairs);
  rep.rpe = computeRpe(r.aligned, segments);
  return r;
}

}  // namespace dsvio::eval
