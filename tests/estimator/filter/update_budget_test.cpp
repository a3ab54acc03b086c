// The update's row budget (update_budget.hpp): which due tracks go now and which wait, and that an
// estimator with a budget it never reaches is the estimator without one, bit for bit.
#include "estimator/filter/update_budget.hpp"

#include <gtest/gtest.h>

#include "estimator/msckf/msckf_estimator.hpp"
#include "sim_runner.hpp"

namespace dsvio::estimator {
namespace {

std::vector<FeatureId> ids(const std::vector<DueTrack>& due) {
  std::vector<FeatureId> out;
  for (const DueTrack& d : due) out.push_back(d.id);
  return out;
}

TEST(UpdateBudget, TakesTheOldestFirstAndTheRestWait) {
  const std::vector<DueTrack> due = {{3, 77}, {5, 77}, {8, 77}, {9, 5}};
  const BudgetSplit none = splitByBudget(due, 0, 0);
  EXPECT_EQ(none.use, ids(due));
  EXPECT_TRUE(none.wait.empty());
  EXPECT_EQ(none.rows, 236);
  // 154 fit in 200; the third does not, and the fourth, though small, waits behind it.
  const BudgetSplit some = splitByBudget(due, 0, 200);
  EXPECT_EQ(some.use, (std::vector<FeatureId>{3, 5}));
  EXPECT_EQ(some.wait, (std::vector<FeatureId>{8, 9}));
  EXPECT_EQ(some.rows, 154);
  // Rows already in the update count.
  EXPECT_EQ(splitByBudget(due, 100, 200).use, (std::vector<FeatureId>{3}));
  EXPECT_TRUE(splitByBudget(due, 200, 200).use.empty());
  // Progress: with nothing in the update yet, one track goes in even over the budget.
  EXPECT_EQ(splitByBudget(due, 0, 10).use, (std::vector<FeatureId>{3}));
}

TEST(UpdateBudget, SortsTracksIntoEndedTooShortAndLive) {
  FeatureMap map;
  const auto frame = [](std::initializer_list<std::uint64_t> feature_ids, TimeNs t) {
    FeatureMeasurements m;
    m.t_ns = t;
    for (std::uint64_t id : feature_ids) {
      FeatureObservation o;
      o.id = id;
      o.ray0 = Eigen::Vector3d(0.1, 0.2, 1.0);
      o.ray1 = Eigen::Vector3d(0.05, 0.2, 1.0);
      m.features.push_back(o);
    }
    return m;
  };
  // 1: seen in clones 0..3, then ended; 2: seen twice, ended; 3: live in 0..4; 4: live, young.
  map.addFrame(0, frame({1, 2, 3}, 0));
  map.addFrame(1, frame({1, 2, 3}, 1));
  map.addFrame(2, frame({1, 3}, 2));
  map.addFrame(3, frame({1, 3, 4}, 3));
  map.addFrame(4, frame({3, 4}, 4));
  const DueTracks due = dueTracks(map, 4, 3, 5);
  ASSERT_EQ(due.ended.size(), 1u);
  EXPECT_EQ(due.ended[0].id, 1u);
  EXPECT_EQ(due.ended[0].rows, featureRows(4));
  EXPECT_EQ(due.too_short, (std::vector<FeatureId>{2}));
  ASSERT_EQ(due.live.size(), 1u);
  EXPECT_EQ(due.live[0].id, 3u);
  EXPECT_EQ(due.live[0].rows, 17);
  EXPECT_TRUE(dueTracks(map, 4, 3, 0).live.empty());  // max_track_length off
}

struct BudgetRun {
  test::RunResult result;
  ImuState last;
  Eigen::MatrixXd P;
  int tracks_at_end = 0;
};

// The estimator over `sim`, then `empty_frames` frames without features (every track ends).
BudgetRun runWithBudget(const test::SimData& sim, int max_update_rows, int empty_frames) {
  MsckfConfig cfg = test::configFor(sim);
  cfg.max_update_rows = max_update_rows;
  MsckfEstimator est(cfg, test::rigFor(sim));
  const ImuState x = test::truthImuState(sim, 0);
  EXPECT_TRUE(est.initialize(x.t_ns, x.q_GtoI, x.b_g, x.v_IinG, x.b_a, x.p_IinG,
                             test::smallInitialCovariance())
                  .isOk());
  BudgetRun r;
  size_t f = 0;
  double se = 0;
  int n = 0;
  for (size_t k = 0; k < sim.imu.size(); ++k) {
    EXPECT_TRUE(est.propagate(sim.imu[k]).isOk());
    if (f < sim.frames.size() && sim.frames[f].t_ns == sim.imu[k].t_ns) {
      FeatureMeasurements frame = sim.frames[f++];
      if (static_cast<int>(sim.frames.size() - f) < empty_frames) frame.features.clear();
      EXPECT_TRUE(est.processFrame(frame).isOk());
      se += (est.imuState().p_IinG - sim.imu_truth[k].p_IinG).squaredNorm();
      ++n;
    }
  }
  r.result.stats = est.stats();
  r.result.ate_rmse_m = std::sqrt(se / n);
  r.last = est.imuState();
  r.P = est.state().covariance();
  r.tracks_at_end = est.stats().tracks;
  return r;
}

TEST(UpdateBudget, AnUnreachedBudgetChangesNothingAndWaitingTracksAreAllUsed) {
  test::SimConfig sc;
  sc.duration_s = 8.0;
  sc.seed = 5;
  const test::SimData sim = test::simulate(sc);
  const BudgetRun off = runWithBudget(sim, 0, 30);
  const BudgetRun high = runWithBudget(sim, 1'000'000, 30);
  EXPECT_EQ(high.result.stats.features_deferred, 0u);
  EXPECT_EQ(high.last.p_IinG, off.last.p_IinG);
  EXPECT_EQ(high.last.q_GtoI, off.last.q_GtoI);
  EXPECT_EQ(high.last.v_IinG, off.last.v_IinG);
  EXPECT_EQ(high.P, off.P);
  EXPECT_EQ(high.result.stats.features_used, off.result.stats.features_used);

  // A tight budget: tracks wait, the last 30 frames (no features: every track ends at once) drain
  // them, and none is left over; the accuracy holds.
  const BudgetRun tight = runWithBudget(sim, 150, 30);
  EXPECT_GT(tight.result.stats.features_deferred, 100u);
  EXPECT_EQ(off.tracks_at_end, 0);
  EXPECT_EQ(tight.tracks_at_end, 0);
  EXPECT_GT(tight.result.stats.features_used, 0.9 * off.result.stats.features_used);
  EXPECT_LT(tight.result.ate_rmse_m, 1.3 * off.result.ate_rmse_m + 0.005);
  EXPECT_EQ(tight.result.stats.updates_failed, 0u);
}

}  // namespace
}  // namespace dsvio::estimator
