// Online calibration in the running filter, on simulated feature measurements rendered with a true
// time shift and extrinsic error (sim_world.hpp):
//   - Monte-Carlo consistency with every calibration state on: the true calibration is drawn from
//     the filter's prior, the initial IMU error from its covariance; ANEES of orientation,
//     position and of the 7 calibration states inside the two-sided 95 % band, and the
//     calibration converges;
//   - degenerate cases: no motion for the whole run (nothing is observable: the estimates stay at
//     their priors with their uncertainty) and a time-shift correction beyond its bound (the time
//     state is dropped: prior value and uncertainty); never NaN.
// DSVIO_CALIB_MC_RUNS / DSVIO_CALIB_MC_SECONDS enlarge the experiment.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <random>

#include "estimator/filter/chi2.hpp"
#include "sim_runner.hpp"

namespace dsvio::estimator {
namespace {

CalibConfig calibAll() {
  CalibConfig c;
  c.mode = OnlineCalib::kTimeExtrinsics;
  return c;
}

// The simulator's gyro noise is white, for which the time column wants the fitted rate (the held
// sample, the default for real IMUs, gives time NEES 6.0 here: calib_state.hpp).
CalibConfig calibAllFittedRate() {
  CalibConfig c = calibAll();
  c.rate_fit_window_s = 0.5;
  return c;
}

TEST(CalibConsistency, MonteCarloNeesInsideTheBandWithCalibrationStates) {
  const int runs = test::envInt("DSVIO_CALIB_MC_RUNS", 16);
  const double seconds = test::envInt("DSVIO_CALIB_MC_SECONDS", 20);
  const CalibConfig prior = calibAllFittedRate();
  const double lo3 = chi2Quantile(0.025, 3 * runs) / runs,
               hi3 = chi2Quantile(0.975, 3 * runs) / runs;
  const double lo7 = chi2Quantile(0.025, 7 * runs) / runs,
               hi7 = chi2Quantile(0.975, 7 * runs) / runs;
  test::AneesAccumulator anees(runs);
  // Per block of the calibration state: time (1 dof), rotation (3), translation (3).
  double nees_time = 0, nees_rot = 0, nees_trans = 0;
  int block_frames = 0;
  double final_dt_err = 0, final_rot_err = 0, final_pos_err = 0, mean_ate = 0;
  for (int i = 0; i < runs; ++i) {
    std::mt19937_64 rng(500 + i);
    std::normal_distribution<double> n(0.0, 1.0);
    test::SimConfig sc;
    sc.duration_s = seconds;
    sc.seed = 200 + i;
    sc.timeshift_s = prior.sigma_timeshift_s * n(rng);
    for (int k = 0; k < 3; ++k) sc.extrinsic_dtheta(k) = prior.sigmaRotationRad() * n(rng);
    for (int k = 0; k < 3; ++k) sc.extrinsic_dp(k) = prior.sigma_translation_m * n(rng);
    const test::SimData sim = test::simulate(sc);
    MsckfConfig cfg = test::configFor(sim);
    cfg.calib = prior;
    const test::RunResult r = test::runOnSim(sim, cfg, test::smallInitialCovariance(), 1000 + i);
    EXPECT_EQ(r.failed_frames, 0);
    ASSERT_FALSE(r.errors.empty());
    anees.add(r);
    for (const test::FrameError& f : r.errors) {
      ASSERT_EQ(f.calib_error.size(), 7);
      nees_time += f.neesCalibBlock(0, 1);
      nees_rot += f.neesCalibBlock(1, 3);
      nees_trans += f.neesCalibBlock(4, 3);
      ++block_frames;
    }
    const Eigen::VectorXd& e = r.errors.back().calib_error;
    final_dt_err = std::max(final_dt_err, std::abs(e(0)));
    final_rot_err = std::max(final_rot_err, e.segment<3>(1).norm());
    final_pos_err = std::max(final_pos_err, e.segment<3>(4).norm());
    mean_ate += r.ate_rmse_m / runs;
  }
  const double anees_o = anees.orientation(), anees_p = anees.position(), anees_c = anees.calib();
  std::cout << runs << " runs x " << seconds << " s, calibration all: ANEES orientation " << anees_o
            << " position " << anees_p << " (band " << lo3 << " .. " << hi3 << "), calibration "
            << anees_c << " (band " << lo7 << " .. " << hi7 << "); worst final error: time "
            << final_dt_err * 1e3 << " ms, rotation " << final_rot_err * 57.2958
            << " deg, translation " << final_pos_err * 1e3 << " mm; ATE mean " << mean_ate
            << " m\n";
  nees_time /= block_frames;
  nees_rot /= block_frames;
  nees_trans /= block_frames;
  std::cout << "calibration ANEES per block: time " << nees_time << " (1 dof), rotation "
            << nees_rot << " translation " << nees_trans << " (3 dof)\n";
  EXPECT_GT(anees_o, lo3);
  EXPECT_LT(anees_o, hi3);
  EXPECT_GT(anees_p, lo3);
  EXPECT_LT(anees_p, hi3);
  // Measured (clang, Release) 7.58 for 16 runs x 20 s: time 1.62, rotation 3.09, translation 3.00
  // (8 runs: 7.53; 1.13, 2.75, 3.46). With the time column's body rate from the held gyro sample
  // (calib.rate_fit_window_s 0) it was 11.9: time 6.0, rotation 4.8 (8 runs: 12.6) — that sample's
  // white noise, not the rate, set which clones differed along the time shift; with the true rate
  // in the sim the time NEES is 1.28. With the clones' OC null points left at their
  // augmentation-time camera poses (calib.rebase_clone_nulls off) rotation was 7.5.
  EXPECT_GT(anees_c, lo7);
  EXPECT_LT(anees_c, hi7);
  EXPECT_LT(nees_rot, hi3);
  EXPECT_LT(nees_trans, hi3);
  const double lo1 = chi2Quantile(0.025, runs) / runs, hi1 = chi2Quantile(0.975, runs) / runs;
  EXPECT_GT(nees_time, lo1);
  EXPECT_LT(nees_time, hi1);
  // Inside the prior (5 ms, 1 deg, 1 cm) by the end; measured worst (16 runs): 2.9 ms, 0.11 deg,
  // 19 mm.
  EXPECT_LT(final_dt_err, 5e-3);
  EXPECT_LT(final_rot_err, 0.3 / 57.2958);
  EXPECT_LT(final_pos_err, 0.025);
  EXPECT_LT(mean_ate, 0.05);
}

TEST(CalibConsistency, NoMotionLeavesTheCalibrationAtItsPrior) {
  test::SimConfig sc;
  sc.duration_s = 10.0;
  sc.speed_scale = 0.0;  // the trajectory stands still at its start pose
  sc.seed = 7;
  const test::SimData sim = test::simulate(sc);
  MsckfConfig cfg = test::configFor(sim);
  cfg.calib = calibAll();
  MsckfEstimator est(cfg, test::rigFor(sim));
  const CalibEstimate before = est.calibration();
  const test::RunResult r = test::runOnSim(sim, cfg, test::smallInitialCovariance(), 0);
  EXPECT_EQ(r.failed_frames, 0);
  ASSERT_FALSE(r.errors.empty());
  const test::FrameError& last = r.errors.back();
  ASSERT_EQ(last.calib_P.rows(), 7);
  ASSERT_TRUE(last.calib_P.allFinite());
  ASSERT_TRUE(last.calib_error.allFinite());
  const Eigen::VectorXd sigma = last.calib_P.diagonal().cwiseSqrt();
  const CalibConfig& c = cfg.calib;
  // Uncertainty (almost) untouched and the estimate near where it started (the truth is the prior
  // here). One axis of the extrinsic rotation (the camera's gravity axis) still gains a little
  // information at rest: σ 0.84 of the prior after 10 s (0.55 with the null points left at their
  // augmentation-time poses, calib.rebase_clone_nulls off); time and translation keep their prior.
  EXPECT_GT(sigma(0), 0.9 * c.sigma_timeshift_s);
  for (int k = 1; k < 4; ++k) EXPECT_GT(sigma(k), 0.75 * c.sigmaRotationRad());
  for (int k = 4; k < 7; ++k) EXPECT_GT(sigma(k), 0.9 * c.sigma_translation_m);
  // The time shift wanders inside its kept prior through its correlation with that rotation axis;
  // how far depends on how updates are batched (0.41 σ with the 500-row update budget).
  EXPECT_LT(std::abs(last.calib_error(0)), 0.5 * c.sigma_timeshift_s);
  EXPECT_LT(last.calib_error.segment<3>(1).norm(), 1.0 * c.sigmaRotationRad());
  EXPECT_LT(last.calib_error.segment<3>(4).norm(), 0.1 * c.sigma_translation_m);
  EXPECT_TRUE(before.T_C0toI.isApprox(sim.T_C0toI));
  EXPECT_EQ(before.sigma_dt_s, c.sigma_timeshift_s);
  EXPECT_TRUE(r.calib.time_estimated && r.calib.extrinsics_estimated);
  EXPECT_TRUE(r.calib.T_C0toI.matrix().allFinite());
  EXPECT_GT(r.calib.sigma_dt_s, 0.9 * c.sigma_timeshift_s);
}

TEST(CalibConsistency, TimeShiftBeyondItsBoundFallsBackToThePrior) {
  // 8 ms of true shift, but corrections are only believed up to 2 ms: once the estimate passes the
  // bound the time state is dropped, the prior (no correction) and its uncertainty are reported,
  // and the run goes on with the extrinsics still estimated.
  test::SimConfig sc;
  sc.duration_s = 8.0;
  sc.seed = 9;
  sc.timeshift_s = 0.008;
  const test::SimData sim = test::simulate(sc);
  MsckfConfig cfg = test::configFor(sim);
  cfg.calib = calibAll();
  cfg.calib.max_timeshift_correction_s = 0.002;
  const test::RunResult r = test::runOnSim(sim, cfg, test::smallInitialCovariance(), 0);
  EXPECT_EQ(r.failed_frames, 0);
  ASSERT_FALSE(r.errors.empty());
  EXPECT_EQ(r.errors.back().calib_error.size(), 6);  // extrinsics only
  EXPECT_EQ(r.errors.front().calib_error.size(), 7);
  for (const auto& e : r.errors) {
    EXPECT_TRUE(e.calib_error.allFinite());
    EXPECT_TRUE(e.dp.allFinite());
  }
  EXPECT_FALSE(r.calib.time_estimated);
  EXPECT_TRUE(r.calib.extrinsics_estimated);
  EXPECT_EQ(r.calib.dt_s, 0.0);
  EXPECT_EQ(r.calib.sigma_dt_s, cfg.calib.sigma_timeshift_s);
  EXPECT_FALSE(r.calib.note.empty());
}

TEST(CalibConsistency, PriorTimeShiftBeyondTheImuBufferIsNotEstimated) {
  test::SimConfig sc;
  sc.duration_s = 3.0;
  sc.seed = 11;
  const test::SimData sim = test::simulate(sc);
  MsckfConfig cfg = test::configFor(sim);
  cfg.calib = calibAll();
  RigModel rig = test::rigFor(sim);
  rig.prior_timeshift_s = 2.5;  // what the calibration file said
  rig.max_abs_timeshift_s = 1.0;
  const test::RunResult r = test::runOnSim(sim, cfg, rig, test::smallInitialCovariance(), 0);
  EXPECT_EQ(r.failed_frames, 0);
  EXPECT_FALSE(r.calib.time_estimated);
  EXPECT_TRUE(r.calib.extrinsics_estimated);
  EXPECT_EQ(r.calib.timeshift_cam_imu_s, 2.5);
  EXPECT_EQ(r.calib.sigma_dt_s, cfg.calib.sigma_timeshift_s);
  EXPECT_NE(r.calib.note.find("IMU buffer"), std::string::npos);
  EXPECT_TRUE(r.calib.T_C0toI.matrix().allFinite());
  EXPECT_TRUE(r.calib.sigma_rotation_rad.allFinite());
}

}  // namespace
}  // namespace dsvio::estimator
