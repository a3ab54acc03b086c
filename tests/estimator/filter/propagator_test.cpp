#include "estimator/filter/propagator.hpp"

#include <gtest/gtest.h>

#include "common/numeric_jacobian.hpp"
#include "error_state.hpp"

namespace dsvio::estimator {
namespace {

using test::boxminus;
using test::boxplus;

ImuSample sample(TimeNs t_ns, const Eigen::Vector3d& w, const Eigen::Vector3d& a) {
  ImuSample s;
  s.t_ns = t_ns;
  s.w_radps = w;
  s.a_mps2 = a;
  return s;
}

struct Interval {
  ImuSample u0, u1;
};

Interval sampleInterval(const ImuState& x, double dt_s) {
  return {sample(x.t_ns, Eigen::Vector3d(0.4, -0.9, 0.6), Eigen::Vector3d(1.5, 9.2, -2.0)),
          sample(x.t_ns + secToNs(dt_s), Eigen::Vector3d(0.5, -0.7, 0.8),
                 Eigen::Vector3d(1.2, 9.6, -1.6))};
}

TEST(Propagator, PhiMatchesFiniteDifferencesOfTheMeanPropagation) {
  const ImuPropagator prop(ImuNoise{}, 9.81);
  const ImuState x = test::sampleImuState();
  // Φ is RK4 on the variational equation in error-state coordinates; the Jacobian of the RK4 map
  // on quaternions differs from it by the RK4 truncation error, which at 5 ms is below the
  // finite-difference noise (~1e-9) and at 50 ms about 1e-6 (both about as far from the exact
  // flow).
  for (const auto& [dt, tol] : {std::pair{0.005, 2e-9}, std::pair{0.05, 2e-6}}) {
    const Interval in = sampleInterval(x, dt);
    const PropagationResult res = prop.propagate(x, in.u0, in.u1);
    const auto f = [&](const Vec15& d) -> Vec15 {
      return boxminus(prop.propagate(boxplus(x, d), in.u0, in.u1).state, res.state);
    };
    const Mat15 Phi_num = dsvio::test::numericJacobian<15, 15>(f, Vec15::Zero(), 1e-6);
    SCOPED_TRACE(dt);
    EXPECT_MATRIX_NEAR(res.Phi, Phi_num, tol);
  }
}

TEST(Propagator, PhiForTinyStepIsIdentityPlusFdt) {
  const ImuPropagator prop(ImuNoise{}, 9.81);
  const ImuState x = test::sampleImuState();
  const double dt = 1e-5;
  const Eigen::Vector3d w(0.4, -0.9, 0.6), a(1.5, 9.2, -2.0);
  const PropagationResult res =
      prop.propagate(x, sample(x.t_ns, w, a), sample(x.t_ns + secToNs(dt), w, a));
  const Eigen::Matrix3d R = jplToRot(x.q_GtoI);
  const Eigen::Vector3d w_hat = w - x.b_g, a_hat = a - x.b_a;
  // F written out independently of the implementation's block products.
  Mat15 F = Mat15::Zero();
  F.block<3, 3>(0, 0) = -skew(w_hat);
  F.block<3, 3>(0, 3) = -Eigen::Matrix3d::Identity();
  F.block<3, 3>(6, 0) = -R.transpose() * skew(a_hat);
  F.block<3, 3>(6, 9) = -R.transpose();
  F.block<3, 3>(12, 6) = Eigen::Matrix3d::Identity();
  EXPECT_MATRIX_NEAR(ImuPropagator::continuousF(R, w_hat, a_hat), F, 1e-15);
  EXPECT_MATRIX_NEAR((res.Phi - Mat15::Identity()) / dt, F, 1e-3);
}

TEST(Propagator, MeanAtRestStaysAtRest) {
  const ImuPropagator prop(ImuNoise{}, 9.81);
  ImuState x = test::sampleImuState();
  x.v_IinG.setZero();
  // At rest the accelerometer measures R_GtoI (0 - g) + b_a.
  const Eigen::Vector3d a = jplToRot(x.q_GtoI) * Eigen::Vector3d(0, 0, 9.81) + x.b_a;
  ImuState y = x;
  for (int k = 0; k < 200; ++k) {
    y = prop.propagate(y, sample(y.t_ns, x.b_g, a), sample(y.t_ns + 5'000'000, x.b_g, a)).state;
  }
  EXPECT_LT(y.v_IinG.norm(), 1e-12);
  EXPECT_LT((y.p_IinG - x.p_IinG).norm(), 1e-12);
  EXPECT_LT(test::quatError(y.q_GtoI, x.q_GtoI).norm(), 1e-12);
}

TEST(Propagator, NoiseAtZeroRateHasClosedForm) {
  ImuNoise n;
  const ImuPropagator prop(n, 9.81);
  ImuState x = test::sampleImuState();
  x.b_g.setZero();
  x.b_a.setZero();
  const double dt = 0.01;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  // ω̂ = â = 0: F is constant and nilpotent enough for exact integrals of Φ D Φᵀ.
  const PropagationResult res =
      prop.propagate(x, sample(x.t_ns, zero, zero), sample(x.t_ns + secToNs(dt), zero, zero));
  const double sa2 = n.accel_noise_density * n.accel_noise_density;
  const double sg2 = n.gyro_noise_density * n.gyro_noise_density;
  const double swg2 = n.gyro_random_walk * n.gyro_random_walk;
  const double swa2 = n.accel_random_walk * n.accel_random_walk;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d Rt = jplToRot(x.q_GtoI).transpose();
  auto blk = [&](int r, int c) -> Eigen::Matrix3d { return res.Q.block<3, 3>(r, c); };
  const double t = dt, t2 = dt * dt, t3 = t2 * dt, t4 = t3 * dt, t5 = t4 * dt;
  // δθ̇ = -b̃_g - n_g; ṽ̇ = -Rᵀ b̃_a - Rᵀ n_a; ṗ̇ = ṽ.
  EXPECT_MATRIX_NEAR(blk(0, 0), (sg2 * t + swg2 * t3 / 3.0) * I, 1e-18);
  EXPECT_MATRIX_NEAR(blk(0, 3), -swg2 * t2 / 2.0 * I, 1e-18);
  EXPECT_MATRIX_NEAR(blk(3, 3), swg2 * t * I, 1e-18);
  EXPECT_MATRIX_NEAR(blk(6, 6), (sa2 * t + swa2 * t3 / 3.0) * I, 1e-16);
  EXPECT_MATRIX_NEAR(blk(6, 9), -swa2 * t2 / 2.0 * Rt, 1e-16);
  EXPECT_MATRIX_NEAR(blk(12, 6), (sa2 * t2 / 2.0 + swa2 * t4 / 8.0) * I, 1e-16);
  EXPECT_MATRIX_NEAR(blk(12, 12), (sa2 * t3 / 3.0 + swa2 * t5 / 20.0) * I, 1e-16);
  EXPECT_MATRIX_NEAR(blk(0, 6), Eigen::Matrix3d::Zero(), 1e-20);
}

TEST(Propagator, DiscreteNoiseMatchesFineIntegration) {
  // Q_d of one step equals the limit of many small steps P <- Φ P Φᵀ + Q (which converges to
  // ∫ Φ G Q_c Gᵀ Φᵀ regardless of the per-step rule); Φ itself is checked by finite differences.
  const ImuPropagator prop(ImuNoise{}, 9.81);
  const ImuState x = test::sampleImuState();
  const double dt = 0.02;
  const Interval in = sampleInterval(x, dt);
  const PropagationResult one = prop.propagate(x, in.u0, in.u1);

  const int steps = 400;
  Mat15 P = Mat15::Zero();
  ImuState y = x;
  ImuSample prev = in.u0;
  for (int i = 1; i <= steps; ++i) {
    const double s = static_cast<double>(i) / steps;
    ImuSample cur;
    cur.t_ns = x.t_ns + static_cast<TimeNs>(std::llround(s * dt * 1e9));
    cur.w_radps = (1 - s) * in.u0.w_radps + s * in.u1.w_radps;
    cur.a_mps2 = (1 - s) * in.u0.a_mps2 + s * in.u1.a_mps2;
    const PropagationResult r = prop.propagate(y, prev, cur);
    P = r.Phi * P * r.Phi.transpose() + r.Q;
    y = r.state;
    prev = cur;
  }
  const double scale = P.cwiseAbs().maxCoeff();
  EXPECT_MATRIX_NEAR(one.Q / scale, P / scale, 1e-7);
  // The position block is the smallest and the most sensitive to the quadrature rule (∝ dt³).
  const double pp = P.block<3, 3>(12, 12).norm();
  EXPECT_LT((one.Q - P).block(12, 12, 3, 3).norm(), 1e-3 * pp);
  // msckf_vio's one-point rule Φ G Q_c Gᵀ Φᵀ dt overstates it about threefold (dt³ vs dt³/3).
  const Mat15 Q_msckf = one.Phi * prop.continuousNoise() * one.Phi.transpose() * dt;
  EXPECT_GT((Q_msckf - P).block(12, 12, 3, 3).norm(), 0.5 * pp);
}

TEST(Propagator, ObservabilityConstraintMapsTheNullspace) {
  const ImuPropagator prop(ImuNoise{}, 9.81);
  const Eigen::Vector3d g = prop.gravity();
  const ImuState x_null = test::sampleImuState();
  // An update moved the estimate away from the null (pre-update) point.
  Vec15 upd;
  upd << 0.02, -0.01, 0.03, 1e-3, 2e-3, -1e-3, 0.05, -0.02, 0.04, 0.01, 0.02, -0.01, 0.1, -0.05,
      0.08;
  const ImuState x_k = boxplus(x_null, upd);
  ImuNullState null_k;
  null_k.q_GtoI = x_null.q_GtoI;
  null_k.v_IinG = x_null.v_IinG;
  null_k.p_IinG = x_null.p_IinG;

  const double dt = 0.005;
  const Interval in = sampleInterval(x_k, dt);
  PropagationResult res = prop.propagate(x_k, in.u0, in.u1);
  const auto N_k = imuNullspace(null_k.q_GtoI, null_k.v_IinG, null_k.p_IinG, g);
  const auto N_k1 = imuNullspace(res.state.q_GtoI, res.state.v_IinG, res.state.p_IinG, g);

  // Without the constraint the linearized system does not keep the nullspace.
  EXPECT_GT((res.Phi * N_k - N_k1).cwiseAbs().maxCoeff(), 1e-3);

  Mat15 Phi_oc = res.Phi;
  applyObservabilityConstraint(null_k, res.state, dt, g, &Phi_oc);
  EXPECT_MATRIX_NEAR(Phi_oc * N_k, N_k1, 1e-12);
  // The modification is small: it only moves Φ by the update's size.
  EXPECT_LT((Phi_oc - res.Phi).cwiseAbs().maxCoeff(), 0.1);

  // Without an update in between, the accurate Φ already nearly keeps the nullspace.
  null_k.q_GtoI = x_k.q_GtoI;
  null_k.v_IinG = x_k.v_IinG;
  null_k.p_IinG = x_k.p_IinG;
  const auto N_same = imuNullspace(x_k.q_GtoI, x_k.v_IinG, x_k.p_IinG, g);
  EXPECT_LT((res.Phi * N_same - N_k1).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(Propagator, NullspaceIsTheGlobalYawAndTranslation) {
  // Rotating the whole world about gravity by α (and translating by t) changes the error state
  // by N [t; α] to first order.
  const Eigen::Vector3d g(0, 0, -9.81);
  const ImuState x = test::sampleImuState();
  const auto N = imuNullspace(x.q_GtoI, x.v_IinG, x.p_IinG, g);
  const double alpha = 1e-7;
  const Eigen::Vector3d t(1e-7, -2e-7, 3e-7);
  const Eigen::Matrix3d Rw = expSO3(alpha * g);  // world rotation about the gravity axis
  ImuState y = x;
  y.q_GtoI = rotToJpl(jplToRot(x.q_GtoI) * Rw.transpose());
  y.v_IinG = Rw * x.v_IinG;
  y.p_IinG = Rw * x.p_IinG + t;
  const Vec15 d = boxminus(y, x);
  const Vec15 expected = N * Eigen::Vector4d(t.x(), t.y(), t.z(), alpha);
  EXPECT_MATRIX_NEAR(d, expected, 1e-12);
}

TEST(Propagator, InputBetweenTwoSamplesIsLinearAndHeldBeyondThem) {
  ImuSample a, b;
  a.t_ns = 1'000'000;
  b.t_ns = 6'000'000;
  a.w_radps = Eigen::Vector3d(0.1, 0.2, 0.3);
  b.w_radps = Eigen::Vector3d(0.6, -0.3, 0.3);
  a.a_mps2 = Eigen::Vector3d(1.0, 2.0, 9.0);
  b.a_mps2 = Eigen::Vector3d(2.0, 0.0, 10.0);
  const ImuSample m = imuInputAt(a, b, 2'000'000);  // a fifth of the way
  EXPECT_EQ(m.t_ns, 2'000'000);
  EXPECT_MATRIX_NEAR(m.w_radps, Eigen::Vector3d(0.2, 0.1, 0.3), 1e-15);
  EXPECT_MATRIX_NEAR(m.a_mps2, Eigen::Vector3d(1.2, 1.6, 9.2), 1e-15);
  EXPECT_EQ(imuInputAt(a, b, 500'000).w_radps, a.w_radps);  // before a: a's value
  EXPECT_EQ(imuInputAt(a, b, 7'000'000).a_mps2, b.a_mps2);  // beyond b: b's value
  EXPECT_EQ(imuInputAt(b, b, 7'000'000).a_mps2, b.a_mps2);  // one sample: held
}

}  // namespace
}  // namespace dsvio::estimator
