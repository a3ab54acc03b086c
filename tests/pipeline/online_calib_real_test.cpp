// Online calibration (every state on) end to end on the real MH_01 clip, as `dsvio run --mode
// dsvio --online-calib all` runs it (own initialization). The filter must not be reset: the old
// health check judged semidefiniteness by LDLᵀ pivots, which with the calibration states' small
// variances came out near -1e-10 on a covariance whose smallest eigenvalue was -3e-20, and reset
// the filter 9.6 s into this clip (and 4 times on the whole V2_01 replay: ATE 1.65 m).
#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "dataset_runner.hpp"
#include "eval/evaluate.hpp"

namespace dsvio::pipeline {
namespace {

TEST(PipelineOnlineCalib, RealMh01AllCalibrationStatesNoReset) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  OdometryConfig c;
  c.init = InitMode::kAuto;
  c.msckf.clone_policy = estimator::ClonePolicyKind::kKeyframe;  // as --mode dsvio
  c.msckf.calib.mode = estimator::OnlineCalib::kAll;
  const auto run = test::runOnDataset(dir, c);
  ASSERT_TRUE(run.isOk()) << run.message();
  EXPECT_EQ(run->stats.resets, 0u);
  eval::EvalOptions options;
  options.alignment.mode = eval::AlignMode::kSe3;
  const auto result = eval::evaluate(run->poses, run->ground_truth, options);
  ASSERT_TRUE(result.isOk()) << result.message();
  std::printf("MH_01_easy_0to10s online-calib all: ATE RMSE se3 %.4f m over %zu poses\n",
              result->report.ate_rmse_m, run->poses.size());
  EXPECT_LE(result->report.ate_rmse_m, 0.012);
}

}  // namespace
}  // namespace dsvio::pipeline
