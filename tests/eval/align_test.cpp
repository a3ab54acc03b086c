#include "eval/align.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/numeric_jacobian.hpp"
#include "eval/metrics.hpp"
#include "trajectory_fixtures.hpp"

namespace dsvio::eval {
namespace {

using test::rotVec;
using test::rotX;
using test::rotZ;
using test::transformPose;

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

std::vector<StampedPose> wavy(size_t n = 400) {
  return test::sample(test::wavyPose, n, 50'000'000);  // 20 Hz
}

// Zero-mean noise whose own best-fit rigid motion is the identity: mean removed, and the
// infinitesimal rotation ω (Σ g×n = 0 with g the centred positions) projected out. Umeyama's
// cross-covariance C + Σ g nᵀ/N is then symmetric positive definite, so the optimal rotation is
// exactly I and the aligned residuals are exactly the noise.
std::vector<Eigen::Vector3d> rigidFreeNoise(const std::vector<StampedPose>& gt, double sigma_m,
                                            std::uint64_t seed) {
  const size_t n = gt.size();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma_m);
  Eigen::Vector3d mu_g = Eigen::Vector3d::Zero(), mu_n = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> noise(n);
  for (size_t k = 0; k < n; ++k) {
    noise[k] = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    mu_n += noise[k] / static_cast<double>(n);
    mu_g += gt[k].pose.p_IinG / static_cast<double>(n);
  }
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < n; ++k) {
    noise[k] -= mu_n;
    const Eigen::Vector3d g = gt[k].pose.p_IinG - mu_g;
    A += g.squaredNorm() * Eigen::Matrix3d::Identity() - g * g.transpose();
    b += g.cross(noise[k]);
  }
  const Eigen::Vector3d omega = A.ldlt().solve(b);
  for (size_t k = 0; k < n; ++k) noise[k] -= omega.cross(gt[k].pose.p_IinG - mu_g);
  return noise;
}

TEST(Align, Se3RecoversAppliedRigidTransformAndAteEqualsNoiseRms) {
  const auto gt = wavy();
  const auto noise = rigidFreeNoise(gt, 0.05, 42);
  const Eigen::Matrix3d R_a = rotVec(Eigen::Vector3d(0.4, -0.3, 1.2)).toRotationMatrix();
  const Eigen::Vector3d t_a(5.0, -2.0, 0.7);
  // Each estimate orientation is also off by exactly 2° about a varying axis.
  const double rot_err_rad = 2.0 / kDegPerRad;
  std::vector<PosePair> pairs;
  double sum_sq = 0.0, sum = 0.0, max_err = 0.0;
  for (size_t k = 0; k < gt.size(); ++k) {
    Pose noisy = gt[k].pose;
    noisy.p_IinG += noise[k];
    const Eigen::Vector3d axis = Eigen::Vector3d(std::sin(0.1 * k), std::cos(0.1 * k), 0.5);
    noisy.q_ItoG = noisy.q_ItoG * rotVec(rot_err_rad * axis.normalized());
    pairs.push_back({gt[k].t_ns, transformPose(noisy, R_a, t_a), gt[k].pose});
    sum_sq += noise[k].squaredNorm();
    sum += noise[k].norm();
    max_err = std::max(max_err, noise[k].norm());
  }
  const double n = static_cast<double>(gt.size());

  const auto S = computeAlignment(pairs, {AlignMode::kSe3, 0});
  ASSERT_TRUE(S.isOk()) << S.message();
  EXPECT_MATRIX_NEAR(S->R, R_a.transpose(), 1e-10);
  EXPECT_MATRIX_NEAR(S->t, -R_a.transpose() * t_a, 1e-9);
  EXPECT_EQ(S->s, 1.0);

  const AteResult ate = computeAte(applyAlignment(pairs, *S));
  EXPECT_NEAR(ate.position_m.rmse, std::sqrt(sum_sq / n), 1e-10);
  EXPECT_NEAR(ate.position_m.mean, sum / n, 1e-10);
  EXPECT_NEAR(ate.position_m.max, max_err, 1e-10);
  EXPECT_NEAR(ate.rot_rmse_deg, 2.0, 1e-7);
  EXPECT_GT(ate.position_m.rmse, 0.07);  // the noise is really there (σ√3 ≈ 0.087)
}

