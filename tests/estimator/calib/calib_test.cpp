// Online calibration (calib_state.hpp, calib_jacobians.hpp, online_calibration.hpp): the clone
// Jacobians w.r.t. the IMU state, the cam0 extrinsics and the time shift against finite
// differences; the augmented covariance; the unobservable directions (the calibration rows of the
// nullspace are zero and augmentation keeps it); marginalizing the time state.
#include <gtest/gtest.h>

#include <deque>
#include <random>

#include "common/numeric_jacobian.hpp"
#include "error_state.hpp"
#include "estimator/calib/calib_jacobians.hpp"
#include "estimator/calib/online_calibration.hpp"
#include "estimator/filter/propagator.hpp"
#include "estimator/state/msckf_state.hpp"
#include "euroc_rig.hpp"
#include "sim_world.hpp"

namespace dsvio::estimator {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec7 = Eigen::Matrix<double, 7, 1>;

CalibState sampleCalib() {
  CalibState c = CalibState::fromExtrinsic(test::eurocT_C0toI());
  c.dt_s = 0.003;
  return c;
}

CalibState boxplus(const CalibState& c, const Vec7& d) {
  CalibState out = c;
  out.dt_s += d(0);
  out.q_ItoC0 = test::perturbQuat(c.q_ItoC0, d.segment<3>(1));
  out.p_C0inI += d.segment<3>(4);
  return out;
}

Vec6 clonePoseError(const QuatJpl& q, const Eigen::Vector3d& p, const QuatJpl& q0,
                    const Eigen::Vector3d& p0) {
  Vec6 e;
  e << test::quatError(q, q0), p - p0;
  return e;
}

TEST(CalibJacobians, ImuAndExtrinsicColumnsMatchFiniteDifferences) {
  const ImuState x = test::sampleImuState();
  const CalibState c = sampleCalib();
  const Eigen::Vector3d w(0.3, -0.2, 0.5);
  const CloneJacobians J = cloneJacobians(x, c, w);
  QuatJpl q0;
  Eigen::Vector3d p0;
  cameraPoseFromImu(x, c.T_C0toI(), &q0, &p0);
  const auto f_imu = [&](const Vec15& d) -> Vec6 {
    QuatJpl q;
    Eigen::Vector3d p;
    cameraPoseFromImu(test::boxplus(x, d), c.T_C0toI(), &q, &p);
    return clonePoseError(q, p, q0, p0);
  };
  EXPECT_MATRIX_NEAR(J.imu, (dsvio::test::numericJacobian<6, 15>(f_imu, Vec15::Zero())), 1e-8);
  const auto f_ext = [&](const Vec6& d) -> Vec6 {
    Vec7 d7;
    d7 << 0.0, d;
    QuatJpl q;
    Eigen::Vector3d p;
    cameraPoseFromImu(x, boxplus(c, d7).T_C0toI(), &q, &p);
    return clonePoseError(q, p, q0, p0);
  };
  EXPECT_MATRIX_NEAR(J.extrinsic, (dsvio::test::numericJacobian<6, 6>(f_ext, Vec6::Zero())), 1e-8);
}

TEST(CalibJacobians, TimeColumnIsTheCameraVelocityOnAnAnalyticTrajectory) {
  // The clone of the image taken at IMU time t + δt: the left-camera pose of the true trajectory
  // there. Its derivative at δt = 0 is the time column evaluated with the true v and ω.
  const CalibState c = sampleCalib();
  const double t0 = 3.7;
  const auto poseAt = [&](double t, QuatJpl* q, Eigen::Vector3d* p) {
    const test::TruthState s = test::lissajousTruth(t);
    ImuState x;
    x.q_GtoI = rotToJpl(s.R_ItoG.transpose());
    x.p_IinG = s.p_IinG;
    cameraPoseFromImu(x, c.T_C0toI(), q, p);
  };
  QuatJpl q0;
  Eigen::Vector3d p0;
  poseAt(t0, &q0, &p0);
  const auto f = [&](const Eigen::Matrix<double, 1, 1>& d) -> Vec6 {
    QuatJpl q;
    Eigen::Vector3d p;
    poseAt(t0 + d(0), &q, &p);
    return clonePoseError(q, p, q0, p0);
  };
  const test::TruthState s = test::lissajousTruth(t0);
  ImuState x;
  x.q_GtoI = rotToJpl(s.R_ItoG.transpose());
  x.p_IinG = s.p_IinG;
  x.v_IinG = s.v_IinG;
  const CloneJacobians J = cloneJacobians(x, c, s.w_IinI);
  const auto J_num =
      dsvio::test::numericJacobian<6, 1>(f, Eigen::Matrix<double, 1, 1>::Zero(), 1e-5);
  ASSERT_GT(J.time.norm(), 0.1);  // a moving trajectory
  EXPECT_MATRIX_NEAR(J.time, J_num, 1e-7);
}

TEST(CalibJacobians, BodyRateFitIsExactOnALineAndAveragesTheNoise) {
  // A rate changing linearly in time is recovered at the clone's time, between or past the
  // samples; samples older than the window are not used.
  std::deque<ImuSample> recent;
  const Eigen::Vector3d w0(0.3, -0.2, 0.1), w_dot(0.5, 0.1, -0.4);
  const TimeNs t0 = 1'000'000'000, period = 5'000'000;
  for (int k = 0; k < 200; ++k) {
    ImuSample u;
    u.t_ns = t0 + k * period;
    u.w_radps = w0 + w_dot * nsToSec(u.t_ns - t0);
    if (k < 100) u.w_radps += Eigen::Vector3d::Constant(10.0);  // outside the window
    recent.push_back(u);
  }
  const TimeNs t = recent.back().t_ns + 3'000'000;  // 3 ms past the newest sample
  double var_factor = 0;
  const Eigen::Vector3d w = fitBodyRate(recent, t, 0.45, &var_factor);
  EXPECT_MATRIX_NEAR(w, Eigen::Vector3d(w0 + w_dot * nsToSec(t - t0)), 1e-9);
  // 91 samples: the line's value at its end has about 4/N of one sample's variance.
  EXPECT_GT(var_factor, 0.03);
  EXPECT_LT(var_factor, 0.06);
  // Too few samples: the newest one, with its own variance.
  const std::deque<ImuSample> two(recent.end() - 2, recent.end());
  EXPECT_MATRIX_NEAR(fitBodyRate(two, t, 0.45, &var_factor), two.back().w_radps, 0.0);
  EXPECT_EQ(var_factor, 1.0);
}

Eigen::MatrixXd calibPrior() {
  Vec7 s;
  s << 0.005, 0.017, 0.017, 0.017, 0.01, 0.01, 0.01;
  return s.cwiseProduct(s).asDiagonal();
}

TEST(CalibState, AugmentationIsTheLinearMapOverImuAndCalibration) {
  MsckfState s;
  const Mat15 P0 = test::randomSpd15(3);
  ASSERT_TRUE(s.initialize(test::sampleImuState(), P0).isOk());
  const CalibState c = sampleCalib();
  OnlineCalibration calib;
  ASSERT_TRUE(calib.attach(&s, c, true, true, calibPrior(), true).isOk());
  ASSERT_EQ(s.dim(), 22);
  // The propagation keeps the calibration constant and correlates nothing new with it.
  Mat15 Phi = Mat15::Identity() + 0.01 * test::randomSpd15(4);
  s.propagate(s.imu(), Phi, 1e-4 * Mat15::Identity());
  const Eigen::MatrixXd P = s.covariance();
  EXPECT_MATRIX_NEAR(P.block(15, 15, 7, 7), calibPrior(), 0.0);
  EXPECT_MATRIX_NEAR(P.block(0, 15, 15, 7), Eigen::MatrixXd::Zero(15, 7), 0.0);

  const Eigen::Vector3d w(0.2, 0.1, -0.4);
  ASSERT_TRUE(calib.augmentClone(&s, 1, w).isOk());
  ASSERT_EQ(s.dim(), 28);
  const CloneJacobians Jc = cloneJacobians(s.imu(), c, w);
  Eigen::MatrixXd J(6, 22);
  J << Jc.imu, Jc.time, Jc.extrinsic;
  EXPECT_MATRIX_NEAR(s.covariance().block(22, 0, 6, 22), J * P, 1e-14);
  EXPECT_MATRIX_NEAR(s.covariance().block(22, 22, 6, 6), J * P * J.transpose(), 1e-14);
  // The clone's mean is the camera pose through the calibration mean.
  QuatJpl q;
  Eigen::Vector3d p;
  cameraPoseFromImu(s.imu(), c.T_C0toI(), &q, &p);
  EXPECT_MATRIX_NEAR(s.clones()[0].p_C0inG, p, 1e-12);
  // Variables resolve to their places.
  EXPECT_EQ(calib.timeVariable()->offset(), 15);
  EXPECT_EQ(calib.extrinsicVariable()->offset(), 16);
  EXPECT_MATRIX_NEAR(s.marginalCovariance({calib.timeVariable()}), calibPrior().block(0, 0, 1, 1),
                     0.0);
  EXPECT_MATRIX_NEAR(s.marginalCovariance({s.cloneVariable(1)}), s.covariance().block(22, 22, 6, 6),
                     0.0);
}

TEST(CalibState, AugmentationKeepsTheUnobservableDirections) {
  // The system nullspace (global translation, yaw) has zero calibration rows: a global motion of
  // the world changes neither the clock offset nor the camera on the IMU. Augmentation through the
  // calibration must map [N_imu; 0] onto the new clone's nullspace.
  const Eigen::Vector3d g(0, 0, -9.81);
  MsckfState s;
  ASSERT_TRUE(s.initialize(test::sampleImuState(), test::randomSpd15(5)).isOk());
  OnlineCalibration calib;
  ASSERT_TRUE(calib.attach(&s, sampleCalib(), true, true, calibPrior(), true).isOk());
  ASSERT_TRUE(calib.augmentClone(&s, 1, Eigen::Vector3d(0.4, -0.3, 0.2)).isOk());
  const CloneJacobians Jc = cloneJacobians(s.imu(), calib.mean(), Eigen::Vector3d(0.4, -0.3, 0.2));
  Eigen::MatrixXd J(6, 22);
  J << Jc.imu, Jc.time, Jc.extrinsic;
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(22, 4);
  N.topRows(15) = imuNullspace(s.imu().q_GtoI, s.imu().v_IinG, s.imu().p_IinG, g);
  const CloneState& c = s.clones()[0];
  Eigen::Matrix<double, 6, 4> N_clone = Eigen::Matrix<double, 6, 4>::Zero();
  N_clone.block<3, 3>(3, 0).setIdentity();
  N_clone.block<3, 1>(0, 3) = jplToRot(c.q_GtoC0) * g;
  N_clone.block<3, 1>(3, 3) = -skew(c.p_C0inG) * g;
  EXPECT_MATRIX_NEAR(J * N, N_clone, 1e-12);
  // A calibration direction is not in it: moving the extrinsic or the clock moves the clone.
  EXPECT_GT((Jc.extrinsic).cwiseAbs().maxCoeff(), 0.5);
  EXPECT_GT(Jc.time.norm(), 0.1);
}

TEST(CalibState, UpdateThroughTheClonesCorrectsTheCalibration) {
  // Dense textbook update on the full state: the calibration moves by its rows of K r although H
  // touches only the clone.
  MsckfState s;
  ASSERT_TRUE(s.initialize(test::sampleImuState(), 1e-4 * Mat15::Identity()).isOk());
  OnlineCalibration calib;
  ASSERT_TRUE(calib.attach(&s, sampleCalib(), true, true, calibPrior(), true).isOk());
  ASSERT_TRUE(calib.augmentClone(&s, 1, Eigen::Vector3d(0.4, -0.3, 0.2)).isOk());
  const Eigen::MatrixXd P = s.covariance();
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(6, 6);
  Eigen::VectorXd r(6);
  r << 0.001, -0.002, 0.001, 0.003, -0.002, 0.002;
  Eigen::MatrixXd H_full = Eigen::MatrixXd::Zero(6, s.dim());
  H_full.rightCols(6) = H;
  const Eigen::MatrixXd S =
      H_full * P * H_full.transpose() + 1e-6 * Eigen::MatrixXd::Identity(6, 6);
  const Eigen::VectorXd dx = P * H_full.transpose() * S.ldlt().solve(r);
  const CalibState before = calib.mean();
  ASSERT_TRUE(s.ekfUpdate({s.cloneVariable(1)}, H, r, 1e-6).isOk());
  EXPECT_NEAR(calib.mean().dt_s - before.dt_s, dx(15), 1e-12);
  EXPECT_GT(std::abs(dx(15)), 1e-6);
  EXPECT_MATRIX_NEAR(test::quatError(calib.mean().q_ItoC0, before.q_ItoC0), dx.segment<3>(16),
                     1e-8);
  EXPECT_MATRIX_NEAR(calib.mean().p_C0inI - before.p_C0inI, dx.segment<3>(19), 1e-12);
}

TEST(CalibState, CloneNullPointsFollowTheExtrinsicEstimate) {
  // The OC-EKF null point of a clone is the IMU's first estimate through the current extrinsics
  // (calib_jacobians.hpp, rebaseCloneNull): after an update that moves the extrinsics it is the
  // camera pose of the augmentation-time IMU state under the new extrinsics; with rebasing off it
  // stays the augmentation-time camera pose.
  for (const bool rebase : {true, false}) {
    MsckfState s;
    ASSERT_TRUE(s.initialize(test::sampleImuState(), 1e-4 * Mat15::Identity()).isOk());
    OnlineCalibration calib;
    ASSERT_TRUE(calib.attach(&s, sampleCalib(), true, true, calibPrior(), rebase).isOk());
    const ImuState imu_at_clone = s.imu();
    ASSERT_TRUE(calib.augmentClone(&s, 1, Eigen::Vector3d(0.4, -0.3, 0.2)).isOk());
    const CloneState first = s.clones()[0];
    Eigen::VectorXd r(6);
    r << 0.004, -0.003, 0.002, 0.003, -0.002, 0.002;
    ASSERT_TRUE(s.ekfUpdate({s.cloneVariable(1)}, Eigen::MatrixXd::Identity(6, 6), r, 1e-6).isOk());
    const CalibState after = calib.mean();
    ASSERT_GT(test::quatError(after.q_ItoC0, sampleCalib().q_ItoC0).norm(), 1e-4);
    ASSERT_GT((after.p_C0inI - sampleCalib().p_C0inI).norm(), 1e-5);
    QuatJpl q_expected = first.q_GtoC0_null;
    Eigen::Vector3d p_expected = first.p_C0inG_null;
    if (rebase) cameraPoseFromImu(imu_at_clone, after.T_C0toI(), &q_expected, &p_expected);
    const CloneState& c = s.clones()[0];
    EXPECT_MATRIX_NEAR(test::quatError(c.q_GtoC0_null, q_expected), Eigen::Vector3d::Zero(), 1e-12);
    EXPECT_MATRIX_NEAR(c.p_C0inG_null, p_expected, 1e-12);
  }
}

TEST(CalibState, DropTimeShiftMarginalizesIt) {
  MsckfState s;
  ASSERT_TRUE(s.initialize(test::sampleImuState(), test::randomSpd15(6)).isOk());
  OnlineCalibration calib;
  ASSERT_TRUE(calib.attach(&s, sampleCalib(), true, true, calibPrior(), true).isOk());
  ASSERT_TRUE(calib.augmentClone(&s, 1, Eigen::Vector3d(0.4, -0.3, 0.2)).isOk());
  const Eigen::MatrixXd P = s.covariance();
  ASSERT_TRUE(calib.dropTimeShift(&s).isOk());
  EXPECT_FALSE(calib.estimatesTime());
  EXPECT_EQ(calib.mean().dt_s, 0.0);
  ASSERT_EQ(s.dim(), 27);
  std::vector<int> keep;
  for (int i = 0; i < 28; ++i)
    if (i != 15) keep.push_back(i);
  for (int i = 0; i < 27; ++i)
    for (int j = 0; j < 27; ++j) EXPECT_EQ(s.covariance()(i, j), P(keep[i], keep[j]));
  EXPECT_MATRIX_NEAR(s.marginalCovariance({calib.extrinsicVariable()}), P.block(16, 16, 6, 6), 0.0);
}

TEST(CalibState, AttachRejectsBadInput) {
  MsckfState s;
  OnlineCalibration calib;
  EXPECT_FALSE(calib.attach(&s, sampleCalib(), true, false, Eigen::MatrixXd::Identity(1, 1), true)
                   .isOk());  // not initialized
  ASSERT_TRUE(s.initialize(test::sampleImuState(), test::randomSpd15(7)).isOk());
  EXPECT_FALSE(
      calib.attach(&s, sampleCalib(), true, true, Eigen::MatrixXd::Identity(6, 6), true).isOk());
  EXPECT_FALSE(
      calib.attach(&s, sampleCalib(), true, false, -Eigen::MatrixXd::Identity(1, 1), true).isOk());
  ASSERT_TRUE(s.augmentClone(1, test::eurocT_C0toI()).isOk());
  EXPECT_FALSE(
      calib.attach(&s, sampleCalib(), true, false, Eigen::MatrixXd::Identity(1, 1), true).isOk());
  EXPECT_FALSE(calib.estimatesAny());
  EXPECT_EQ(s.dim(), 21);
}

}  // namespace
}  // namespace dsvio::estimator
