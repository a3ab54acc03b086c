#include "estimator/state/msckf_state.hpp"

#include <gtest/gtest.h>

#include <random>
#include <utility>

#include "common/numeric_jacobian.hpp"
#include "error_state.hpp"
#include "euroc_rig.hpp"

namespace dsvio::estimator {
namespace {

using test::boxplus;

TEST(MsckfState, CloneJacobianMatchesFiniteDifferences) {
  const Eigen::Isometry3d T_C0toI = test::eurocT_C0toI();
  const ImuState x = test::sampleImuState();
  QuatJpl q0;
  Eigen::Vector3d p0;
  cameraPoseFromImu(x, T_C0toI, &q0, &p0);
  const auto f = [&](const Vec15& d) -> Eigen::Matrix<double, 6, 1> {
    QuatJpl q;
    Eigen::Vector3d p;
    cameraPoseFromImu(boxplus(x, d), T_C0toI, &q, &p);
    Eigen::Matrix<double, 6, 1> out;
    out << test::quatError(q, q0), p - p0;
    return out;
  };
  const auto J_num = dsvio::test::numericJacobian<6, 15>(f, Vec15::Zero(), 1e-6);
  EXPECT_MATRIX_NEAR(cloneJacobian(x, T_C0toI), J_num, 1e-8);
}

TEST(MsckfState, CameraPoseMatchesExtrinsic) {
  const Eigen::Isometry3d T_C0toI = test::eurocT_C0toI();
  const ImuState x = test::sampleImuState();
  QuatJpl q;
  Eigen::Vector3d p;
  cameraPoseFromImu(x, T_C0toI, &q, &p);
  Eigen::Isometry3d T_ItoG = Eigen::Isometry3d::Identity();
  T_ItoG.linear() = jplToRot(x.q_GtoI).transpose();
  T_ItoG.translation() = x.p_IinG;
  const Eigen::Isometry3d T_C0toG = T_ItoG * T_C0toI;
  EXPECT_MATRIX_NEAR(jplToRot(q), T_C0toG.linear().transpose(), 1e-12);
  EXPECT_MATRIX_NEAR(p, T_C0toG.translation(), 1e-12);
}

TEST(MsckfState, AugmentationCovarianceIsTheLinearMap) {
  const Eigen::Isometry3d T_C0toI = test::eurocT_C0toI();
  MsckfState s;
  const Mat15 P0 = test::randomSpd15(1);
  ASSERT_TRUE(s.initialize(test::sampleImuState(), P0).isOk());
  ASSERT_TRUE(s.augmentClone(3, T_C0toI).isOk());
  ASSERT_EQ(s.dim(), 21);
  const auto J = cloneJacobian(s.imu(), T_C0toI);
  EXPECT_MATRIX_NEAR(s.covariance().topLeftCorner(15, 15), P0, 1e-15);
  EXPECT_MATRIX_NEAR(s.covariance().block(15, 0, 6, 15), J * P0, 1e-15);
  EXPECT_MATRIX_NEAR(s.covariance().block(15, 15, 6, 6), J * P0 * J.transpose(), 1e-14);
  EXPECT_MATRIX_NEAR(s.covariance(), s.covariance().transpose(), 0.0);
  // The clone's null (first-estimate) pose is its pose at augmentation.
  EXPECT_EQ(s.clones()[0].q_GtoC0_null, s.clones()[0].q_GtoC0);
  // Ids must increase.
  EXPECT_FALSE(s.augmentClone(3, T_C0toI).isOk());
  EXPECT_FALSE(s.augmentClone(2, T_C0toI).isOk());
}

TEST(MsckfState, EkfUpdateMatchesTheDenseTextbookUpdate) {
  const Eigen::Isometry3d T_C0toI = test::eurocT_C0toI();
  MsckfState s;
  ASSERT_TRUE(s.initialize(test::sampleImuState(), test::randomSpd15(2)).isOk());
  for (CloneId id : {1, 2, 3}) {
    ASSERT_TRUE(s.augmentClone(id, T_C0toI).isOk());
    Mat15 Phi = Mat15::Identity();
    Phi.block<3, 3>(12, 6) = 0.1 * Eigen::Matrix3d::Identity();
    ImuState next = s.imu();
    next.p_IinG += 0.1 * next.v_IinG;
    s.propagate(next, Phi, 1e-3 * Mat15::Identity());
  }
  const Eigen::MatrixXd P = s.covariance();
  const int n = s.dim();
  // H touches clone 3 and clone 1 (in that order) and the IMU.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> nd(0.0, 1.0);
  const int d = 5;
  Eigen::MatrixXd H(d, 27);
  for (int i = 0; i < H.size(); ++i) H.data()[i] = nd(rng);
  Eigen::VectorXd r(d);
  for (int i = 0; i < d; ++i) r(i) = 0.01 * nd(rng);
  Eigen::MatrixXd R = 0.05 * Eigen::MatrixXd::Identity(d, d);
  R(0, 1) = R(1, 0) = 0.01;
  Eigen::MatrixXd H_full = Eigen::MatrixXd::Zero(d, n);
  H_full.middleCols(15 + 12, 6) = H.leftCols(6);  // clone 3 is the third clone
  H_full.middleCols(15, 6) = H.middleCols(6, 6);  // clone 1
  H_full.leftCols(15) = H.rightCols(15);          // IMU
  const Eigen::MatrixXd S = H_full * P * H_full.transpose() + R;
  const Eigen::MatrixXd K = P * H_full.transpose() * S.inverse();
  const Eigen::MatrixXd P_expected = P - K * S * K.transpose();
  const Eigen::VectorXd dx = K * r;
  const ImuState before = s.imu();
  const CloneState c2_before = s.clones()[1];

  ASSERT_TRUE(
      s.ekfUpdate({s.cloneVariable(3), s.cloneVariable(1), s.imuVariable()}, H, r, R).isOk());
  EXPECT_MATRIX_NEAR(s.covariance(), P_expected, 1e-12);
  EXPECT_MATRIX_NEAR(s.covariance(), s.covariance().transpose(), 0.0);
  EXPECT_MATRIX_NEAR(s.imu().p_IinG - before.p_IinG, dx.segment<3>(12), 1e-14);
  // δq of jplFromSmallAngle is exact to O(|δθ|³).
  EXPECT_MATRIX_NEAR(test::quatError(s.imu().q_GtoI, before.q_GtoI), dx.head<3>(), 1e-9);
  EXPECT_MATRIX_NEAR(s.clones()[1].p_C0inG - c2_before.p_C0inG, dx.segment<3>(15 + 6 + 3), 1e-14);
  EXPECT_MATRIX_NEAR(test::quatError(s.clones()[1].q_GtoC0, c2_before.q_GtoC0),
                     dx.segment<3>(15 + 6), 1e-9);
  // Updates never touch the null points.
  EXPECT_EQ(s.clones()[1].p_C0inG_null, c2_before.p_C0inG_null);
}

// The isotropic update (P - Wᵀ W, ekf_update_isotropic.cpp) is the dense textbook update with
// R = σ² I, over any block order, including the IMU block.
TEST(MsckfState, IsotropicEkfUpdateMatchesTheDenseTextbookUpdate) {
  const Eigen::Isometry3d T_C0toI = test::eurocT_C0toI();
  MsckfState s;
  ASSERT_TRUE(s.initialize(test::sampleImuState(), test::randomSpd15(5)).isOk());
  for (CloneId id : {1, 2, 3, 4}) {
    ASSERT_TRUE(s.augmentClone(id, T_C0toI).isOk());
    ImuState next = s.imu();
    next.p_IinG += 0.1 * next.v_IinG;
    s.propagate(next, Mat15::Identity(), 1e-3 * Mat15::Identity());
  }
  const Eigen::MatrixXd P = s.covariance();
  const int n = s.dim();
  std::mt19937_64 rng(11);
  std::normal_distribution<double> nd(0.0, 1.0);
  const int d = 9;
  Eigen::MatrixXd H(d, 27);  // over clone 4, clone 2 and the IMU
  for (int i = 0; i < H.size(); ++i) H.data()[i] = nd(rng);
  Eigen::VectorXd r(d);
  for (int i = 0; i < d; ++i) r(i) = 0.01 * nd(rng);
  const double sigma2 = 0.03;
  Eigen::MatrixXd H_full = Eigen::MatrixXd::Zero(d, n);
  H_full.middleCols(15 + 18, 6) = H.leftCols(6);
  H_full.middleCols(15 + 6, 6) = H.middleCols(6, 6);
  H_full.leftCols(15) = H.rightCols(15);
  const Eigen::MatrixXd S =
      H_full * P * H_full.transpose() + sigma2 * Eigen::MatrixXd::Identity(d, d);
  const Eigen::MatrixXd K = P * H_full.transpose() * S.inverse();
  const Eigen::VectorXd dx = K * r;
  const ImuState before = s.imu();
  const CloneState c4_before = s.clones()[3];
  ASSERT_TRUE(
      s.ekfUpdate({s.cloneVariable(4), s.cloneVariable(2), s.imuVariable()}, H, r, sigma2).isOk());
  EXPECT_MATRIX_NEAR(s.covariance(), P - K * S * K.transpose(), 1e-12);
  EXPECT_MATRIX_NEAR(s.covariance(), s.covariance().transpose(), 0.0);
  EXPECT_MATRIX_NEAR(s.imu().v_IinG - before.v_IinG, dx.segment<3>(6), 1e-14);
  EXPECT_MATRIX_NEAR(s.clones()[3].p_C0inG - c4_before.p_C0inG, dx.segment<3>(15 + 18 + 3), 1e-14);
  EXPECT_MATRIX_NEAR(test::quatError(s.clones()[3].q_GtoC0, c4_before.q_GtoC0),
                     dx.segment<3>(15 + 18), 1e-9);
}

// A square upper-triangular H (what stackAndCompress gives) takes the triangular products.
TEST(MsckfState, IsotropicEkfUpdateWithATriangularH) {
  const Eigen::Isometry3d T_C0toI = test::eurocT_C0toI();
  MsckfState s;
  ASSERT_TRUE(s.initialize(test::sampleImuState(), test::randomSpd15(8)).isOk());
  for (CloneId id : {1, 2, 3}) ASSERT_TRUE(s.augmentClone(id, T_C0toI).isOk());
  const Eigen::MatrixXd P = s.covariance();
  const Eigen::MatrixXd H = Eigen::MatrixXd::Random(12, 12).triangularView<Eigen::Upper>();
  const Eigen::VectorXd r = 0.01 * Eigen::VectorXd::Random(12);
  const double sigma2 = 0.02;
  Eigen::MatrixXd H_full = Eigen::MatrixXd::Zero(12, s.dim());
  H_full.middleCols(15 + 12, 6) = H.leftCols(6);  // clone 3
  H_full.middleCols(15, 6) = H.rightCols(6);      // clone 1
  const Eigen::MatrixXd S =
      H_full * P * H_full.transpose() + sigma2 * Eigen::MatrixXd::Identity(12, 12);
  const Eigen::MatrixXd K = P * H_full.transpose() * S.inverse();
  const Eigen::Vector3d p_before = s.imu().p_IinG;
  ASSERT_TRUE(s.ekfUpdate({s.cloneVariable(3), s.cloneVariable(1)}, H, r, sigma2).isOk());
  EXPECT_MATRIX_NEAR(s.covariance(), P - K * S * K.transpose(), 1e-12);
  EXPECT_MATRIX_NEAR(s.imu().p_IinG - p_before, (K * r).segment<3>(12), 1e-14);
}

TEST(MsckfState, EkfUpdateRejectsBadInput) {
  MsckfState s;
  ASSERT_TRUE(s.initialize(test::sampleImuState(), test::randomSpd15(3)).isOk());
  ASSERT_TRUE(s.augmentClone(1, test::eurocT_C0toI()).isOk());
  const Eigen::MatrixXd P = s.covariance();
  const Eigen::MatrixXd H = Eigen::MatrixXd::Ones(2, 6);
  EXPECT_FALSE(s.ekfUpdate({s.cloneVariable(9)}, H, Eigen::VectorXd::Zero(2), 1.0).isOk());
  EXPECT_FALSE(s.ekfUpdate({s.imuVariable()}, H, Eigen::VectorXd::Zero(2), 1.0).isOk());
  Eigen::VectorXd r_nan = Eigen::VectorXd::Zero(2);
  r_nan(1) = std::nan("");
  EXPECT_FALSE(s.ekfUpdate({s.cloneVariable(1)}, H, r_nan, 1.0).isOk());
  EXPECT_FALSE(s.ekfUpdate({s.cloneVariable(1)}, H, Eigen::VectorXd::Zero(2), -1e9).isOk());
  EXPECT_MATRIX_NEAR(s.covariance(), P, 0.0);
}

// Propagation with clones in the state is [Φ 0; 0 I] P [Φ 0; 0 I]ᵀ + [Q 0; 0 0], for a Φ of zero,
// identity and general 3 × 3 blocks (taken block by block) as for a dense one.
TEST(MsckfState, PropagationIsTheDenseProductWithTheClones) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  Mat15 dense;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) dense(i, j) = 0.1 * n(rng);
  Mat15 blocks = Mat15::Identity();
  blocks.block<3, 3>(0, 0) = dense.block<3, 3>(0, 0);  // rotation by rotation
  blocks.block<3, 3>(6, 0) = dense.block<3, 3>(6, 0);  // velocity by rotation
  blocks.block<3, 3>(12, 6) = dense.block<3, 3>(12, 6);
  blocks.block<3, 3>(12, 9) = dense.block<3, 3>(12, 9);
  for (const Mat15& Phi : {dense, blocks}) {
    MsckfState s;
    ASSERT_TRUE(s.initialize(test::sampleImuState(), test::randomSpd15(6)).isOk());
    for (CloneId id : {1, 2}) {
      ASSERT_TRUE(s.augmentClone(id, test::eurocT_C0toI()).isOk());
      s.propagate(s.imu(), dense, 1e-3 * Mat15::Identity());  // IMU-clone correlations
    }
    const Eigen::MatrixXd P = s.covariance();
    ASSERT_GT(P.topRightCorner(15, 12).cwiseAbs().minCoeff(), 1e-6);
    Eigen::MatrixXd F = Eigen::MatrixXd::Identity(P.rows(), P.cols());
    F.topLeftCorner<15, 15>() = Phi;
    Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(P.rows(), P.cols());
    const Mat15 Q_imu = test::randomSpd15(7);
    Q.topLeftCorner<15, 15>() = Q_imu;
    s.propagate(s.imu(), Phi, Q_imu);
    const Eigen::MatrixXd expected = F * P * F.transpose() + Q;
    EXPECT_LT((s.covariance() - expected).norm(), 1e-14 * expected.norm());
    EXPECT_EQ(s.covariance(), s.covariance().transpose());
  }
}