TEST(Align, Sim3RecoversKnownScale) {
  const auto gt = wavy();
  const Eigen::Matrix3d R_a = rotVec(Eigen::Vector3d(-0.7, 0.2, 2.5)).toRotationMatrix();
  const Eigen::Vector3d t_a(-1.0, 3.0, 0.2);
  const double s_a = 0.37;  // a monocular-like scale error
  std::vector<PosePair> pairs;
  for (const auto& g : gt) pairs.push_back({g.t_ns, transformPose(g.pose, R_a, t_a, s_a), g.pose});

  const auto S = computeAlignment(pairs, {AlignMode::kSim3, 0});
  ASSERT_TRUE(S.isOk()) << S.message();
  EXPECT_NEAR(S->s, 1.0 / s_a, 1e-10);
  EXPECT_MATRIX_NEAR(S->R, R_a.transpose(), 1e-10);
  const AteResult ate = computeAte(applyAlignment(pairs, *S));
  EXPECT_LT(ate.position_m.max, 1e-9);
  EXPECT_LT(ate.rot_rmse_deg, 1e-6);
  // SE(3) cannot absorb the scale.
  const auto rigid = computeAlignment(pairs, {AlignMode::kSe3, 0});
  EXPECT_GT(computeAte(applyAlignment(pairs, *rigid)).position_m.rmse, 0.5);
}

TEST(Align, PosYawRemovesYawAndTranslationExactly) {
  const auto gt = wavy();
  const double yaw = 2.3;
  const Eigen::Vector3d t_a(4.0, 1.0, -3.0);
  std::vector<PosePair> pairs;
  for (const auto& g : gt) pairs.push_back({g.t_ns, transformPose(g.pose, rotZ(yaw), t_a), g.pose});
  const auto S = computeAlignment(pairs, {AlignMode::kPosYaw, 0});
  ASSERT_TRUE(S.isOk()) << S.message();
  EXPECT_MATRIX_NEAR(S->R, rotZ(-yaw), 1e-10);
  const AteResult ate = computeAte(applyAlignment(pairs, *S));
  EXPECT_LT(ate.position_m.max, 1e-9);
  EXPECT_LT(ate.rot_rmse_deg, 1e-6);
}

TEST(Align, PosYawLeavesRollAndPitchWhileSe3RemovesThem) {
  // Ellipse in the x–y plane sampled over whole turns: Σx = Σy = Σxy = 0. Tilted by θ about x,
  // the best yaw is 0 (the yaw objective's sine term is (1−cosθ)·Σxy = 0), so posyaw leaves a
  // residual |y|·2 sin(θ/2) per point, i.e. an RMSE of 2 sin(θ/2)·b/√2, and the full tilt θ as
  // rotation error. SE(3) removes the tilt entirely.
  const double a = 4.0, b = 2.5, theta = 10.0 / kDegPerRad;
  const size_t n = 360;
  std::vector<PosePair> pairs;
  for (size_t k = 0; k < n; ++k) {
    const double phi = 2.0 * 3.14159265358979323846 * static_cast<double>(k) / n;
    Pose g;
    g.p_IinG = Eigen::Vector3d(a * std::cos(phi), b * std::sin(phi), 0.0);
    g.q_ItoG = Eigen::Quaterniond(rotZ(phi + 0.5));
    pairs.push_back({static_cast<TimeNs>(k) * 10'000'000,
                     transformPose(g, rotX(theta), Eigen::Vector3d(0.3, -0.2, 0.1)), g});
  }
  const auto posyaw = computeAlignment(pairs, {AlignMode::kPosYaw, 0});
  ASSERT_TRUE(posyaw.isOk()) << posyaw.message();
  EXPECT_NEAR(posyaw->R(2, 2), 1.0, 1e-15);  // a rotation about z only
  const AteResult ate_py = computeAte(applyAlignment(pairs, *posyaw));
  EXPECT_NEAR(ate_py.position_m.rmse, 2.0 * std::sin(theta / 2.0) * b / std::sqrt(2.0), 1e-10);
  EXPECT_NEAR(ate_py.rot_rmse_deg, 10.0, 1e-8);

  const auto se3 = computeAlignment(pairs, {AlignMode::kSe3, 0});
  const AteResult ate_se3 = computeAte(applyAlignment(pairs, *se3));
  EXPECT_LT(ate_se3.position_m.max, 1e-9);
  EXPECT_LT(ate_se3.rot_rmse_deg, 1e-6);
}

