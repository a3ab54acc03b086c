// The joint-mode accelerometer-gravity measurement inside the stage-2 MSCKF: Jacobian over the
// 15-dim IMU error state against finite differences, the yaw/translation nullspace, the gate, and
// consistency (NEES) on the synthetic MSCKF world with the update applied at every IMU sample.
#include "estimator/attitude/gravity_update.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <iostream>
#include <random>

#include "common/numeric_jacobian.hpp"
#include "error_state.hpp"
#include "estimator/filter/chi2.hpp"
#include "estimator/msckf/msckf_estimator.hpp"
#include "estimator/msckf/stage_link.hpp"
#include "sim_runner.hpp"

namespace dsvio::estimator {
namespace {

constexpr double kG_mps2 = 9.81;

ImuState someState() {
  ImuState x;
  x.q_GtoI = rotToJpl(expSO3(Eigen::Vector3d(0.4, -0.3, 1.1)));
  x.b_g = Eigen::Vector3d(0.01, -0.02, 0.03);
  x.v_IinG = Eigen::Vector3d(0.5, -1.0, 0.2);
  x.b_a = Eigen::Vector3d(0.05, -0.08, 0.1);
  x.p_IinG = Eigen::Vector3d(1.0, 2.0, -0.5);
  return x;
}

TEST(JointGravityUpdate, JacobianMatchesFiniteDifferences) {
  const ImuState x = someState();
  const Eigen::Vector3d a_m =
      jplToRot(x.q_GtoI).col(2) * kG_mps2 + Eigen::Vector3d(0.1, 0.05, -0.02);
  const auto m = jointGravityMeasurement(x, a_m, kG_mps2, 1e-4, GravityUpdateConfig{});
  ASSERT_TRUE(m.has_value());
  // r(x̂ ⊞ δx) ≈ r(x̂) - H δx, i.e. H = ∂ẑ/∂δx.
  const std::function<Eigen::Vector3d(const Vec15&)> zhat = [&](const Vec15& d) {
    const ImuState y = test::boxplus(x, d);
    return Eigen::Vector3d(a_m - jointGravityMeasurement(y, a_m, kG_mps2, 1e-4, {})->r);
  };
  const Eigen::Matrix<double, 3, 15> Hn = dsvio::test::numericJacobian<3, 15>(zhat, Vec15::Zero());
  EXPECT_MATRIX_NEAR(m->H, Hn, 1e-7);
  EXPECT_MATRIX_NEAR(m->r, a_m - jplToRot(x.q_GtoI).col(2) * kG_mps2 - x.b_a, 1e-12);
}

TEST(JointGravityUpdate, KeepsYawAndTranslationUnobservable) {
  const ImuState x = someState();
  const Eigen::Vector3d g_G(0, 0, -kG_mps2);
  // The IMU nullspace (README): translation [0; 0; 0; 0; I], yaw [R g; 0; -[v]× g; 0; -[p]× g].
  Eigen::Matrix<double, 15, 4> N = Eigen::Matrix<double, 15, 4>::Zero();
  N.block<3, 3>(kOffP, 0).setIdentity();
  N.block<3, 1>(kOffTheta, 3) = jplToRot(x.q_GtoI) * g_G;
  N.block<3, 1>(kOffV, 3) = -skew(x.v_IinG) * g_G;
  N.block<3, 1>(kOffP, 3) = -skew(x.p_IinG) * g_G;
  const auto m = jointGravityMeasurement(x, jplToRot(x.q_GtoI).col(2) * kG_mps2, kG_mps2, 1e-4, {});
  ASSERT_TRUE(m.has_value());
  EXPECT_MATRIX_NEAR(m->H * N, Eigen::MatrixXd::Zero(3, 4), 1e-12);
}

TEST(JointGravityUpdate, GateAndNoiseInflation) {
  const GravityUpdateConfig cfg;  // gate 0.5, motion σ 0.1, inflation 1
  const double s2 = 1e-3;
  EXPECT_FALSE(gravityMeasurementVariance(Eigen::Vector3d(0, 0, kG_mps2 + 0.6), kG_mps2, s2, cfg));
  EXPECT_FALSE(gravityMeasurementVariance(Eigen::Vector3d(0, 0, kG_mps2 - 0.6), kG_mps2, s2, cfg));
  EXPECT_FALSE(gravityMeasurementVariance(Eigen::Vector3d(0, 0, NAN), kG_mps2, s2, cfg));
  EXPECT_NEAR(*gravityMeasurementVariance(Eigen::Vector3d(0, 0, kG_mps2), kG_mps2, s2, cfg),
              s2 + 0.01, 1e-12);
  // A horizontal acceleration a_h: ‖a_m‖² - g² = a_h², the added variance.
  const double a_h = 2.0;
  EXPECT_NEAR(*gravityMeasurementVariance(Eigen::Vector3d(a_h, 0, kG_mps2), kG_mps2, s2, cfg),
              s2 + 0.01 + a_h * a_h, 1e-9);
  GravityUpdateConfig bad;
  bad.every_n_samples = 0;
  EXPECT_FALSE(bad.validate().isOk());
}

TEST(JointGravityUpdate, RefusesAStateAtAnotherTime) {
  MsckfEstimator est(MsckfConfig{}, RigModel{});
  ImuSample s;
  s.t_ns = 10;
  s.a_mps2 = Eigen::Vector3d(0, 0, kG_mps2);
  EXPECT_FALSE(applyJointGravityUpdate(est, s, 1e-4, {}).isOk());  // not initialized
  ASSERT_TRUE(est.initialize(0, jplIdentity(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                             Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                             test::smallInitialCovariance())
                  .isOk());
  EXPECT_FALSE(applyJointGravityUpdate(est, s, 1e-4, {}).isOk());
  s.t_ns = 0;
  const Expected<bool> applied = applyJointGravityUpdate(est, s, 1e-4, {});
  ASSERT_TRUE(applied.isOk());
  EXPECT_TRUE(*applied);
}

struct JointRun {
  std::vector<double> nees_o, nees_p;
  double ate = 0;
  std::uint64_t applied = 0, gated = 0;
};

// runOnSim's loop with the joint gravity update after every propagated IMU sample.
JointRun runJoint(const test::SimData& sim, std::uint64_t init_seed, bool gravity) {
  JointRun out;
  const RigModel rig = test::rigFor(sim);
  MsckfEstimator est(test::configFor(sim), rig);
  const Mat15 P0 = test::smallInitialCovariance();
  std::mt19937_64 rng(init_seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Vec15 z;
  for (int i = 0; i < 15; ++i) z(i) = n(rng);
  const ImuState x0 = test::boxplus(test::truthImuState(sim, 0), P0.llt().matrixL() * z);
  EXPECT_TRUE(est.initialize(x0.t_ns, x0.q_GtoI, x0.b_g, x0.v_IinG, x0.b_a, x0.p_IinG, P0).isOk());
  const double s2 = sensorVarianceFor(rig.imu_noise, sim.config.imu_rate_hz);
  size_t f = 0;
  double se = 0;
  for (size_t k = 0; k < sim.imu.size(); ++k) {
    if (k > 0 || sim.imu[k].t_ns != est.timeNs()) {
      EXPECT_TRUE(est.propagate(sim.imu[k]).isOk());
    }
    if (gravity) {
      const Expected<bool> a = applyJointGravityUpdate(est, sim.imu[k], s2, GravityUpdateConfig{});
      EXPECT_TRUE(a.isOk());
      if (a.isOk()) {
        ++(*a ? out.applied : out.gated);
      }
    }
    while (f < sim.frames.size() && sim.frames[f].t_ns <= sim.imu[k].t_ns) {
      EXPECT_TRUE(est.processFrame(sim.frames[f]).isOk());
      const ImuState truth = test::truthImuState(sim, k);
      test::FrameError e;
      e.dtheta = test::quatError(truth.q_GtoI, est.imuState().q_GtoI);
      e.dp = truth.p_IinG - est.imuState().p_IinG;
      e.P = est.poseCovariance();
      out.nees_o.push_back(e.neesOrientation());
      out.nees_p.push_back(e.neesPosition());
      se += e.dp.squaredNorm();
      ++f;
    }
  }
  out.ate = std::sqrt(se / std::max<size_t>(1, out.nees_o.size()));
  return out;
}

TEST(JointGravityUpdate, ConsistentOnTheSyntheticWorld) {
  const int runs = 4;
  const double lo = chi2Quantile(0.025, 3 * runs) / runs;
  const double hi = chi2Quantile(0.975, 3 * runs) / runs;
  for (bool gravity : {true, false}) {
    std::vector<double> o, p;
    double mean_ate = 0;
    std::uint64_t applied = 0, gated = 0;
    for (int i = 0; i < runs; ++i) {
      test::SimConfig sc;
      sc.duration_s = 12.0;
      sc.seed = 300 + i;
      const JointRun r = runJoint(test::simulate(sc), 3000 + i, gravity);
      o.resize(r.nees_o.size(), 0.0);
      p.resize(r.nees_p.size(), 0.0);
      for (size_t k = 0; k < r.nees_o.size(); ++k) {
        o[k] += r.nees_o[k] / runs;
        p[k] += r.nees_p[k] / runs;
      }
      mean_ate += r.ate / runs;
      applied += r.applied;
      gated += r.gated;
    }
    double anees_o = 0, anees_p = 0, in_o = 0, in_p = 0;
    for (size_t k = 0; k < o.size(); ++k) {
      anees_o += o[k] / o.size();
      anees_p += p[k] / p.size();
      in_o += (o[k] >= lo && o[k] <= hi) / static_cast<double>(o.size());
      in_p += (p[k] >= lo && p[k] <= hi) / static_cast<double>(p.size());
    }
    std::cout << (gravity ? "joint" : "off") << ": ANEES orientation " << anees_o << " position "
              << anees_p << " (band " << lo << " .. " << hi << "), frames in band " << in_o << " / "
              << in_p << ", ATE " << mean_ate << " m, gravity updates " << applied << " applied / "
              << gated << " gated\n";
    if (!gravity) continue;
    EXPECT_GT(applied, gated);
    EXPECT_GT(anees_o, lo);
    EXPECT_LT(anees_o, hi);
    EXPECT_GT(anees_p, lo);
    EXPECT_LT(anees_p, hi);
    EXPECT_GT(in_o, 0.6);
    EXPECT_GT(in_p, 0.6);
    EXPECT_LT(mean_ate, 0.05);
  }
}

}  // namespace
}  // namespace dsvio::estimator
