// A suite on a replayed sensor set: rendered once and then reused from the cache, our
// configuration run on it (ground-truth start: a bound on the ATE), and another system's
// trajectory scored against the closed form of its known error; the paper-form table shows both.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/sensor_sets.hpp"
#include "common/test_data.hpp"
#include "io/euroc_dataset.hpp"
#include "io/trajectory_io.hpp"
#include "suite/suite_report.hpp"
#include "suite/suite_run.hpp"
#include "suite/suite_sequences.hpp"

namespace dsvio::suite {
namespace {
namespace fs = std::filesystem;

SuiteOptions lineSuite(const fs::path& root) {
  SuiteOptions o;
  auto seqs = replaySequences(root / "sets", 1, SuiteInit::kGroundTruth, root / "work");
  EXPECT_TRUE(seqs.isOk()) << seqs.message();
  if (seqs) o.sequences = *seqs;
  pipeline::OdometryConfig dsvio;
  dsvio.msckf.clone_policy = estimator::ClonePolicyKind::kKeyframe;
  auto configs = selectConfigurations(ablationConfigurations({}, dsvio), {"dsvio off/keyframe"});
  EXPECT_TRUE(configs.isOk());
  if (configs) o.configurations = *configs;
  return o;
}

TEST(SuiteRun, ReplayRenderedOnceOursBoundedOtherSystemAtItsClosedForm) {
  const fs::path root = test::scratchDir("suite_run_line");
  test::makeStraightLineSensorSet(root / "sets", "line", 2.0);

  auto first = runSuite(lineSuite(root));
  ASSERT_TRUE(first.isOk()) << first.message();
  ASSERT_EQ(first->columns.size(), 1u);
  const Column& col = first->columns[0];
  ASSERT_TRUE(col.error.empty()) << col.error;
  EXPECT_EQ(first->sequences[0].kind, SequenceKind::kReplay);
  EXPECT_EQ(col.frames, 40u);  // 2 s at 20 Hz
  ASSERT_EQ(col.cells.size(), 1u);
  const Cell& ours = col.cells[0];
  EXPECT_GE(ours.poses, 38u);
  EXPECT_NEAR(ours.poses_fraction, static_cast<double>(ours.poses) / 40.0, 1e-12);
  ASSERT_TRUE(std::isfinite(ours.ate_se3)) << ours.note;
  EXPECT_LT(ours.ate_se3, 0.03);
  EXPECT_LE(ours.ate_se3, ours.ate_max_m);
  EXPECT_FALSE(ours.diverged);
  EXPECT_EQ(ours.resets, 0u);
  EXPECT_EQ(ours.ms.count, 40u);
  EXPECT_TRUE(std::isnan(ours.rpe_m));  // a 1 m path has no 10 m segment

  const fs::path cached = root / "work" / "line_replay_seed1";
  ASSERT_TRUE(fs::exists(cached / "mav0" / "cam0" / "data"));
  std::ofstream(cached / "marker") << "kept unless rendered again\n";

  // Another system: the replay's ground truth with a known error (sensor_sets.hpp).
  auto dataset = io::EurocDataset::open(cached);
  ASSERT_TRUE(dataset.isOk()) << dataset.message();
  std::vector<StampedPose> gt;
  for (const auto& g : dataset->groundTruth()) gt.push_back({g.t_ns, g.pose});
  const double d = 0.05;
  const auto estimate = test::offsetEstimate(gt, d);
  ASSERT_GE(estimate.size(), 300u);
  fs::create_directories(root / "ext");
  ASSERT_TRUE(io::writeTum(root / "ext" / "line.txt", estimate).isOk());

  SuiteOptions again = lineSuite(root);
  again.estimates = {{"ext", root / "ext"}};
  auto second = runSuite(again);
  ASSERT_TRUE(second.isOk()) << second.message();
  EXPECT_TRUE(fs::exists(cached / "marker"));  // reused, not rendered again
  const Column& col2 = second->columns[0];
  ASSERT_EQ(col2.cells.size(), 1u);
  EXPECT_EQ(col2.cells[0].ate_se3, ours.ate_se3);  // deterministic
  ASSERT_EQ(col2.estimates.size(), 1u);
  const Cell& ext = col2.estimates[0];
  EXPECT_EQ(ext.poses, estimate.size());
  EXPECT_NEAR(ext.ate_se3, d, 1e-6) << ext.note;
  EXPECT_NEAR(ext.ate_posyaw, d, 1e-6);
  EXPECT_NEAR(ext.ate_max_m, d, 1e-6);

  const std::string table = paperTable(*second, AteMetric::kSe3);
  EXPECT_NE(table.find("| sequence | dsvio off/keyframe | ext |"), std::string::npos) << table;
  char row[128];
  std::snprintf(row, sizeof row, "| line | %.4f | 0.0500 |", ours.ate_se3);
  EXPECT_NE(table.find(row), std::string::npos) << table;
  const auto j = suiteJson(*second, summarize(*second));
  EXPECT_NEAR(j.at("sequences").at(0).at("estimates").at("ext").at("ate_se3_m").get<double>(), d,
              1e-6);
  EXPECT_EQ(j.at("sequences").at(0).at("kind").get<std::string>(), "replay");
}

}  // namespace
}  // namespace dsvio::suite
