// The whole pipeline on images: a rendered sequence (sim::simulate along the real MH_01 path, or
// the built-in `mav` profile when ../shared is absent) scored against its exact ground truth, and
// the real EuRoC subsets scored against theirs.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "common/test_data.hpp"
#include "dataset_runner.hpp"
#include "eval/evaluate.hpp"
#include "io/trajectory_io.hpp"
#include "sim/simulate.hpp"

namespace dsvio::pipeline {
namespace {

double ateRmse(const test::DatasetRun& run, eval::AlignMode mode) {
  eval::EvalOptions options;
  options.alignment.mode = mode;
  const auto result = eval::evaluate(run.poses, run.ground_truth, options);
  EXPECT_TRUE(result.isOk()) << result.message();
  return result ? result->report.ate_rmse_m : 1e9;
}

OdometryConfig config(InitMode init) {
  OdometryConfig c;
  c.init = init;
  return c;
}

TEST(PipelineEndToEnd, RenderedSequenceWithGroundTruthInitIsAccurateAndDeterministic) {
  const auto dir = dsvio::test::scratchDir("pipeline_rendered");
  sim::SimConfig sim;
  sim.duration_s = 20.0;
  sim.seed = 3;
  // Half resolution: a quarter of the rendering (the CLI tests run full-resolution sequences).
  sim.resolution_scale = 0.5;
  if (const auto shared = dsvio::test::sharedDataDir()) {
    sim.trajectory_file = *shared / "trajectories" / "euroc_MH_01_easy.txt";
  } else {
    sim.profile = "mav";
  }
  const auto summary = sim::simulate(sim, dir / "seq");
  ASSERT_TRUE(summary.isOk()) << summary.message();

  const auto a = test::runOnDataset(dir / "seq", config(InitMode::kGroundTruth));
  ASSERT_TRUE(a.isOk()) << a.message();
  EXPECT_EQ(a->poses.size(), summary->frames);  // initialized at the first frame, never reset
  EXPECT_EQ(a->stats.resets, 0u);
  const double ate = ateRmse(*a, eval::AlignMode::kSe3);
  std::printf("rendered %.0f s (%s): ATE RMSE se3 %.4f m, posyaw %.4f m\n", sim.duration_s,
              sim.trajectory_file.empty() ? "mav profile" : "MH_01 path", ate,
              ateRmse(*a, eval::AlignMode::kPosYaw));
  EXPECT_LE(ate, 0.10);

  // Same input, same bits: the TUM files of two runs are identical.
  const auto b = test::runOnDataset(dir / "seq", config(InitMode::kGroundTruth));
  ASSERT_TRUE(b.isOk()) << b.message();
  ASSERT_TRUE(io::writeTum(dir / "a.txt", a->poses).isOk());
  ASSERT_TRUE(io::writeTum(dir / "b.txt", b->poses).isOk());
  std::ifstream fa(dir / "a.txt"), fb(dir / "b.txt");
  const std::string ta((std::istreambuf_iterator<char>(fa)), {});
  const std::string tb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_FALSE(ta.empty());
  EXPECT_TRUE(ta == tb);
}

TEST(PipelineEndToEnd, RealMh01WithGroundTruthInit) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  const auto run = test::runOnDataset(dir, config(InitMode::kGroundTruth));
  ASSERT_TRUE(run.isOk()) << run.message();
  EXPECT_EQ(run->poses.size(), 200u);
  EXPECT_EQ(run->stats.resets, 0u);
  const double ate = ateRmse(*run, eval::AlignMode::kSe3);
  std::printf("MH_01_easy_0to10s: ATE RMSE se3 %.4f m, posyaw %.4f m\n", ate,
              ateRmse(*run, eval::AlignMode::kPosYaw));
  EXPECT_LE(ate, 0.012);
}

TEST(PipelineEndToEnd, RealV101StaticInitStaysAtTheStart) {
  DSVIO_REQUIRE_EUROC(dir, "V1_01_easy_2s5");
  const auto run = test::runOnDataset(dir, config(InitMode::kStatic));
  ASSERT_TRUE(run.isOk()) << run.message();
  ASSERT_TRUE(run->stats.initialized_at_ns.has_value()) << run->stats.last_init_message;
  // 2.5 s clip, a still second needed first. The image-stillness veto sees 1.65 px of vibration
  // wobble in the first second (limit 1.5 px), so static starts at 2.05 s (it used to
  // start at 1 s only because every track renewed its id on frame 20, which hid that frame pair
  // from the veto; `auto` starts at 1 s here, dynamic).
  ASSERT_GE(run->poses.size(), 8u);
  EXPECT_EQ(run->stats.resets, 0u);
  double max_m = 0.0;
  for (const auto& p : run->poses) {
    max_m = std::max(max_m, (p.pose.p_IinG - run->poses.front().pose.p_IinG).norm());
  }
  std::printf("V1_01_easy_2s5: static init after %.2f s, max distance from start %.4f m\n",
              nsToSec(*run->stats.initialized_at_ns - *run->stats.first_frame_ns), max_m);
  EXPECT_LE(max_m, 0.02);
}

}  // namespace
}  // namespace dsvio::pipeline