TEST(MsckfState, RemoveCloneDropsItsRowsAndColumns) {
  const Eigen::Isometry3d T_C0toI = test::eurocT_C0toI();
  MsckfState s;
  ASSERT_TRUE(s.initialize(test::sampleImuState(), test::randomSpd15(4)).isOk());
  for (CloneId id : {10, 11, 12}) {
    ASSERT_TRUE(s.augmentClone(id, T_C0toI).isOk());
    ImuState next = s.imu();
    next.p_IinG += Eigen::Vector3d(0.1, 0.0, 0.0);
    Mat15 Phi = Mat15::Identity();
    Phi(0, 4) = 0.01 * static_cast<double>(id);
    s.propagate(next, Phi, 1e-4 * Mat15::Identity());
  }
  const Eigen::MatrixXd P = s.covariance();
  ASSERT_TRUE(s.removeClone(11).isOk());
  ASSERT_EQ(s.clones().size(), 2u);
  EXPECT_EQ(s.clones()[0].id, 10u);
  EXPECT_EQ(s.clones()[1].id, 12u);
  std::vector<int> keep;
  for (int i = 0; i < 21; ++i) keep.push_back(i);
  for (int i = 27; i < 33; ++i) keep.push_back(i);
  Eigen::MatrixXd expected(27, 27);
  for (int i = 0; i < 27; ++i)
    for (int j = 0; j < 27; ++j) expected(i, j) = P(keep[i], keep[j]);
  EXPECT_MATRIX_NEAR(s.covariance(), expected, 0.0);
  EXPECT_MATRIX_NEAR(s.marginalCovariance({s.cloneVariable(12), s.cloneVariable(10)}),
                     (Eigen::MatrixXd(12, 12) << P.block(27, 27, 6, 6), P.block(27, 15, 6, 6),
                      P.block(15, 27, 6, 6), P.block(15, 15, 6, 6))
                         .finished(),
                     0.0);
  EXPECT_FALSE(s.removeClone(11).isOk());
  ASSERT_TRUE(s.removeClone(12).isOk());
  ASSERT_TRUE(s.removeClone(10).isOk());
  EXPECT_EQ(s.dim(), 15);
}

