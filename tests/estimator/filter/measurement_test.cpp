#include "estimator/filter/stereo_measurement.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "common/numeric_jacobian.hpp"
#include "error_state.hpp"
#include "estimator/filter/feature_update.hpp"
#include "estimator/state/msckf_state.hpp"
#include "euroc_rig.hpp"
#include "filter/sample_clone.hpp"

namespace dsvio::estimator {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

TEST(StereoMeasurement, JacobiansMatchFiniteDifferences) {
  const Eigen::Isometry3d T01 = test::eurocT_C0toC1();
  const CloneState c = sampleClone();
  const Eigen::Vector3d p_F = pointInFront(c);
  const Eigen::Vector2d xy0(0.1, -0.05), xy1(0.08, -0.05);
  StereoJacobians J;
  ASSERT_TRUE(stereoJacobians(c, p_F, xy0.homogeneous(), xy1.homogeneous(), T01, &J));
  const Eigen::Vector4d h = *predictStereo(c.q_GtoC0, c.p_C0inG, p_F, T01);
  EXPECT_MATRIX_NEAR(J.residual, Eigen::Vector4d(xy0.x(), xy0.y(), xy1.x(), xy1.y()) - h, 1e-15);

  // The residual is z - h, so H = ∂h/∂x (r ≈ H x̃ + n).
  const auto f_x = [&](const Vec6& d) -> Eigen::Vector4d {
    return *predictStereo(test::perturbQuat(c.q_GtoC0, d.head<3>()), c.p_C0inG + d.tail<3>(), p_F,
                          T01);
  };
  const auto H_x_num = dsvio::test::numericJacobian<4, 6>(f_x, Vec6::Zero(), 1e-7);
  EXPECT_MATRIX_NEAR(J.H_x, H_x_num, 1e-8);
  const auto f_f = [&](const Eigen::Vector3d& p) -> Eigen::Vector4d {
    return *predictStereo(c.q_GtoC0, c.p_C0inG, p, T01);
  };
  const auto H_f_num = dsvio::test::numericJacobian<4, 3>(f_f, p_F, 1e-7);
  EXPECT_MATRIX_NEAR(J.H_f, H_f_num, 1e-8);
}

TEST(StereoMeasurement, PointBehindIsRejected) {
  const CloneState c = sampleClone();
  const Eigen::Vector3d p_behind =
      jplToRot(c.q_GtoC0).transpose() * Eigen::Vector3d(0.1, 0.1, -3.0) + c.p_C0inG;
  StereoJacobians J;
  EXPECT_FALSE(stereoJacobians(c, p_behind, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
                               test::eurocT_C0toC1(), &J));
  EXPECT_FALSE(predictStereo(c.q_GtoC0, c.p_C0inG, p_behind, test::eurocT_C0toC1()).has_value());
}

// Nullspace directions of one clone and one feature at the clone's first estimate.
Eigen::Matrix<double, 9, 4> cloneFeatureNullspace(const CloneState& c, const Eigen::Vector3d& p_F,
                                                  const Eigen::Vector3d& g) {
  Eigen::Matrix<double, 9, 4> N = Eigen::Matrix<double, 9, 4>::Zero();
  N.block<3, 3>(3, 0) = Eigen::Matrix3d::Identity();
  N.block<3, 3>(6, 0) = Eigen::Matrix3d::Identity();
  N.block<3, 1>(0, 3) = jplToRot(c.q_GtoC0_null) * g;
  N.block<3, 1>(3, 3) = -skew(c.p_C0inG_null) * g;
  N.block<3, 1>(6, 3) = -skew(p_F) * g;
  return N;
}

TEST(StereoMeasurement, ObservabilityConstraintZeroesTheNullspace) {
  const Eigen::Vector3d g(0, 0, -9.81);
  CloneState c = sampleClone();
  // An update moved the clone away from its first estimate.
  c.q_GtoC0 = test::perturbQuat(c.q_GtoC0, Eigen::Vector3d(0.02, -0.03, 0.01));
  c.p_C0inG += Eigen::Vector3d(0.05, 0.02, -0.04);
  const Eigen::Vector3d p_F = pointInFront(c);
  StereoJacobians J;
  ASSERT_TRUE(stereoJacobians(c, p_F, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
                              test::eurocT_C0toC1(), &J));
  const auto N = cloneFeatureNullspace(c, p_F, g);
  Eigen::Matrix<double, 4, 9> H;
  H << J.H_x, J.H_f;
  EXPECT_GT((H * N).cwiseAbs().maxCoeff(), 1e-3);  // the plain Jacobian breaks the nullspace

  const StereoJacobians J_plain = J;
  constrainMeasurementJacobian(c, p_F, g, &J);
  H << J.H_x, J.H_f;
  EXPECT_LT((H * N).cwiseAbs().maxCoeff(), 1e-14);
  // The modification is small (of the size of the update).
  EXPECT_LT((J.H_x - J_plain.H_x).norm(), 0.1 * J_plain.H_x.norm());

  // At the first estimate the true Jacobian already respects the nullspace.
  const CloneState c0 = sampleClone();
  const Eigen::Vector3d p_F0 = pointInFront(c0);
  ASSERT_TRUE(stereoJacobians(c0, p_F0, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
                              test::eurocT_C0toC1(), &J));
  H << J.H_x, J.H_f;
  EXPECT_LT((H * cloneFeatureNullspace(c0, p_F0, g)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(StereoMeasurement, ProjectedJacobianKeepsTheSystemNullspace) {
  // The nullspace-projected, stacked measurement of a real MsckfState (clones moved by an update
  // after augmentation) annihilates the state's unobservable directions with OC, not without.
  const Eigen::Vector3d g(0, 0, -9.81);
  const Eigen::Isometry3d T_C0toI = test::eurocT_C0toI();
  MsckfState s;
  ASSERT_TRUE(s.initialize(test::sampleImuState(), 1e-4 * Mat15::Identity()).isOk());
  for (CloneId id = 1; id <= 3; ++id) {
    ImuState next = s.imu();
    next.p_IinG += Eigen::Vector3d(0.2, 0.1 * static_cast<double>(id), 0.0);
    next.q_GtoI = test::perturbQuat(next.q_GtoI, Eigen::Vector3d(0.0, 0.05, 0.02));
    s.propagate(next, Mat15::Identity(), 1e-4 * Mat15::Identity());
    ASSERT_TRUE(s.augmentClone(id, T_C0toI).isOk());
  }
  // An unrelated update moves every clone off its first estimate.
  Eigen::MatrixXd H_u = Eigen::MatrixXd::Identity(6, 6);
  Eigen::VectorXd r_u(6);
  r_u << 0.01, -0.02, 0.01, 0.03, -0.02, 0.02;
  ASSERT_TRUE(s.ekfUpdate({s.cloneVariable(2)}, H_u, r_u, 1e-4).isOk());

  FeatureTrack track;
  track.id = 9;
  const Eigen::Vector3d p_F = pointInFront(s.clones()[0]);
  std::vector<CloneId> ids;
  for (const CloneState& c : s.clones()) {
    const auto z = *predictStereo(c.q_GtoC0, c.p_C0inG, p_F, test::eurocT_C0toC1());
    track.observations[c.id] =
        StereoObservation{z.head<2>().homogeneous(), z.tail<2>().homogeneous()};
    ids.push_back(c.id);
  }
  Eigen::MatrixXd N(18, 4);  // the clones' part of the system nullspace
  for (int i = 0; i < 3; ++i) {
    const CloneState& c = s.clones()[i];
    N.block<3, 3>(6 * i, 0).setZero();
    N.block<3, 3>(6 * i + 3, 0).setIdentity();
    N.block<3, 1>(6 * i, 3) = jplToRot(c.q_GtoC0_null) * g;
    N.block<3, 1>(6 * i + 3, 3) = -skew(c.p_C0inG_null) * g;
  }
  FeatureJacobianOptions opt;
  opt.T_C0toC1 = test::eurocT_C0toC1();
  opt.g_G = g;
  ProjectedFeature pf;
  opt.observability_constraint = false;
  ASSERT_TRUE(projectFeature(s, track, ids, p_F, opt, &pf));
  EXPECT_EQ(pf.H_x.rows(), 9);
  EXPECT_GT((pf.H_x * N).cwiseAbs().maxCoeff(), 1e-3);
  opt.observability_constraint = true;
  ASSERT_TRUE(projectFeature(s, track, ids, p_F, opt, &pf));
  EXPECT_LT((pf.H_x * N).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(FeatureUpdate, ProjectionRemovesTheFeatureError) {
  // To first order the projected residual does not depend on the feature position.
  const Eigen::Isometry3d T_C0toI = test::eurocT_C0toI();
  MsckfState s;
  ASSERT_TRUE(s.initialize(test::sampleImuState(), 1e-4 * Mat15::Identity()).isOk());
  for (CloneId id = 1; id <= 4; ++id) {
    ImuState next = s.imu();
    next.p_IinG += Eigen::Vector3d(0.15, -0.1, 0.05 * static_cast<double>(id));
    s.propagate(next, Mat15::Identity(), Mat15::Zero());
    ASSERT_TRUE(s.augmentClone(id, T_C0toI).isOk());
  }
  const Eigen::Vector3d p_F = pointInFront(s.clones()[1]);
  FeatureTrack track;
  std::vector<CloneId> ids;
  int k = 0;
  for (const CloneState& c : s.clones()) {
    const auto z = *predictStereo(c.q_GtoC0, c.p_C0inG, p_F, test::eurocT_C0toC1());
    const Eigen::Vector2d noise(1e-3 * std::sin(k), 1e-3 * std::cos(3 * k));
    track.observations[c.id] =
        StereoObservation{(z.head<2>() + noise).homogeneous(), (z.tail<2>() - noise).homogeneous()};
    ids.push_back(c.id);
    ++k;
  }
  FeatureJacobianOptions opt;
  opt.T_C0toC1 = test::eurocT_C0toC1();
  opt.observability_constraint = false;
  ProjectedFeature a, b;
  ASSERT_TRUE(projectFeature(s, track, ids, p_F, opt, &a));
  const Eigen::Vector3d dp(1e-4, -2e-4, 1.5e-4);
  ASSERT_TRUE(projectFeature(s, track, ids, p_F + dp, opt, &b));
  // The projection basis itself changes with p_F, so compare norms (basis-independent).
  const double change = std::abs(a.r.norm() - b.r.norm());
  EXPECT_LT(change, 1e-6);
  StereoJacobians J;
  ASSERT_TRUE(stereoJacobians(s.clones()[0], p_F, Eigen::Vector3d::UnitZ(),
                              Eigen::Vector3d::UnitZ(), opt.T_C0toC1, &J));
  EXPECT_GT((J.H_f * dp).norm(), 10 * change);  // unprojected, the same shift is much larger
}

// The gating distance is rᵀ (H P Hᵀ + σ² I)⁻¹ r (the gate's H P Hᵀ against the dense product:
// innovation_covariance_test.cpp).
TEST(FeatureUpdate, MahalanobisDistanceIsTheDenseQuadraticForm) {
  const Mat15 P = test::randomSpd15(6);
  const Eigen::MatrixXd H = Eigen::MatrixXd::Random(5, 15);
  const Eigen::VectorXd r = 0.01 * Eigen::VectorXd::Random(5);
  const double sigma2 = 1e-4;
  const Eigen::MatrixXd HPHt = H * P * H.transpose();
  const Eigen::MatrixXd S = HPHt + sigma2 * Eigen::MatrixXd::Identity(5, 5);
  const double expected = r.dot(S.inverse() * r);
  EXPECT_NEAR(mahalanobisDistance(HPHt, r, sigma2), expected, 1e-9 * expected);
}

}  // namespace
}  // namespace dsvio::estimator
