// SLAM landmarks in the MSCKF state (slam_landmarks.hpp): observation Jacobians (the
// calibration's columns too) against finite differences and the OC nullspace, the delayed
// initialization against the closed-form linear-Gaussian posterior, the hooks idle when no track is
// promoted, and a short synthetic run with landmarks on (trajectory error and NEES).
#include "estimator/slam/slam_landmarks.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <iostream>

#include "common/numeric_jacobian.hpp"
#include "error_state.hpp"
#include "estimator/filter/calib_measurement.hpp"
#include "estimator/msckf/msckf_estimator.hpp"
#include "euroc_rig.hpp"
#include "sim_runner.hpp"

namespace dsvio::estimator {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
const Eigen::Vector3d kG(0, 0, -9.81);

// A state with three clones along a short path, moved off their first estimates by an update.
void stateWithClones(MsckfState* state) {
  MsckfState& s = *state;
  EXPECT_TRUE(s.initialize(test::sampleImuState(), test::randomSpd15(3) * 1e-2).isOk());
  for (CloneId id = 1; id <= 3; ++id) {
    ImuState next = s.imu();
    next.p_IinG += Eigen::Vector3d(0.2, 0.1 * static_cast<double>(id), 0.05);
    next.q_GtoI = test::perturbQuat(next.q_GtoI, Eigen::Vector3d(0.0, 0.05, 0.02));
    s.propagate(next, Mat15::Identity(), 1e-4 * Mat15::Identity());
    EXPECT_TRUE(s.augmentClone(id, test::eurocT_C0toI()).isOk());
  }
  // Process noise after the last clone: P is then positive definite (a clone is an exact function
  // of the IMU state it was taken from).
  s.propagate(s.imu(), Mat15::Identity(), 1e-4 * Mat15::Identity());
}

Eigen::Vector3d pointInFront(const CloneState& c) {
  return jplToRot(c.q_GtoC0).transpose() * Eigen::Vector3d(0.4, -0.3, 4.0) + c.p_C0inG;
}

// A landmark at pointInFront(c), its first estimate where it is.
LandmarkState landmarkInFrontOf(const CloneState& c, LandmarkId id) {
  LandmarkState l;
  l.id = id;
  l.p_FinG = pointInFront(c);
  l.p_FinG_first = l.p_FinG;
  return l;
}

// A stereo observation near the image centre (rays on the z = 1 plane).
StereoObservation centreObservation() {
  return {Eigen::Vector3d(0.1, -0.07, 1.0), Eigen::Vector3d(0.02, -0.07, 1.0)};
}

FeatureJacobianOptions options(bool oc) {
  FeatureJacobianOptions o;
  o.T_C0toC1 = test::eurocT_C0toC1();
  o.observability_constraint = oc;
  o.g_G = kG;
  return o;
}

TEST(SlamLandmarks, ObservationJacobiansMatchFiniteDifferences) {
  MsckfState s;
  stateWithClones(&s);
  const CloneState& c = s.clones()[1];
  const LandmarkState l = landmarkInFrontOf(c, 7);
  const Eigen::Isometry3d T01 = test::eurocT_C0toC1();
  const StereoObservation obs = centreObservation();
  StereoJacobians J;
  ASSERT_TRUE(landmarkJacobians(c, l, obs, options(false), &J));
  const Eigen::Vector4d h = *predictStereo(c.q_GtoC0, c.p_C0inG, l.p_FinG, T01);
  EXPECT_MATRIX_NEAR(J.residual, Eigen::Vector4d(0.1, -0.07, 0.02, -0.07) - h, 1e-15);
  const auto f_x = [&](const Vec6& d) -> Eigen::Vector4d {
    return *predictStereo(test::perturbQuat(c.q_GtoC0, d.head<3>()), c.p_C0inG + d.tail<3>(),
                          l.p_FinG, T01);
  };
  const auto H_x_num = dsvio::test::numericJacobian<4, 6>(f_x, Vec6::Zero(), 1e-7);
  EXPECT_MATRIX_NEAR(J.H_x, H_x_num, 1e-8);
  const auto f_f = [&](const Eigen::Vector3d& p) -> Eigen::Vector4d {
    return *predictStereo(c.q_GtoC0, c.p_C0inG, p, T01);
  };
  const auto H_f_num = dsvio::test::numericJacobian<4, 3>(f_f, l.p_FinG, 1e-7);
  EXPECT_MATRIX_NEAR(J.H_f, H_f_num, 1e-8);
}

// With both cameras' intrinsics in the state, a landmark observation's prediction moves with the
// corrections' estimate as its calibration columns say: d(residual)/d(δk̂) = -H_c.
TEST(SlamLandmarks, CalibrationColumnsMatchFiniteDifferences) {
  MsckfState s;
  stateWithClones(&s);
  const CloneState& c = s.clones()[1];
  const LandmarkState l = landmarkInFrontOf(c, 9);
  MeasurementCalib calib;
  calib.cam0.emplace(test::eurocCam0());
  calib.cam1.emplace(test::eurocCam0());
  calib.dim0 = calib.dim1 = 4;
  calib.T_C0toC1 = test::eurocT_C0toC1();
  using Vec8 = Eigen::Matrix<double, 8, 1>;
  const Vec8 dk = (Vec8() << 0.4, -0.2, 0.3, 0.1, -0.5, 0.2, 0.0, -0.3).finished();
  FeatureJacobianOptions o = options(false);
  o.calib = &calib;
  const StereoObservation obs = centreObservation();
  const auto residual = [&](const Vec8& d) -> Eigen::Vector4d {
    calib.dk0 = d.head<4>();
    calib.dk1 = d.tail<4>();
    StereoJacobians J;
    EXPECT_TRUE(landmarkJacobians(c, l, obs, o, &J));
    return J.residual;
  };
  StereoJacobians J, J_known;
  Eigen::MatrixXd H_c;
  calib.dk0 = dk.head<4>();
  calib.dk1 = dk.tail<4>();
  ASSERT_TRUE(landmarkJacobians(c, l, obs, o, &J, &H_c));
  ASSERT_EQ(H_c.rows(), 4);
  ASSERT_EQ(H_c.cols(), 8);
  const auto num = dsvio::test::numericJacobian<4, 8>(residual, dk, 1e-4);
  EXPECT_MATRIX_NEAR(H_c, -num, 1e-9);
  EXPECT_GT(H_c.cwiseAbs().maxCoeff(), 1e-4);  // the columns are not empty
  // Clone and landmark columns are those of the plain model at the shifted observation.
  ASSERT_TRUE(landmarkJacobians(c, l, obs, options(false), &J_known));
  EXPECT_MATRIX_NEAR(J.H_x, J_known.H_x, 1e-12);
  EXPECT_MATRIX_NEAR(J.H_f, J_known.H_f, 1e-12);
}

TEST(SlamLandmarks, ConstrainedJacobianKeepsTheNullspaceAtTheFirstEstimates) {
  // Clone and landmark have moved since their first estimates; with OC the observation still
  // annihilates [clone; landmark] translation and yaw evaluated at the first estimates.
  MsckfState s;
  stateWithClones(&s);
  CloneState c = s.clones()[2];
  c.q_GtoC0 = test::perturbQuat(c.q_GtoC0, Eigen::Vector3d(0.01, -0.02, 0.015));
  c.p_C0inG += Eigen::Vector3d(0.03, -0.02, 0.01);
  LandmarkState l;
  l.id = 3;
  l.p_FinG_first = pointInFront(c);
  l.p_FinG = l.p_FinG_first + Eigen::Vector3d(0.05, -0.04, 0.08);
  Eigen::Matrix<double, 9, 4> N;
  N.setZero();
  N.block<3, 3>(3, 0).setIdentity();
  N.block<3, 1>(0, 3) = jplToRot(c.q_GtoC0_null) * kG;
  N.block<3, 1>(3, 3) = -skew(c.p_C0inG_null) * kG;
  N.block<3, 3>(6, 0).setIdentity();
  N.block<3, 1>(6, 3) = -skew(l.p_FinG_first) * kG;
  const StereoObservation obs = centreObservation();
  for (bool oc : {false, true}) {
    StereoJacobians J;
    ASSERT_TRUE(landmarkJacobians(c, l, obs, options(oc), &J));
    Eigen::Matrix<double, 4, 9> H;
    H << J.H_x, J.H_f;
    if (oc) {
      EXPECT_LT((H * N).cwiseAbs().maxCoeff(), 1e-12);
    } else {
      EXPECT_GT((H * N).cwiseAbs().maxCoeff(), 1e-4);
    }
  }
}

// The track's exact projections (plus an offset pattern) in every clone.
FeatureTrack trackOf(const MsckfState& s, const Eigen::Vector3d& p_F, double noise) {
  FeatureTrack t;
  t.id = 9;
  int k = 0;
  for (const CloneState& c : s.clones()) {
    Eigen::Vector4d z = *predictStereo(c.q_GtoC0, c.p_C0inG, p_F, test::eurocT_C0toC1());
    for (int i = 0; i < 4; ++i) z(i) += noise * std::sin(1.7 * (4 * k + i) + 0.3);
    t.observations[c.id] = StereoObservation{z.head<2>().homogeneous(), z.tail<2>().homogeneous()};
    ++k;
  }
  return t;
}

// The track's exact linearized stereo system (no OC) over [state (n) | landmark (3)]: H (4·clones
// rows) and r, stacked in the clones' order.
void jointSystem(const MsckfState& s, const FeatureTrack& track, const Eigen::Vector3d& p_F,
                 Eigen::MatrixXd* H, Eigen::VectorXd* r) {
  const int n = s.dim();
  const int rows = 4 * static_cast<int>(s.clones().size());
  *H = Eigen::MatrixXd::Zero(rows, n + 3);
  *r = Eigen::VectorXd::Zero(rows);
  for (int i = 0; i < static_cast<int>(s.clones().size()); ++i) {
    const CloneState& c = s.clones()[i];
    StereoJacobians J;
    EXPECT_TRUE(stereoJacobians(c, p_F, track.observations.at(c.id).ray0,
                                track.observations.at(c.id).ray1, test::eurocT_C0toC1(), &J));
    H->block<4, 6>(4 * i, 15 + 6 * i) = J.H_x;
    H->block<4, 3>(4 * i, n) = J.H_f;
    r->segment<4>(4 * i) = J.residual;
  }
}

TEST(SlamLandmarks, DelayedInitializationIsTheLinearGaussianPosterior) {
  // Linear model r = H_x x̃ + H_f f̃ + n, prior x̃ ~ N(0, P), no prior on f̃: the posterior
  // covariance of [x̃; f̃] is (blkdiag(P⁻¹, 0) + Hᵀ H / σ²)⁻¹. The MSCKF update with the rows
  // orthogonal to H_f followed by initializeLandmark with the other 3 must give exactly that. Exact
  // observations keep the linearization point fixed (no correction).
  MsckfState s;
  stateWithClones(&s);
  const Eigen::MatrixXd P0 = s.covariance();
  const int n = s.dim();
  const Eigen::Vector3d p_F = pointInFront(s.clones()[0]);
  const FeatureTrack track = trackOf(s, p_F, 0.0);
  std::vector<CloneId> ids;
  for (const CloneState& c : s.clones()) ids.push_back(c.id);
  const double sigma2 = 1e-5;

  // The full linearized system over [state (n) | landmark (3)], no OC (the exact model).
  Eigen::MatrixXd H;
  Eigen::VectorXd r;
  jointSystem(s, track, p_F, &H, &r);
  Eigen::MatrixXd Lambda = Eigen::MatrixXd::Zero(n + 3, n + 3);
  Lambda.topLeftCorner(n, n) = P0.inverse();
  Lambda += H.transpose() * H / sigma2;
  const Eigen::MatrixXd P_expected = Lambda.inverse();

  LandmarkInitSystem sys;
  ASSERT_TRUE(landmarkInitSystem(s, track, ids, p_F, options(false), &sys));
  ASSERT_EQ(sys.msckf.r.size(), 9);
  ASSERT_TRUE(s.ekfUpdate(s.cloneVariables(ids), sys.msckf.H_x, sys.msckf.r, sigma2).isOk());
  LandmarkState l;
  l.id = track.id;
  l.p_FinG = l.p_FinG_first = p_F;
  const Expected<LandmarkVariable*> added =
      initializeLandmark(&s, l, s.cloneVariables(ids), sys.msckf.removed, sys.H_f, sys.r, sigma2);
  ASSERT_TRUE(added.isOk());
  ASSERT_EQ(s.dim(), n + 3);
  ASSERT_EQ(s.addedCount(), 1);
  // The state's layout is [IMU | landmark | clones]: permute to [IMU | clones | landmark].
  std::vector<int> perm;
  for (int i = 0; i < 15; ++i) perm.push_back(i);
  for (int i = 0; i < 18; ++i) perm.push_back(18 + i);
  for (int i = 0; i < 3; ++i) perm.push_back(15 + i);
  Eigen::MatrixXd P_got(n + 3, n + 3);
  for (int i = 0; i < n + 3; ++i)
    for (int j = 0; j < n + 3; ++j) P_got(i, j) = s.covariance()(perm[i], perm[j]);
  EXPECT_LT((P_got - P_expected).cwiseAbs().maxCoeff(), 1e-9 * P_expected.cwiseAbs().maxCoeff());
  EXPECT_LT(((*added)->value.p_FinG - p_F).norm(), 1e-12);
}

TEST(SlamLandmarks, InitializationCorrectsTheMeanLikeTheJointUpdate) {
  // With noisy observations the delayed initialization (re-linearized after the MSCKF update, as
  // SlamLandmarks does) gives the joint Gauss-Newton step's landmark to first order.
  MsckfState s;
  stateWithClones(&s);
  const Eigen::Vector3d p_F = pointInFront(s.clones()[0]);
  const double noise = 3e-3;
  const FeatureTrack track = trackOf(s, p_F, noise);
  std::vector<CloneId> ids;
  for (const CloneState& c : s.clones()) ids.push_back(c.id);
  const double sigma2 = noise * noise;
  const int n = s.dim();

  Eigen::MatrixXd H;
  Eigen::VectorXd r;
  jointSystem(s, track, p_F, &H, &r);
  Eigen::MatrixXd Lambda = Eigen::MatrixXd::Zero(n + 3, n + 3);
  Lambda.topLeftCorner(n, n) = s.covariance().inverse();
  Lambda += H.transpose() * H / sigma2;
  const Eigen::VectorXd dx = Lambda.ldlt().solve(H.transpose() * r / sigma2);

  LandmarkInitSystem sys;
  ASSERT_TRUE(landmarkInitSystem(s, track, ids, p_F, options(false), &sys));
  ASSERT_TRUE(s.ekfUpdate(s.cloneVariables(ids), sys.msckf.H_x, sys.msckf.r, sigma2).isOk());
  LandmarkInitSystem sys2;  // re-linearized at the updated clones
  ASSERT_TRUE(landmarkInitSystem(s, track, ids, p_F, options(false), &sys2));
  LandmarkState l;
  l.id = track.id;
  l.p_FinG = l.p_FinG_first = p_F;
  const Expected<LandmarkVariable*> added = initializeLandmark(
      &s, l, s.cloneVariables(ids), sys2.msckf.removed, sys2.H_f, sys2.r, sigma2);
  ASSERT_TRUE(added.isOk());
  const Eigen::Vector3d df = (*added)->value.p_FinG - p_F;
  EXPECT_GT(dx.tail<3>().norm(), 1e-3);
  EXPECT_LT((df - dx.tail<3>()).norm(), 0.05 * dx.tail<3>().norm())
      << df.transpose() << " vs " << dx.tail<3>().transpose();
  // Without re-linearization the clones' correction would be missing from the landmark.
  const Eigen::Vector3d df_stale = sys.H_f.inverse() * sys.r;
  EXPECT_GT((df_stale - dx.tail<3>()).norm(), (df - dx.tail<3>()).norm());
}

TEST(SlamLandmarks, RemovalDropsOnlyTheLandmarkBlock) {
  MsckfState s;
  stateWithClones(&s);
  const Eigen::MatrixXd P0 = s.covariance();
  const Eigen::Vector3d p_F = pointInFront(s.clones()[0]);
  const FeatureTrack track = trackOf(s, p_F, 0.0);
  std::vector<CloneId> ids{1, 2, 3};
  LandmarkInitSystem sys;
  ASSERT_TRUE(landmarkInitSystem(s, track, ids, p_F, options(true), &sys));
  LandmarkState l;
  l.id = track.id;
  l.p_FinG = l.p_FinG_first = p_F;
  const Expected<LandmarkVariable*> added =
      initializeLandmark(&s, l, s.cloneVariables(ids), sys.msckf.removed, sys.H_f, sys.r, 1e-5);
  ASSERT_TRUE(added.isOk());
  // Clone removal keeps the landmark (it depends on no clone).
  ASSERT_TRUE(s.removeClone(1).isOk());
  EXPECT_EQ((*added)->offset(), 15);
  EXPECT_EQ(s.dim(), 15 + 3 + 12);
  ASSERT_TRUE(s.remove(*added).isOk());
  EXPECT_EQ(s.dim(), 15 + 12);
  // Marginalizing = dropping: what is left is the prior without clone 1 (no update happened).
  Eigen::MatrixXd expected(27, 27);
  std::vector<int> keep;
  for (int i = 0; i < 15; ++i) keep.push_back(i);
  for (int i = 21; i < 33; ++i) keep.push_back(i);
  for (int i = 0; i < 27; ++i)
    for (int j = 0; j < 27; ++j) expected(i, j) = P0(keep[i], keep[j]);
  EXPECT_LT((s.covariance() - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(s.addedCount(), 0);
}

test::SimData shortSim(double seconds, std::uint64_t seed) {
  test::SimConfig sc;
  sc.duration_s = seconds;
  sc.seed = seed;
  sc.max_track_frames = 80;  // tracks that outlive max_track_length (20), to be promoted
  return test::simulate(sc);
}

TEST(SlamLandmarks, IdleHooksChangeNothing) {
  // slam_features > 0 with no track ever due live (max_track_length 0) and no clone leaving the
  // window (longer than the run): no landmark, and the run is bit-identical to slam_features 0
  // (the hooks alone change nothing).
  const test::SimData sim = shortSim(2.0, 21);
  MsckfConfig off = test::configFor(sim);
  off.max_track_length = 0;
  off.max_clones = 45;
  MsckfConfig on = off;
  on.slam_features = 30;
  const test::RunResult a = test::runOnSim(sim, off, test::smallInitialCovariance(), 5);
  const test::RunResult b = test::runOnSim(sim, on, test::smallInitialCovariance(), 5);
  ASSERT_EQ(a.errors.size(), b.errors.size());
  for (size_t f = 0; f < a.errors.size(); ++f) {
    ASSERT_EQ(a.errors[f].dp, b.errors[f].dp) << f;
    ASSERT_EQ(a.errors[f].dtheta, b.errors[f].dtheta) << f;
    ASSERT_EQ(a.errors[f].P, b.errors[f].P) << f;
  }
  EXPECT_EQ(b.stats.slam.promoted, 0u);
  EXPECT_EQ(b.stats.slam.landmarks, 0);
}

TEST(SlamLandmarks, ShortRunWithLandmarksKeepsAteAndNees) {
  // Monte-Carlo over a few short runs with up to 30 landmarks: landmarks are promoted, updated
  // and marginalized; ATE stays at the pure MSCKF's level; orientation and position ANEES inside
  // the 95 % band of χ²(3M)/M (M runs).
  const int runs = 5;
  const double seconds = 6.0;
  double ate_on = 0, ate_off = 0, nees_o = 0, nees_p = 0;
  size_t frames = 0;
  for (int i = 0; i < runs; ++i) {
    const test::SimData sim = shortSim(seconds, 200 + i);
    MsckfConfig cfg = test::configFor(sim);
    const test::RunResult off = test::runOnSim(sim, cfg, test::smallInitialCovariance(), 300 + i);
    cfg.slam_features = 30;
    const test::RunResult on = test::runOnSim(sim, cfg, test::smallInitialCovariance(), 300 + i);
    EXPECT_EQ(on.failed_frames, 0);
    std::cout << "run " << i << ": promoted " << on.stats.slam.promoted << ", observations used "
              << on.stats.slam.observations_used << ", gated out " << on.stats.slam.rejected_gating
              << ", marginalized " << on.stats.slam.marginalized << "\n";
    EXPECT_GT(on.stats.slam.promoted, 50u) << "run " << i;
    EXPECT_GT(on.stats.slam.marginalized, 20u) << "run " << i;
    EXPECT_GT(on.stats.slam.observations_used, 5 * on.stats.slam.promoted) << "run " << i;
    EXPECT_EQ(on.stats.slam.updates_failed, 0u);
    ate_on += on.ate_rmse_m / runs;
    ate_off += off.ate_rmse_m / runs;
    int most = 0;
    for (const test::FrameError& e : on.errors) {
      most = std::max(most, e.landmarks);
      nees_o += e.neesOrientation();
      nees_p += e.neesPosition();
    }
    frames += on.errors.size();
    EXPECT_EQ(most, 30) << "run " << i;
  }
  nees_o /= static_cast<double>(frames);
  nees_p /= static_cast<double>(frames);
  Chi2Table chi2(0.975);
  const double hi = chi2.quantile(3 * runs) / runs;
  Chi2Table chi2lo(0.025);
  const double lo = chi2lo.quantile(3 * runs) / runs;
  std::cout << "landmarks on: ATE " << ate_on << " (off " << ate_off << "), ANEES orientation "
            << nees_o << " position " << nees_p << " (band " << lo << " .. " << hi << ")\n";
  EXPECT_LT(ate_on, 0.05);
  EXPECT_LT(ate_on, 1.3 * ate_off);
  EXPECT_GT(nees_o, lo);
  EXPECT_LT(nees_o, hi);
  EXPECT_GT(nees_p, lo);
  EXPECT_LT(nees_p, hi);
}

}  // namespace
}  // namespace dsvio::estimator
