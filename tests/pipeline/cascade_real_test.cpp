// The paper's coupling (`cascade`, with keyframe clone removal as `--mode dsvio --attitude
// cascade`) end to end on the real MH_01 clip (real images, real ADIS16448 IMU), from the
// ground-truth state: it must stay on the track with the same bound as the baseline's test
// (end_to_end_test.cpp, RealMh01WithGroundTruthInit). With the single-sample accelerometer update
// at datasheet noise and the mean-only hand-over (attitude.window_s = 0, cascade_consistent =
// false: the paper's form) it left the track: ATE 0.43 m (1.92 m with in-motion init), against
// 0.0054 m without stage 1.
#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "dataset_runner.hpp"
#include "eval/evaluate.hpp"

namespace dsvio::pipeline {
namespace {

TEST(PipelineCascade, RealMh01CascadeStaysOnTrack) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  OdometryConfig c;
  c.init = InitMode::kGroundTruth;
  c.attitude.mode = AttitudeMode::kCascade;
  c.msckf.clone_policy =
      estimator::ClonePolicyKind::kKeyframe;  // as `--mode dsvio --attitude cascade`
  const auto run = test::runOnDataset(dir, c);
  ASSERT_TRUE(run.isOk()) << run.message();
  EXPECT_EQ(run->poses.size(), 200u);
  EXPECT_EQ(run->stats.resets, 0u);
  eval::EvalOptions options;
  options.alignment.mode = eval::AlignMode::kSe3;
  const auto result = eval::evaluate(run->poses, run->ground_truth, options);
  ASSERT_TRUE(result.isOk()) << result.message();
  std::printf("MH_01_easy_0to10s cascade: ATE RMSE se3 %.4f m\n", result->report.ate_rmse_m);
  EXPECT_LE(result->report.ate_rmse_m, 0.012);
}

}  // namespace
}  // namespace dsvio::pipeline
