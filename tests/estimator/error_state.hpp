// Test helpers: apply and measure error-state perturbations with the estimator's JPL convention
// (R = (I - [δθ]×) R̂, i.e. q = δq ⊗ q̂; everything else additive).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "core/rotation.hpp"
#include "estimator/state/msckf_types.hpp"

namespace dsvio::estimator::test {

inline QuatJpl perturbQuat(const QuatJpl& q, const Eigen::Vector3d& dtheta) {
  return jplMultiply(jplFromSmallAngle(dtheta), q);
}

// δθ with R_a = (I - [δθ]×) R_b to first order: δθ = -log(R_a R_bᵀ).
inline Eigen::Vector3d quatError(const QuatJpl& q_a, const QuatJpl& q_b) {
  return -logSO3(jplToRot(q_a) * jplToRot(q_b).transpose());
}

// A random symmetric positive-definite 15x15 covariance (the IMU block), fixed by the seed.
inline Mat15 randomSpd15(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Mat15 A;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) A(i, j) = 0.1 * n(rng);
  return A * A.transpose() + 0.01 * Mat15::Identity();
}

inline ImuState boxplus(const ImuState& x, const Vec15& d) {
  ImuState y = x;
  y.q_GtoI = perturbQuat(x.q_GtoI, d.segment<3>(kOffTheta));
  y.b_g += d.segment<3>(kOffBg);
  y.v_IinG += d.segment<3>(kOffV);
  y.b_a += d.segment<3>(kOffBa);
  y.p_IinG += d.segment<3>(kOffP);
  return y;
}

inline Vec15 boxminus(const ImuState& a, const ImuState& b) {
  Vec15 d;
  d.segment<3>(kOffTheta) = quatError(a.q_GtoI, b.q_GtoI);
  d.segment<3>(kOffBg) = a.b_g - b.b_g;
  d.segment<3>(kOffV) = a.v_IinG - b.v_IinG;
  d.segment<3>(kOffBa) = a.b_a - b.b_a;
  d.segment<3>(kOffP) = a.p_IinG - b.p_IinG;
  return d;
}

// A generic, well-conditioned test IMU state.
inline ImuState sampleImuState() {
  ImuState x;
  x.t_ns = 1'000'000'000;
  x.q_GtoI = jplNormalize(QuatJpl(0.3, -0.5, 0.2, 0.8));
  x.b_g = Eigen::Vector3d(0.01, -0.02, 0.015);
  x.v_IinG = Eigen::Vector3d(0.7, -0.4, 0.2);
  x.b_a = Eigen::Vector3d(0.05, 0.1, -0.08);
  x.p_IinG = Eigen::Vector3d(1.0, 2.0, -0.5);
  return x;
}

}  // namespace dsvio::estimator::test
