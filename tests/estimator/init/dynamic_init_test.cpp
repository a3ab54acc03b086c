// The motion initializer against the simulated world's ground truth: preintegration against the
// exact trajectory and finite differences, stereo relative poses against the true motion, and the
// whole initializer on moving starts (gravity direction within 1°, velocity within 0.05 m/s), at
// rest (it starts there too, inside its covariance) and for determinism.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdlib>
#include <functional>

#include "common/numeric_jacobian.hpp"
#include "core/rotation.hpp"
#include "estimator/init/dynamic_init_vision.hpp"
#include "estimator/init/dynamic_initializer.hpp"
#include "estimator/init/preintegration.hpp"
#include "sim_world.hpp"

namespace dsvio::estimator {
namespace {

using test::SimConfig;
using test::SimData;

SimConfig shortSim(double duration_s, double speed, std::uint64_t seed, bool noise = true) {
  SimConfig c;
  c.duration_s = duration_s;
  c.speed_scale = speed;
  c.seed = seed;
  c.imu_noise_on = noise;
  if (!noise) c.pixel_sigma_px = 0.0;
  return c;
}

DynamicInitRig rigFor(const SimData& sim) {
  DynamicInitRig r;
  r.T_C0toI = sim.T_C0toI;
  r.T_C0toC1 = sim.T_C0toC1;
  r.imu_noise = sim.config.imu_noise;
  r.gravity_mps2 = sim.config.gravity_mps2;
  return r;
}

size_t imuIndex(const SimData& sim, TimeNs t) {
  for (size_t k = 0; k < sim.imu.size(); ++k) {
    if (sim.imu[k].t_ns == t) return k;
  }
  return sim.imu.size();
}

TEST(Preintegration, MatchesTheExactTrajectoryWithoutNoise) {
  const SimData sim = test::simulate(shortSim(3.0, 1.0, 3, false));
  const Eigen::Vector3d g(0, 0, -sim.config.gravity_mps2);
  const size_t i = 100, j = 160;  // 0.3 s
  const auto& xi = sim.imu_truth[i];
  const auto& xj = sim.imu_truth[j];
  const auto p = preintegrate(sim.imu, xi.t_ns, xj.t_ns, sim.b_g[i], sim.b_a[i], ImuNoise());
  ASSERT_TRUE(p.isOk()) << p.message();
  const double dt = p->dt_s;
  EXPECT_NEAR(dt, 0.3, 1e-12);
  EXPECT_LT(logSO3((xi.R_ItoG * p->dR).transpose() * xj.R_ItoG).norm(), 1e-5);
  EXPECT_LT((xi.v_IinG + g * dt + xi.R_ItoG * p->beta - xj.v_IinG).norm(), 1e-3);
  EXPECT_LT(
      (xi.p_IinG + xi.v_IinG * dt + 0.5 * g * dt * dt + xi.R_ItoG * p->alpha - xj.p_IinG).norm(),
      1e-4);
  // Ends between samples are interpolated; far outside the data they are refused.
  EXPECT_TRUE(preintegrate(sim.imu, xi.t_ns + 1'000'000, xj.t_ns + 2'500'000, sim.b_g[i],
                           sim.b_a[i], ImuNoise())
                  .isOk());
  EXPECT_FALSE(preintegrate(sim.imu, xi.t_ns, sim.imu.back().t_ns + secToNs(0.5), sim.b_g[i],
                            sim.b_a[i], ImuNoise())
                   .isOk());
}

TEST(Preintegration, BiasJacobiansMatchFiniteDifferences) {
  const SimData sim = test::simulate(shortSim(2.0, 1.5, 4, false));
  const TimeNs t0 = sim.imu[20].t_ns, t1 = sim.imu[120].t_ns;  // 0.5 s
  const Eigen::Vector3d bg0(0.01, -0.02, 0.005), ba0(0.1, -0.05, 0.2);
  const auto p0 = preintegrate(sim.imu, t0, t1, bg0, ba0, ImuNoise());
  ASSERT_TRUE(p0.isOk());
  using V6 = Eigen::Matrix<double, 6, 1>;
  using V9 = Eigen::Matrix<double, 9, 1>;
  const std::function<V9(const V6&)> f = [&](const V6& d) {
    const auto p = preintegrate(sim.imu, t0, t1, bg0 + d.head<3>(), ba0 + d.tail<3>(), ImuNoise());
    V9 out;
    out << logSO3(p0->dR.transpose() * p->dR), p->beta, p->alpha;
    return out;
  };
  const Eigen::Matrix<double, 9, 6> Jn = dsvio::test::numericJacobian<9, 6>(f, V6::Zero(), 1e-5);
  Eigen::Matrix<double, 9, 6> Ja = Eigen::Matrix<double, 9, 6>::Zero();
  Ja.block<3, 3>(0, 0) = p0->dR_dbg;
  Ja.block<3, 3>(3, 0) = p0->dbeta_dbg;
  Ja.block<3, 3>(3, 3) = p0->dbeta_dba;
  Ja.block<3, 3>(6, 0) = p0->dalpha_dbg;
  Ja.block<3, 3>(6, 3) = p0->dalpha_dba;
  // First-order discretization of the Jacobians: a few percent of their size over 0.5 s.
  EXPECT_MATRIX_NEAR(Ja, Jn, 0.03 * Jn.cwiseAbs().maxCoeff());
}

TEST(DynamicInitVision, RelativePoseMatchesTheTrueMotion) {
  const SimData sim =
      test::simulate(shortSim(1.0, 1.0, 5, std::getenv("DYN_NOISEFREE") == nullptr));
  const StereoVisionConfig cfg;
  for (size_t k : {size_t{2}, size_t{10}}) {
    const StereoFrame a = triangulateStereo(sim.frames[k], sim.T_C0toC1, cfg);
    const StereoFrame b = triangulateStereo(sim.frames[k + 1], sim.T_C0toC1, cfg);
    ASSERT_GT(a.points.size(), 50u);
    const auto rel = relativePose(a, b, sim.T_C0toC1, cfg, 7);
    ASSERT_TRUE(rel.isOk()) << rel.message();
    const auto& xa = sim.imu_truth[imuIndex(sim, sim.frames[k].t_ns)];
    const auto& xb = sim.imu_truth[imuIndex(sim, sim.frames[k + 1].t_ns)];
    Eigen::Isometry3d T_IatoG = Eigen::Isometry3d::Identity(), T_IbtoG = T_IatoG;
    T_IatoG.linear() = xa.R_ItoG;
    T_IatoG.translation() = xa.p_IinG;
    T_IbtoG.linear() = xb.R_ItoG;
    T_IbtoG.translation() = xb.p_IinG;
    const Eigen::Isometry3d T_AtoB =
        sim.T_C0toI.inverse() * T_IbtoG.inverse() * T_IatoG * sim.T_C0toI;
    const double rot_err = logSO3(rel->R_AtoB * T_AtoB.linear().transpose()).norm();
    const double pos_err = (rel->p_AinB - T_AtoB.translation()).norm();
    // Mean depth ~6 m over a 0.11 m baseline: stereo depth is poor, so the motion between two
    // frames is good to ~0.5 mrad / 4 mm (1σ); the claimed uncertainty must cover the error (4σ).
    EXPECT_LT(rot_err, 2.5e-3);
    EXPECT_LT(pos_err, 1.5e-2) << "true motion " << T_AtoB.translation().norm() << " m";
    EXPECT_LT(rot_err, 4.0 * std::sqrt(rel->cov.topLeftCorner<3, 3>().trace()) + 1e-5);
    EXPECT_LT(pos_err, 4.0 * std::sqrt(rel->cov.bottomRightCorner<3, 3>().trace()) + 1e-4);
    EXPECT_GT(rel->inliers, 40);
  }
}

struct InitOutcome {
  Expected<DynamicInitResult> result = makeError("test", "never tried");
  double gravity_error_deg = 0.0;
  double velocity_error_mps = 0.0;  // in the IMU frame (yaw-free)
  double gyro_bias_error = 0.0;
  double seconds_used = 0.0;
};

// Feeds the sim in time order, trying after every frame, as the pipeline does.
InitOutcome runInitializer(const SimData& sim, const DynamicInitConfig& cfg) {
  DynamicInitializer init(cfg, rigFor(sim));
  InitOutcome out;
  size_t next = 0;
  for (const FeatureMeasurements& f : sim.frames) {
    for (; next < sim.imu.size() && sim.imu[next].t_ns <= f.t_ns; ++next) {
      EXPECT_TRUE(init.addImu(sim.imu[next]).isOk());
    }
    init.addFrame(f);
    out.result = init.tryInitialize();
    if (out.result) break;
  }
  if (!out.result) return out;
  const DynamicInitResult& r = *out.result;
  const size_t k = imuIndex(sim, r.t_ns);
  const auto& x = sim.imu_truth[k];
  const Eigen::Matrix3d R_GtoI = jplToRot(r.q_GtoI);
  const Eigen::Vector3d down_true = x.R_ItoG.transpose() * -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d down_est = R_GtoI * -Eigen::Vector3d::UnitZ();
  out.gravity_error_deg = std::acos(std::min(1.0, down_true.dot(down_est))) * 180.0 / M_PI;
  out.velocity_error_mps = (R_GtoI * r.v_IinG - x.R_ItoG.transpose() * x.v_IinG).norm();
  out.gyro_bias_error = (r.b_g - sim.b_g[k]).norm();
  out.seconds_used = nsToSec(r.t_ns - sim.frames.front().t_ns);
  return out;
}

TEST(DynamicInitializer, RecoversGravityAndVelocityOnMovingStarts) {
  for (double speed : {0.5, 1.0, 1.5}) {
    for (std::uint64_t seed : {11u, 12u, 13u}) {
      const SimData sim = test::simulate(shortSim(3.0, speed, seed));
      const InitOutcome o = runInitializer(sim, DynamicInitConfig());
      ASSERT_TRUE(o.result.isOk()) << o.result.message();
      SCOPED_TRACE(testing::Message()
                   << "speed " << speed << " seed " << seed << ": " << o.result->summary);
      EXPECT_LT(o.gravity_error_deg, 1.0);
      EXPECT_LT(o.velocity_error_mps, 0.05);
      EXPECT_LT(o.gyro_bias_error, 0.004);
      // The suggested covariance covers the errors (4σ; tilt σ excludes the yaw direction).
      const Mat15& P = o.result->P0;
      const Eigen::Vector3d up_I = jplToRot(o.result->q_GtoI).col(2);
      const Eigen::Matrix3d Ptt = P.block<3, 3>(kOffTheta, kOffTheta);
      const double tilt_sigma = std::sqrt(Ptt.trace() - up_I.dot(Ptt * up_I));
      EXPECT_LT(o.gravity_error_deg * M_PI / 180.0, 4.0 * tilt_sigma);
      EXPECT_LT(o.velocity_error_mps, 4.0 * std::sqrt(P.block<3, 3>(kOffV, kOffV).trace()));
      EXPECT_LT(o.gyro_bias_error, 4.0 * std::sqrt(P.block<3, 3>(kOffBg, kOffBg).trace()));
      EXPECT_LE(o.seconds_used, 1.05);
      std::printf(
          "speed %.1f seed %llu: gravity %.3f deg, velocity %.4f m/s, b_g %.5f rad/s, %.2f "
          "s; %s\n",
          speed, static_cast<unsigned long long>(seed), o.gravity_error_deg, o.velocity_error_mps,
          o.gyro_bias_error, o.seconds_used, o.result->summary.c_str());
    }
  }
}

// NEES of the yaw-free parts of a result against its suggested covariance: the gravity direction
// in I (2 dof) and the velocity in I (3 dof).
struct Nees {
  double tilt = 0.0, velocity = 0.0;
};

Nees yawFreeNees(const SimData& sim, const DynamicInitResult& r) {
  const auto& x = sim.imu_truth[imuIndex(sim, r.t_ns)];
  const Eigen::Matrix3d R = jplToRot(r.q_GtoI);
  const Eigen::Vector3d down = R * -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d d = x.R_ItoG.transpose() * -Eigen::Vector3d::UnitZ() - down;
  // R_true = (I - [δθ]×) R̂: the down vector moves by down × δθ, the velocity in I by
  // R̂ δv + [v̂_I]× δθ.
  const Eigen::Matrix3d Ptt = r.P0.block<3, 3>(kOffTheta, kOffTheta);
  const Eigen::Matrix3d Cd = skew(down) * Ptt * skew(down).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(Cd, Eigen::ComputeFullU);
  const Eigen::Matrix<double, 3, 2> U = svd.matrixU().leftCols<2>();
  Nees n;
  n.tilt = (U.transpose() * d).dot((U.transpose() * Cd * U).inverse() * (U.transpose() * d));
  const Eigen::Vector3d v_I = R * r.v_IinG;
  Eigen::Matrix<double, 3, 6> Jv;
  Jv << skew(v_I), R;  // in [δθ, δv]
  Eigen::Matrix<double, 6, 6> Ptv;
  Ptv << Ptt, r.P0.block<3, 3>(kOffTheta, kOffV), r.P0.block<3, 3>(kOffV, kOffTheta),
      r.P0.block<3, 3>(kOffV, kOffV);
  const Eigen::Vector3d dv = x.R_ItoG.transpose() * x.v_IinG - v_I;
  n.velocity = dv.dot((Jv * Ptv * Jv.transpose()).inverse() * dv);
  return n;
}

// Over seeds: an honest P0 gives a mean near the dof; an overconfident one, far above (the
// pipeline's consistency starts here).
TEST(DynamicInitializer, SuggestedCovarianceIsNotOverconfident) {
  const int runs = 24;
  double nees_tilt = 0.0, nees_v = 0.0;
  for (int i = 0; i < runs; ++i) {
    const SimData sim = test::simulate(shortSim(1.5, 0.6 + 0.05 * i, 100 + i));
    const InitOutcome o = runInitializer(sim, DynamicInitConfig());
    ASSERT_TRUE(o.result.isOk()) << o.result.message();
    const Nees n = yawFreeNees(sim, *o.result);
    nees_tilt += n.tilt / runs;
    nees_v += n.velocity / runs;
  }
  std::printf(
      "mean NEES over %d moving starts: gravity direction %.2f (2 dof), velocity %.2f "
      "(3 dof)\n",
      runs, nees_tilt, nees_v);
  // Upper ends of the two-sided 95 % bands of the mean of 24 χ² samples (χ²(48)/24, χ²(72)/24).
  EXPECT_LT(nees_tilt, 2.88);
  EXPECT_LT(nees_v, 4.06);
}

// At rest too (a still or nearly still start must not wait for motion): stereo gives
// the camera positions, so velocity and gravity are observable; tilt and accelerometer bias trade
// off, which the bias prior bounds and the covariance states. Within 1 s, honest over seeds.
TEST(DynamicInitializer, StartsAtRestInsideItsCovariance) {
  const int runs = 12;
  double nees_tilt = 0.0, nees_v = 0.0;
  for (int i = 0; i < runs; ++i) {
    const SimData sim = test::simulate(shortSim(1.5, 0.0, 21 + i));
    const InitOutcome o = runInitializer(sim, DynamicInitConfig());
    ASSERT_TRUE(o.result.isOk()) << o.result.message();
    EXPECT_LE(o.seconds_used, 1.0 + 1e-6);
    EXPECT_LT(o.gravity_error_deg, 1.0);
    EXPECT_LT(o.velocity_error_mps, 0.05);
    EXPECT_LT(o.gyro_bias_error, 0.002);
    const Nees n = yawFreeNees(sim, *o.result);
    nees_tilt += n.tilt / runs;
    nees_v += n.velocity / runs;
  }
  std::printf(
      "mean NEES over %d starts at rest: gravity direction %.2f (2 dof), velocity %.2f "
      "(3 dof)\n",
      runs, nees_tilt, nees_v);
  // Upper ends of the 95 % bands of the mean of 12 χ² samples (χ²(24)/12, χ²(36)/12).
  EXPECT_LT(nees_tilt, 3.27);
  EXPECT_LT(nees_v, 4.53);
}

TEST(DynamicInitializer, AFrameWithoutFeaturesRestartsTheWindowAndBadImuIsRefused) {
  SimData sim = test::simulate(shortSim(2.5, 1.0, 41));
  sim.frames[6].features.clear();  // tracking lost at 0.30 s
  const InitOutcome o = runInitializer(sim, DynamicInitConfig());
  ASSERT_TRUE(o.result.isOk()) << o.result.message();
  // The first window starts at the frame after the break: 0.35 s + 1 s.
  EXPECT_NEAR(o.seconds_used, 1.35, 1e-6);
  EXPECT_LT(o.gravity_error_deg, 1.0);
  EXPECT_LT(o.velocity_error_mps, 0.05);

  DynamicInitializer init(DynamicInitConfig(), rigFor(sim));
  EXPECT_TRUE(init.addImu(sim.imu[1]).isOk());
  EXPECT_FALSE(init.addImu(sim.imu[0]).isOk());  // out of order
  ImuSample bad = sim.imu[2];
  bad.a_mps2.x() = std::nan("");
  EXPECT_FALSE(init.addImu(bad).isOk());
  init.addFrame(sim.frames[0]);
  EXPECT_FALSE(init.tryInitialize().isOk());  // one frame
  init.addFrame(sim.frames[1]);
  const auto r = init.tryInitialize();
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("need 1.00 s"), std::string::npos) << r.message();
}

TEST(DynamicInitializer, IsDeterministic) {
  const SimData sim = test::simulate(shortSim(2.0, 1.0, 31));
  const InitOutcome a = runInitializer(sim, DynamicInitConfig());
  const InitOutcome b = runInitializer(sim, DynamicInitConfig());
  ASSERT_TRUE(a.result.isOk() && b.result.isOk());
  EXPECT_EQ(a.result->q_GtoI, b.result->q_GtoI);
  EXPECT_EQ(a.result->v_IinG, b.result->v_IinG);
  EXPECT_EQ(a.result->P0, b.result->P0);
}

}  // namespace
}  // namespace dsvio::estimator
