#include "estimator/filter/health.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "error_state.hpp"
#include "estimator/calib/online_calibration.hpp"
#include "euroc_rig.hpp"

namespace dsvio::estimator {
namespace {

void healthyState(MsckfState* s) {
  EXPECT_TRUE(s->initialize(test::sampleImuState(), 1e-4 * Mat15::Identity()).isOk());
  EXPECT_TRUE(s->augmentClone(1, test::eurocT_C0toI()).isOk());
}

void healthyState2(MsckfState* s) {
  EXPECT_TRUE(s->initialize(test::sampleImuState(), 1e-4 * Mat15::Identity()).isOk());
  Eigen::VectorXd sd(7);
  sd << 1e-4, 7e-4, 7e-4, 7e-4, 2e-3, 2e-3, 2e-3;
  const Eigen::MatrixXd P_calib = sd.cwiseProduct(sd).asDiagonal();
  OnlineCalibration calib;
  EXPECT_TRUE(
      calib.attach(s, CalibState::fromExtrinsic(test::eurocT_C0toI()), true, true, P_calib, true)
          .isOk());
  for (CloneId id = 1; id <= 20; ++id) {
    EXPECT_TRUE(calib.augmentClone(s, id, Eigen::Vector3d(0.3, -0.2, 0.5)).isOk());
  }
}

TEST(Health, HealthyState) {
  MsckfState s;
  healthyState(&s);
  const HealthReport r = checkHealth(s, {});
  EXPECT_TRUE(r.healthy()) << r.message;
  EXPECT_NEAR(r.position_std_m, 0.01, 1e-12);
  EXPECT_FALSE(checkHealth(MsckfState(), {}).healthy());
}

TEST(Health, DetectsNonFiniteValues) {
  MsckfState s;
  healthyState(&s);
  ImuState x = s.imu();
  x.v_IinG.x() = std::nan("");
  s.propagate(x, Mat15::Identity(), Mat15::Zero());
  EXPECT_EQ(checkHealth(s, {}).issue, HealthIssue::kNonFiniteState);

  MsckfState s2;
  healthyState(&s2);
  Mat15 Q = Mat15::Zero();
  Q(4, 4) = std::numeric_limits<double>::infinity();
  s2.propagate(s2.imu(), Mat15::Identity(), Q);
  EXPECT_EQ(checkHealth(s2, {}).issue, HealthIssue::kNonFiniteCovariance);
}

TEST(Health, DetectsLossOfPositiveDefiniteness) {
  MsckfState s;
  healthyState(&s);
  Mat15 Q = Mat15::Zero();
  Q(7, 7) = -2e-4;  // drives one variance negative
  s.propagate(s.imu(), Mat15::Identity(), Q);
  const HealthReport r = checkHealth(s, {});
  EXPECT_EQ(r.issue, HealthIssue::kCovarianceNotPd);
  EXPECT_FALSE(r.message.empty());
}

TEST(Health, DetectsIndefiniteCovarianceWithPositiveVariances) {
  // Every variance stays positive, but velocity x and y get a correlation of 1.5: indefinite.
  MsckfState s;
  healthyState(&s);
  Mat15 Q = Mat15::Zero();
  Q(6, 7) = Q(7, 6) = 1.5e-4;
  s.propagate(s.imu(), Mat15::Identity(), Q);
  ASSERT_GT(s.covariance().diagonal().minCoeff(), 0.0);
  EXPECT_EQ(checkHealth(s, {}).issue, HealthIssue::kCovarianceNotPd);
}

// Between the full tests (HealthConfig::definiteness_every_frames) only the correlations are
// bounded: three velocity axes correlated +0.9, +0.9 and -0.9 are indefinite (an eigenvalue of
// -0.8 in the correlation matrix) with every correlation inside ±1, so only the Cholesky sees it;
// a correlation of 1.5 fails either way.
TEST(Health, BetweenFullTestsOnlyTheCorrelationsAreBounded) {
  MsckfState s;
  healthyState(&s);
  Mat15 Q = Mat15::Zero();
  Q(6, 7) = Q(7, 6) = Q(6, 8) = Q(8, 6) = 0.9e-4;
  Q(7, 8) = Q(8, 7) = -0.9e-4;
  s.propagate(s.imu(), Mat15::Identity(), Q);
  EXPECT_EQ(checkHealth(s, {}, 0, true).issue, HealthIssue::kCovarianceNotPd);
  EXPECT_TRUE(checkHealth(s, {}, 0, false).healthy());

  MsckfState t;
  healthyState(&t);
  Q.setZero();
  Q(6, 7) = Q(7, 6) = 1.5e-4;
  t.propagate(t.imu(), Mat15::Identity(), Q);
  EXPECT_EQ(checkHealth(t, {}, 0, false).issue, HealthIssue::kCovarianceNotPd);
}

TEST(Health, SemidefiniteWithCalibrationStatesOfSmallVariance) {
  // Clones that are exact functions of the IMU state and of well-converged calibration states
  // (0.1 ms, 0.04 deg, 2 mm): semidefinite, healthy.
  MsckfState s;
  healthyState2(&s);
  EXPECT_TRUE(checkHealth(s, {}).healthy()) << checkHealth(s, {}).message;
}

TEST(Health, DetectsLargePositionUncertaintyAndStarvation) {
  MsckfState s;
  healthyState(&s);
  Mat15 Q = Mat15::Zero();
  Q.bottomRightCorner<3, 3>() = 9.0 * Eigen::Matrix3d::Identity();  // 3 m
  s.propagate(s.imu(), Mat15::Identity(), Q);
  const HealthReport r = checkHealth(s, {});
  EXPECT_EQ(r.issue, HealthIssue::kPositionUncertain);
  EXPECT_NEAR(r.position_std_m, std::sqrt(9.0 + 1e-4), 1e-9);
  HealthConfig loose;
  loose.max_position_std_m = 10.0;
  EXPECT_TRUE(checkHealth(s, loose, 10).healthy());
  // Frames without an update are not a failure unless the starvation limit is set.
  EXPECT_TRUE(checkHealth(s, loose, 100000).healthy());
  loose.max_frames_without_update = 40;
  EXPECT_TRUE(checkHealth(s, loose, 40).healthy());
  EXPECT_EQ(checkHealth(s, loose, 41).issue, HealthIssue::kStarved);
}

}  // namespace
}  // namespace dsvio::estimator