// The marginal stacks the listed variables in the given order, whether or not they follow each
// other in P (clones 11 and 12 do; they are copied as one run).
TEST(MsckfState, MarginalCovarianceIsTheListedBlocksInTheirOrder) {
  MsckfState s;
  ASSERT_TRUE(s.initialize(test::sampleImuState(), test::randomSpd15(5)).isOk());
  for (CloneId id : {10, 11, 12}) {
    ASSERT_TRUE(s.augmentClone(id, test::eurocT_C0toI()).isOk());
    ImuState next = s.imu();
    next.p_IinG += Eigen::Vector3d(0.1, 0.0, 0.0);
    s.propagate(next, Mat15::Identity(), 1e-4 * Mat15::Identity());
  }
  const Eigen::MatrixXd& P = s.covariance();
  std::vector<int> rows;  // clone 11 at 21, clone 12 at 27, the IMU at 0, clone 10 at 15
  for (const auto& [from, dim] : {std::pair{21, 12}, std::pair{0, 15}, std::pair{15, 6}}) {
    for (int i = from; i < from + dim; ++i) rows.push_back(i);
  }
  Eigen::MatrixXd expected(33, 33);
  for (int i = 0; i < 33; ++i)
    for (int j = 0; j < 33; ++j) expected(i, j) = P(rows[i], rows[j]);
  EXPECT_MATRIX_NEAR(s.marginalCovariance({s.cloneVariable(11), s.cloneVariable(12),
                                           s.imuVariable(), s.cloneVariable(10)}),
                     expected, 0.0);
}

