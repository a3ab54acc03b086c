// The DS-VIO couplings (pipeline::AttitudeCoupling) driving the stage-2 MSCKF on the synthetic
// world (exact trajectory, IMU with the true noise, stereo measurements): each mode runs end to end
// and the Monte-Carlo ANEES of orientation and position over runs is checked against the two-sided
// 95 % band χ²(3M)/M for off, joint and cascade (windowed measurement, stage 2 conditioned on
// stage 1's updates: attitude_coupling.hpp). The paper's cascade (single-sample update, mean-only
// hand-over) is overconfident (ANEES orientation about 44): it is run and printed, not banded.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "error_state.hpp"
#include "estimator/filter/chi2.hpp"
#include "pipeline/attitude_coupling.hpp"
#include "sim_runner.hpp"

namespace dsvio::pipeline {
namespace {

namespace et = estimator::test;

struct CoupledRun {
  std::vector<double> nees_o, nees_p;
  double ate = 0;
  int failed_frames = 0;
  AttitudeCouplingStats stats;
};

// As et::runOnSim, with the coupling's hooks where pipeline::Odometry calls them.
AttitudeCouplingConfig couplingConfig(AttitudeMode mode, bool paper) {
  AttitudeCouplingConfig cc;
  cc.mode = mode;
  if (paper) {
    cc.gravity.window_s = 0.0;
    cc.cascade_consistent = false;
  }
  return cc;
}

CoupledRun runCoupled(const et::SimData& sim, const AttitudeCouplingConfig& cc,
                      std::uint64_t init_seed) {
  CoupledRun out;
  const estimator::MsckfConfig cfg = et::configFor(sim);
  const estimator::RigModel rig = et::rigFor(sim);
  estimator::MsckfEstimator est(cfg, rig);
  AttitudeCoupling coupling(cc, rig.imu_noise, cfg.gravity_mps2);
  const estimator::Mat15 P0 = et::smallInitialCovariance();
  estimator::ImuState x0 = et::truthImuState(sim, 0);
  std::mt19937_64 rng(init_seed);
  std::normal_distribution<double> n(0.0, 1.0);
  estimator::Vec15 z;
  for (int i = 0; i < 15; ++i) z(i) = n(rng);
  x0 = et::boxplus(x0, P0.llt().matrixL() * z);
  EXPECT_TRUE(est.initialize(x0.t_ns, x0.q_GtoI, x0.b_g, x0.v_IinG, x0.b_a, x0.p_IinG, P0).isOk());
  coupling.onInitialized(est);
  size_t f = 0;
  double se = 0;
  for (size_t k = 0; k < sim.imu.size(); ++k) {
    if (est.propagate(sim.imu[k]).isOk()) coupling.afterImu(est, sim.imu[k]);
    while (f < sim.frames.size() && sim.frames[f].t_ns <= sim.imu[k].t_ns) {
      if (est.processFrame(sim.frames[f]).isOk()) {
        coupling.afterFrame(est);
      } else {
        ++out.failed_frames;
      }
      const estimator::ImuState truth = et::truthImuState(sim, k);
      const Eigen::Vector3d dtheta = et::quatError(truth.q_GtoI, est.imuState().q_GtoI);
      const Eigen::Vector3d dp = truth.p_IinG - est.imuState().p_IinG;
      const estimator::Mat6 P = est.poseCovariance();
      out.nees_o.push_back(dtheta.dot(P.topLeftCorner<3, 3>().ldlt().solve(dtheta)));
      out.nees_p.push_back(dp.dot(P.bottomRightCorner<3, 3>().ldlt().solve(dp)));
      se += dp.squaredNorm();
      ++f;
    }
  }
  out.ate = std::sqrt(se / std::max<size_t>(1, out.nees_p.size()));
  out.stats = coupling.stats();
  return out;
}

struct McResult {
  double anees_o = 0, anees_p = 0, mean_ate = 0;
  AttitudeCouplingStats stats;
};

McResult monteCarlo(const AttitudeCouplingConfig& cc, int runs, double seconds) {
  const AttitudeMode mode = cc.mode;
  McResult s;
  std::vector<double> o, p;
  for (int i = 0; i < runs; ++i) {
    et::SimConfig sc;
    sc.duration_s = seconds;
    sc.seed = 500 + i;
    const CoupledRun r = runCoupled(et::simulate(sc), cc, 5000 + i);
    EXPECT_EQ(r.failed_frames, 0) << toString(mode);
    o.resize(r.nees_o.size(), 0.0);
    p.resize(r.nees_p.size(), 0.0);
    for (size_t k = 0; k < r.nees_o.size(); ++k) {
      o[k] += r.nees_o[k] / runs;
      p[k] += r.nees_p[k] / runs;
    }
    s.mean_ate += r.ate / runs;
    s.stats.gravity_updates += r.stats.gravity_updates;
    s.stats.gravity_gated += r.stats.gravity_gated;
    s.stats.write_backs += r.stats.write_backs;
    s.stats.failures += r.stats.failures;
  }
  for (size_t k = 0; k < o.size(); ++k) {
    s.anees_o += o[k] / static_cast<double>(o.size());
    s.anees_p += p[k] / static_cast<double>(p.size());
  }
  return s;
}

TEST(AttitudeCoupling, EachModeRunsEndToEndAndStaysConsistent) {
  const int runs = 4;
  const double seconds = 12.0;
  const double lo = estimator::chi2Quantile(0.025, 3 * runs) / runs;
  const double hi = estimator::chi2Quantile(0.975, 3 * runs) / runs;
  for (AttitudeMode mode : {AttitudeMode::kOff, AttitudeMode::kCascade, AttitudeMode::kJoint}) {
    const McResult s = monteCarlo(couplingConfig(mode, false), runs, seconds);
    std::cout << toString(mode) << ", " << runs << " runs x " << seconds << " s: ANEES orientation "
              << s.anees_o << " position " << s.anees_p << " (band " << lo << " .. " << hi
              << "), ATE mean " << s.mean_ate << " m, gravity updates " << s.stats.gravity_updates
              << " applied / " << s.stats.gravity_gated << " gated, write-backs "
              << s.stats.write_backs << "\n";
    EXPECT_EQ(s.stats.failures, 0u) << toString(mode);
    EXPECT_LT(s.mean_ate, 0.05) << toString(mode);
    switch (mode) {
      case AttitudeMode::kOff:
        EXPECT_EQ(s.stats.gravity_updates + s.stats.write_backs, 0u);
        break;
      case AttitudeMode::kCascade:
        EXPECT_GT(s.stats.gravity_updates, 0u);
        EXPECT_GT(s.stats.write_backs, 0u);
        break;
      case AttitudeMode::kJoint:
        EXPECT_GT(s.stats.gravity_updates, 0u);
        EXPECT_EQ(s.stats.write_backs, 0u);
        break;
    }
    EXPECT_GT(s.anees_o, lo) << toString(mode);
    EXPECT_LT(s.anees_o, hi) << toString(mode);
    EXPECT_GT(s.anees_p, lo) << toString(mode);
    EXPECT_LT(s.anees_p, hi) << toString(mode);
  }
  // The paper's form, for the record (overconfident; see the header).
  const McResult paper = monteCarlo(couplingConfig(AttitudeMode::kCascade, true), runs, seconds);
  std::cout << "cascade (paper form): ANEES orientation " << paper.anees_o << " position "
            << paper.anees_p << ", ATE mean " << paper.mean_ate << " m\n";
  EXPECT_EQ(paper.stats.failures, 0u);
  EXPECT_GT(paper.stats.gravity_updates, 0u);
}

// The paper's cascade: after a frame stage 1 holds exactly stage 2's orientation, gyro bias and
// covariance block; after each IMU sample stage 2's orientation is stage 1's and its covariance is
// the one its own propagation gave (the mean shift claims no information).
TEST(AttitudeCoupling, CascadeWritesBackAndDrivesStageTwo) {
  et::SimConfig sc;
  sc.duration_s = 2.0;
  const et::SimData sim = et::simulate(sc);
  const estimator::MsckfConfig cfg = et::configFor(sim);
  const estimator::RigModel rig = et::rigFor(sim);
  estimator::MsckfEstimator est(cfg, rig);
  const AttitudeCouplingConfig cc = couplingConfig(AttitudeMode::kCascade, true);
  AttitudeCoupling coupling(cc, rig.imu_noise, cfg.gravity_mps2);
  const estimator::ImuState x0 = et::truthImuState(sim, 0);
  const estimator::Mat15 P0 = et::smallInitialCovariance();
  ASSERT_TRUE(est.initialize(x0.t_ns, x0.q_GtoI, x0.b_g, x0.v_IinG, x0.b_a, x0.p_IinG, P0).isOk());
  coupling.onInitialized(est);
  ASSERT_NE(coupling.stage1(), nullptr);
  size_t f = 0;
  int checked = 0;
  for (size_t k = 0; k < sim.imu.size(); ++k) {
    ASSERT_TRUE(est.propagate(sim.imu[k]).isOk());
    const Eigen::MatrixXd P_propagated = est.state().covariance();
    coupling.afterImu(est, sim.imu[k]);
    EXPECT_EQ(est.imuState().q_GtoI, coupling.stage1()->qGtoI());
    EXPECT_EQ(est.state().covariance(), P_propagated);
    while (f < sim.frames.size() && sim.frames[f].t_ns <= sim.imu[k].t_ns) {
      ASSERT_TRUE(est.processFrame(sim.frames[f]).isOk());
      coupling.afterFrame(est);
      const estimator::Mat6 P =
          est.state().marginalCovariance({est.state().imuVariable()}).topLeftCorner<6, 6>();
      EXPECT_LT((coupling.stage1()->qGtoI() - est.imuState().q_GtoI).norm(), 1e-15);
      EXPECT_EQ(coupling.stage1()->gyroBias(), est.imuState().b_g);
      EXPECT_LT((coupling.stage1()->covariance() - P).norm(), 1e-12 * P.norm());
      ++checked;
      ++f;
    }
  }
  EXPECT_GT(checked, 30);
  EXPECT_GT(coupling.stats().write_backs, 30u);
}

// The consistent cascade: each windowed accelerometer update is applied to stage 2 (its covariance
// shrinks, cross-covariances included) and stage 1 continues from stage 2's result, so after every
// IMU sample stage 1 holds stage 2's orientation and, after an update, its covariance block.
TEST(AttitudeCoupling, ConsistentCascadeConditionsStageTwo) {
  et::SimConfig sc;
  sc.duration_s = 4.0;
  const et::SimData sim = et::simulate(sc);
  const estimator::MsckfConfig cfg = et::configFor(sim);
  const estimator::RigModel rig = et::rigFor(sim);
  estimator::MsckfEstimator est(cfg, rig);
  const AttitudeCouplingConfig cc = couplingConfig(AttitudeMode::kCascade, false);
  AttitudeCoupling coupling(cc, rig.imu_noise, cfg.gravity_mps2);
  const estimator::ImuState x0 = et::truthImuState(sim, 0);
  ASSERT_TRUE(est.initialize(x0.t_ns, x0.q_GtoI, x0.b_g, x0.v_IinG, x0.b_a, x0.p_IinG,
                             et::smallInitialCovariance())
                  .isOk());
  coupling.onInitialized(est);
  size_t f = 0;
  int shrunk = 0;
  for (size_t k = 0; k < sim.imu.size(); ++k) {
    ASSERT_TRUE(est.propagate(sim.imu[k]).isOk());
    const double trace_before = est.state().covariance().trace();
    const std::uint64_t updates_before = coupling.stats().gravity_updates;
    coupling.afterImu(est, sim.imu[k]);
    ASSERT_NE(coupling.stage1(), nullptr);
    EXPECT_LT((coupling.stage1()->qGtoI() - est.imuState().q_GtoI).norm(), 1e-12);
    if (coupling.stats().gravity_updates > updates_before) {
      EXPECT_LT(est.state().covariance().trace(), trace_before);
      const estimator::Mat6 P =
          est.state().marginalCovariance({est.state().imuVariable()}).topLeftCorner<6, 6>();
      EXPECT_LT((coupling.stage1()->covariance() - P).norm(), 1e-12 * P.norm());
      ++shrunk;
    }
    while (f < sim.frames.size() && sim.frames[f].t_ns <= sim.imu[k].t_ns) {
      ASSERT_TRUE(est.processFrame(sim.frames[f]).isOk());
      coupling.afterFrame(est);
      ++f;
    }
  }
  EXPECT_EQ(coupling.stats().failures, 0u);
  EXPECT_GT(shrunk, 20);  // 20 windows a second once 1 s of history is there
}

TEST(AttitudeCoupling, ParsesModeNames) {
  for (AttitudeMode m : {AttitudeMode::kOff, AttitudeMode::kCascade, AttitudeMode::kJoint}) {
    const auto parsed = parseAttitudeMode(toString(m));
    ASSERT_TRUE(parsed.isOk());
    EXPECT_EQ(*parsed, m);
  }
  const auto bad = parseAttitudeMode("dual");
  ASSERT_FALSE(bad.isOk());
  EXPECT_NE(bad.message().find("off, cascade, joint"), std::string::npos);
}

}  // namespace
}  // namespace dsvio::pipeline
