// The estimator through a span of monocular frames (observations without xy1, as the frontend
// gives when the right camera is lost): on simulated ground truth it stays about as accurate as
// with stereo throughout, and far better than with no visual update over the span.
#include <gtest/gtest.h>

#include <string>

#include "estimator/msckf/msckf_estimator.hpp"
#include "sim_runner.hpp"

namespace dsvio::estimator {
namespace {

// Frames with t in [from_s, to_s) after the first frame: cam0 only, or no features at all.
enum class Outage { kMono, kNoFeatures };
test::SimData withOutage(test::SimData sim, double from_s, double to_s, Outage kind) {
  const TimeNs t0 = sim.frames.front().t_ns;
  for (FeatureMeasurements& f : sim.frames) {
    const double t_s = nsToSec(f.t_ns - t0);
    if (t_s < from_s || t_s >= to_s) continue;
    if (kind == Outage::kNoFeatures) {
      f.features.clear();
      continue;
    }
    for (FeatureObservation& o : f.features) {
      o.has_ray1 = false;
      o.ray1 = Eigen::Vector3d(1e9, -1e9, 1.0);  // never read
    }
  }
  return sim;
}

TEST(MsckfEstimatorMono, MonocularSpanKeepsTheStereoAccuracy) {
  test::SimConfig sc;
  sc.duration_s = 16.0;
  sc.seed = 5;
  const test::SimData stereo = test::simulate(sc);
  const MsckfConfig cfg = test::configFor(stereo);
  const test::RunResult a = test::runOnSim(stereo, cfg, test::smallInitialCovariance(), 0);
  const test::RunResult mono = test::runOnSim(withOutage(stereo, 4.0, 12.0, Outage::kMono), cfg,
                                              test::smallInitialCovariance(), 0);
  const test::RunResult blind = test::runOnSim(withOutage(stereo, 4.0, 12.0, Outage::kNoFeatures),
                                               cfg, test::smallInitialCovariance(), 0);
  RecordProperty("ate_stereo_m", std::to_string(a.ate_rmse_m));
  RecordProperty("ate_mono_span_m", std::to_string(mono.ate_rmse_m));
  RecordProperty("ate_no_features_span_m", std::to_string(blind.ate_rmse_m));
  EXPECT_EQ(mono.failed_frames, 0);
  EXPECT_LT(mono.ate_rmse_m, 2.0 * a.ate_rmse_m + 0.01)
      << "stereo " << a.ate_rmse_m << ", no features " << blind.ate_rmse_m;
  EXPECT_LT(mono.ate_rmse_m, 0.5 * blind.ate_rmse_m);
  EXPECT_LT(mono.final_position_error_m, 2.0 * a.final_position_error_m + 0.02);
  EXPECT_GT(mono.stats.features_used, 0u);
}

}  // namespace
}  // namespace dsvio::estimator