TEST(Align, NToAlignFitsOnTheFirstPosesOnly) {
  const auto gt = wavy(200);
  const Eigen::Matrix3d R_a = rotZ(0.8);
  const Eigen::Vector3d t_a(1.0, 2.0, 3.0);
  std::vector<PosePair> pairs;
  for (size_t k = 0; k < gt.size(); ++k) {
    Pose e = transformPose(gt[k].pose, R_a, t_a);
    if (k >= 50) e.p_IinG.x() += 0.5;  // later drift must not disturb the fit
    pairs.push_back({gt[k].t_ns, e, gt[k].pose});
  }
  const auto S = computeAlignment(pairs, {AlignMode::kSe3, 50});
  ASSERT_TRUE(S.isOk()) << S.message();
  EXPECT_MATRIX_NEAR(S->R, R_a.transpose(), 1e-10);
  const auto aligned = applyAlignment(pairs, *S);
  const AteResult ate = computeAte(aligned);
  for (size_t k = 0; k < aligned.size(); ++k) {
    EXPECT_NEAR(ate.position_errors_m[k], k < 50 ? 0.0 : 0.5, 1e-9) << k;
  }
}

TEST(Align, NoneIsIdentity) {
  const auto gt = wavy(10);
  const auto pairs = test::selfPairs(gt);
  const auto S = computeAlignment(pairs, {AlignMode::kNone, 0});
  ASSERT_TRUE(S.isOk());
  EXPECT_EQ(S->R, Eigen::Matrix3d::Identity());
  EXPECT_EQ(S->t, Eigen::Vector3d::Zero());
}

TEST(Align, TooFewOrDegeneratePosesAreErrors) {
  const auto two = test::selfPairs(wavy(2));
  for (AlignMode m : {AlignMode::kSe3, AlignMode::kSim3, AlignMode::kPosYaw}) {
    const auto S = computeAlignment(two, {m, 0});
    ASSERT_FALSE(S.isOk());
    EXPECT_EQ(S.message(), alignModeName(m) + " alignment needs at least 3 matched poses, got 2");
  }
  EXPECT_TRUE(computeAlignment(two, {AlignMode::kNone, 0}).isOk());
  EXPECT_FALSE(computeAlignment({}, {AlignMode::kNone, 0}).isOk());
  // Enough poses in total but n_to_align asks for two.
  EXPECT_FALSE(computeAlignment(test::selfPairs(wavy(20)), {AlignMode::kSe3, 2}).isOk());

  std::vector<PosePair> still(5);  // estimate never moves: scale undefined
  for (size_t k = 0; k < still.size(); ++k) still[k].groundtruth.p_IinG.x() = k;
  const auto sim3 = computeAlignment(still, {AlignMode::kSim3, 0});
  ASSERT_FALSE(sim3.isOk());
  EXPECT_NE(sim3.message().find("do not move"), std::string::npos);
}

TEST(Align, ModeNamesRoundTrip) {
  for (AlignMode m : {AlignMode::kNone, AlignMode::kSe3, AlignMode::kPosYaw, AlignMode::kSim3}) {
    EXPECT_EQ(parseAlignMode(alignModeName(m)), m);
  }
  EXPECT_FALSE(parseAlignMode("SE3").has_value());
}

}  // namespace
}  // namespace dsvio::eval