TEST(MsckfState, InitializeRejectsBadCovariance) {
  MsckfState s;
  Mat15 P = Mat15::Identity();
  P(3, 3) = -1.0;
  EXPECT_FALSE(s.initialize(test::sampleImuState(), P).isOk());
  EXPECT_FALSE(s.initialized());
  P(3, 3) = std::nan("");
  EXPECT_FALSE(s.initialize(test::sampleImuState(), P).isOk());
}

TEST(MsckfState, PoseCovarianceBlocks) {
  MsckfState s;
  const Mat15 P0 = test::randomSpd15(5);
  ASSERT_TRUE(s.initialize(test::sampleImuState(), P0).isOk());
  const Mat6 C = s.imuPoseCovariance();
  const Eigen::Matrix3d C_tt = C.topLeftCorner<3, 3>(), C_tp = C.topRightCorner<3, 3>();
  const Eigen::Matrix3d C_pp = C.bottomRightCorner<3, 3>();
  EXPECT_MATRIX_NEAR(C_tt, P0.block(0, 0, 3, 3), 1e-15);
  EXPECT_MATRIX_NEAR(C_tp, P0.block(0, 12, 3, 3), 1e-15);
  EXPECT_MATRIX_NEAR(C_pp, P0.block(12, 12, 3, 3), 1e-15);
  EXPECT_MATRIX_NEAR(s.velocityCovariance(), P0.block(6, 6, 3, 3), 1e-15);
}

}  // namespace
}  // namespace dsvio::estimator
