#include "core/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/numeric_jacobian.hpp"

namespace dsvio {
namespace {

Eigen::Matrix3d rotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }

TEST(Rotation, JplMatchesTrawnyClosedForm) {
  // Trawny & Roumeliotis eq. 78: a JPL quaternion [k sin(θ/2), cos(θ/2)] gives C = R(k, θ)^T, i.e.
  // it rotates frames, not vectors: for θ about z the frame's x axis reads cos θ, -sin θ.
  const double th = 0.7;
  const QuatJpl q(0, 0, std::sin(th / 2), std::cos(th / 2));
  EXPECT_MATRIX_NEAR(jplToRot(q), rotZ(th).transpose(), 1e-12);
  EXPECT_MATRIX_NEAR(rotToJpl(jplToRot(q)), q, 1e-12);
}

TEST(Rotation, JplProductComposesRotations) {
  const QuatJpl a = rotToJpl(expSO3(Eigen::Vector3d(0.3, -0.2, 0.9)));
  const QuatJpl b = rotToJpl(expSO3(Eigen::Vector3d(-1.1, 0.4, 0.2)));
  EXPECT_MATRIX_NEAR(jplToRot(jplMultiply(a, b)), jplToRot(a) * jplToRot(b), 1e-12);
  EXPECT_MATRIX_NEAR(jplToRot(jplMultiply(a, jplInverse(a))), Eigen::Matrix3d::Identity(), 1e-12);
}

TEST(Rotation, HamiltonBoundaryIsTheTransposeRelabelled) {
  const Eigen::Matrix3d R_GtoI = expSO3(Eigen::Vector3d(0.5, 1.2, -0.3));
  const QuatJpl q_GtoI = rotToJpl(R_GtoI);
  const Eigen::Quaterniond q_ItoG = jplToHamilton(q_GtoI);
  EXPECT_MATRIX_NEAR(q_ItoG.toRotationMatrix(), R_GtoI.transpose(), 1e-12);
  EXPECT_MATRIX_NEAR(hamiltonToJpl(q_ItoG), q_GtoI, 1e-12);
  // A vector in I mapped into G by the Hamilton boundary pose agrees with the JPL rotation.
  const Eigen::Vector3d v_I(1, 2, 3);
  EXPECT_MATRIX_NEAR(q_ItoG * v_I, jplToRot(q_GtoI).transpose() * v_I, 1e-12);
}

TEST(Rotation, SmallAngleErrorConvention) {
  // q = δq ⊗ q̂ with δq from δθ gives R ≈ (I - [δθ]×) R̂ to first order.
  const QuatJpl q_hat = rotToJpl(expSO3(Eigen::Vector3d(0.2, 0.1, -0.4)));
  const Eigen::Vector3d dth(1e-4, -2e-4, 3e-4);
  const Eigen::Matrix3d R = jplToRot(jplMultiply(jplFromSmallAngle(dth), q_hat));
  const Eigen::Matrix3d R_lin = (Eigen::Matrix3d::Identity() - skew(dth)) * jplToRot(q_hat);
  EXPECT_MATRIX_NEAR(R, R_lin, 1e-7);
}

TEST(Rotation, OmegaIsTheQuaternionKinematics) {
  // d/dt C(q) = -[ω]× C(q) for the JPL q_GtoI of a body turning at ω (in I).
  const Eigen::Vector3d w(0.3, -0.5, 0.8);
  const QuatJpl q = rotToJpl(expSO3(Eigen::Vector3d(0.4, 0.2, 0.1)));
  const double dt = 1e-6;
  const QuatJpl q_next = (q + 0.5 * dt * jplOmega(w) * q).normalized();
  const Eigen::Matrix3d dC = (jplToRot(q_next) - jplToRot(q)) / dt;
  EXPECT_MATRIX_NEAR(dC, -skew(w) * jplToRot(q), 1e-5);
}

TEST(Rotation, ExpLogRoundTripIncludingNearPi) {
  const Eigen::Vector3d diag = Eigen::Vector3d(1.0, 1.0, 1.0).normalized() * 3.0;
  for (const Eigen::Vector3d& th :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1e-9, 0, 0), Eigen::Vector3d(0.3, -0.2, 0.1),
        Eigen::Vector3d(0, 0, M_PI - 1e-6), diag}) {
    EXPECT_MATRIX_NEAR(logSO3(expSO3(th)), th, 1e-9);
    const Eigen::Vector3d axis = th.norm() > 0 ? th.normalized() : Eigen::Vector3d::UnitX();
    EXPECT_MATRIX_NEAR(expSO3(th), Eigen::AngleAxisd(th.norm(), axis).matrix(), 1e-12);
  }
}

TEST(Rotation, SkewIsCrossProduct) {
  const Eigen::Vector3d a(1, -2, 3), b(-0.5, 4, 2);
  EXPECT_MATRIX_NEAR(skew(a) * b, a.cross(b), 1e-15);
}

TEST(Rotation, OrthonormalizeProjectsToSO3) {
  Eigen::Matrix3d M = expSO3(Eigen::Vector3d(0.1, 0.2, 0.3));
  M(0, 1) += 1e-3;
  const Eigen::Matrix3d R = orthonormalize(M);
  EXPECT_MATRIX_NEAR(R.transpose() * R, Eigen::Matrix3d::Identity(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_LT((R - M).norm(), 1e-3);
}

}  // namespace
}  // namespace dsvio
