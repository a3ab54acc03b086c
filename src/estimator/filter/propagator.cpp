#include "estimator/filter/propagator.hpp"

#include <algorithm>

namespace dsvio::estimator {
namespace {

// The mean's derivative at one point of (q, v, p); biases are constant.
struct Derivative {
  Eigen::Vector4d dq;
  Eigen::Vector3d dv;
  Eigen::Vector3d dp;
};

struct Point {
  Eigen::Vector4d q;  // JPL q_GtoI, not necessarily unit inside the RK4 stages
  Eigen::Vector3d v;
  Eigen::Vector3d p;
};

Derivative derivative(const Point& y, const Eigen::Vector3d& w_hat, const Eigen::Vector3d& a_hat,
                      const Eigen::Vector3d& g_G, Eigen::Matrix3d* R_GtoI_out) {
  const Eigen::Matrix3d R_GtoI = jplToRot(y.q);
  Derivative d;
  d.dq = 0.5 * jplOmega(w_hat) * y.q;
  d.dv = R_GtoI.transpose() * a_hat + g_G;
  d.dp = y.v;
  *R_GtoI_out = R_GtoI;
  return d;
}

Point advance(const Point& y, const Derivative& d, double h) {
  return {y.q + h * d.dq, y.v + h * d.dv, y.p + h * d.dp};
}

// F · M using F's block structure (rows 3-5 and 9-11 of F are zero).
Mat15 applyF(const Eigen::Matrix3d& R_GtoI, const Eigen::Vector3d& w_hat,
             const Eigen::Vector3d& a_hat, const Mat15& M) {
  Mat15 out;
  const Eigen::Matrix3d Rt = R_GtoI.transpose();
  out.middleRows<3>(kOffTheta) =
      -skew(w_hat) * M.middleRows<3>(kOffTheta) - M.middleRows<3>(kOffBg);
  out.middleRows<3>(kOffBg).setZero();
  out.middleRows<3>(kOffV) =
      -Rt * (skew(a_hat) * M.middleRows<3>(kOffTheta) + M.middleRows<3>(kOffBa));
  out.middleRows<3>(kOffBa).setZero();
  out.middleRows<3>(kOffP) = M.middleRows<3>(kOffV);
  return out;
}

}  // namespace

ImuPropagator::ImuPropagator(const ImuNoise& noise, double gravity_mps2)
    : g_G_(0.0, 0.0, -gravity_mps2) {
  setNoise(noise);
}

void ImuPropagator::setNoise(const ImuNoise& noise) {
  noise_ = noise;
  gyro_var_.setConstant(noise.gyro_noise_density * noise.gyro_noise_density);
  accel_var_.setConstant(noise.accel_noise_density * noise.accel_noise_density);
  accel_isotropic_ = true;
}

void ImuPropagator::setAxisDensities(const Eigen::Vector3d& gyro_density,
                                     const Eigen::Vector3d& accel_density) {
  gyro_var_ = gyro_density.cwiseAbs2();
  accel_var_ = accel_density.cwiseAbs2();
  accel_isotropic_ = accel_var_.minCoeff() == accel_var_.maxCoeff();
}

Mat15 ImuPropagator::continuousF(const Eigen::Matrix3d& R_GtoI, const Eigen::Vector3d& w_hat,
                                 const Eigen::Vector3d& a_hat) {
  return applyF(R_GtoI, w_hat, a_hat, Mat15::Identity());
}

Eigen::Matrix<double, kImuErrorDim, 12> ImuPropagator::continuousG(const Eigen::Matrix3d& R_GtoI) {
  Eigen::Matrix<double, kImuErrorDim, 12> G = Eigen::Matrix<double, kImuErrorDim, 12>::Zero();
  G.block<3, 3>(kOffTheta, 0) = -Eigen::Matrix3d::Identity();
  G.block<3, 3>(kOffBg, 3) = Eigen::Matrix3d::Identity();
  G.block<3, 3>(kOffV, 6) = -R_GtoI.transpose();
  G.block<3, 3>(kOffBa, 9) = Eigen::Matrix3d::Identity();
  return G;
}

Mat15 ImuPropagator::continuousNoise() const {
  Vec15 d = Vec15::Zero();
  d.segment<3>(kOffTheta) = gyro_var_;
  d.segment<3>(kOffBg).setConstant(noise_.gyro_random_walk * noise_.gyro_random_walk);
  // Per-axis accelerometer densities: their mean here (the orientation-free part).
  d.segment<3>(kOffV).setConstant(accel_isotropic_ ? accel_var_[0] : accel_var_.mean());
  d.segment<3>(kOffBa).setConstant(noise_.accel_random_walk * noise_.accel_random_walk);
  return d.asDiagonal();
}

Mat15 ImuPropagator::continuousNoise(const Eigen::Matrix3d& R_GtoI) const {
  Mat15 D = continuousNoise();
  if (!accel_isotropic_) {
    D.block<3, 3>(kOffV, kOffV) = R_GtoI.transpose() * accel_var_.asDiagonal() * R_GtoI;
  }
  return D;
}

PropagationResult ImuPropagator::propagate(const ImuState& x, const ImuSample& u0,
                                           const ImuSample& u1) const {
  const double h = nsToSec(u1.t_ns - u0.t_ns);
  const Eigen::Vector3d w0 = u0.w_radps - x.b_g, w1 = u1.w_radps - x.b_g;
  const Eigen::Vector3d a0 = u0.a_mps2 - x.b_a, a1 = u1.a_mps2 - x.b_a;
  const Eigen::Vector3d wm = 0.5 * (w0 + w1), am = 0.5 * (a0 + a1);

  // RK4 stages of the mean; the stage rotations feed the variational equations.
  Eigen::Matrix3d R1, R2, R3, R4;
  const Point y0{x.q_GtoI, x.v_IinG, x.p_IinG};
  const Derivative k1 = derivative(y0, w0, a0, g_G_, &R1);
  const Point y2 = advance(y0, k1, 0.5 * h);
  const Derivative k2 = derivative(y2, wm, am, g_G_, &R2);
  const Point y3 = advance(y0, k2, 0.5 * h);
  const Derivative k3 = derivative(y3, wm, am, g_G_, &R3);
  const Point y4 = advance(y0, k3, h);
  const Derivative k4 = derivative(y4, w1, a1, g_G_, &R4);

  PropagationResult out;
  out.state = x;
  out.state.t_ns = u1.t_ns;
  out.state.q_GtoI = jplNormalize(x.q_GtoI + h / 6.0 * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq));
  out.state.v_IinG = x.v_IinG + h / 6.0 * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
  out.state.p_IinG = x.p_IinG + h / 6.0 * (k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp);

  // Φ: RK4 on Φ̇ = F Φ, Φ(t0) = I.
  const Mat15 I = Mat15::Identity();
  const Mat15 K1 = applyF(R1, w0, a0, I);
  const Mat15 K2 = applyF(R2, wm, am, I + 0.5 * h * K1);
  const Mat15 K3 = applyF(R3, wm, am, I + 0.5 * h * K2);
  const Mat15 K4 = applyF(R4, w1, a1, I + h * K3);
  out.Phi = I + h / 6.0 * (K1 + 2.0 * K2 + 2.0 * K3 + K4);

  // Q_d: RK4 on Ṗ = F P + P Fᵀ + D, P(t0) = 0.
  auto rhs = [&](const Eigen::Matrix3d& R, const Eigen::Vector3d& w, const Eigen::Vector3d& a,
                 const Mat15& P) -> Mat15 {
    const Mat15 FP = applyF(R, w, a, P);
    return FP + FP.transpose() + continuousNoise(R);
  };
  const Mat15 L1 = continuousNoise(R1);  // P(t0) = 0
  const Mat15 L2 = rhs(R2, wm, am, 0.5 * h * L1);
  const Mat15 L3 = rhs(R3, wm, am, 0.5 * h * L2);
  const Mat15 L4 = rhs(R4, w1, a1, h * L3);
  const Mat15 Q = h / 6.0 * (L1 + 2.0 * L2 + 2.0 * L3 + L4);
  out.Q = 0.5 * (Q + Q.transpose());
  return out;
}

ImuSample imuInputAt(const ImuSample& a, const ImuSample& b, TimeNs t_ns) {
  ImuSample out = b;
  out.t_ns = t_ns;
  if (b.t_ns > a.t_ns && t_ns < b.t_ns) {
    const double s = std::max(0.0, nsToSec(t_ns - a.t_ns) / nsToSec(b.t_ns - a.t_ns));
    out.w_radps = (1.0 - s) * a.w_radps + s * b.w_radps;
    out.a_mps2 = (1.0 - s) * a.a_mps2 + s * b.a_mps2;
  }
  return out;
}

ImuState propagateMean(const ImuState& x, const ImuSample& u0, const ImuSample& u1,
                       const Eigen::Vector3d& g_G) {
  const double h = nsToSec(u1.t_ns - u0.t_ns);
  const Eigen::Vector3d w0 = u0.w_radps - x.b_g, w1 = u1.w_radps - x.b_g;
  const Eigen::Vector3d a0 = u0.a_mps2 - x.b_a, a1 = u1.a_mps2 - x.b_a;
  const Eigen::Vector3d wm = 0.5 * (w0 + w1), am = 0.5 * (a0 + a1);
  Eigen::Matrix3d R;  // stage rotations, unused here
  const Point y0{x.q_GtoI, x.v_IinG, x.p_IinG};
  const Derivative k1 = derivative(y0, w0, a0, g_G, &R);
  const Point y2 = advance(y0, k1, 0.5 * h);
  const Derivative k2 = derivative(y2, wm, am, g_G, &R);
  const Point y3 = advance(y0, k2, 0.5 * h);
  const Derivative k3 = derivative(y3, wm, am, g_G, &R);
  const Point y4 = advance(y0, k3, h);
  const Derivative k4 = derivative(y4, w1, a1, g_G, &R);
  ImuState out = x;
  out.t_ns = u1.t_ns;
  out.q_GtoI = jplNormalize(x.q_GtoI + h / 6.0 * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq));
  out.v_IinG = x.v_IinG + h / 6.0 * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
  out.p_IinG = x.p_IinG + h / 6.0 * (k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp);
  return out;
}

void applyObservabilityConstraint(const ImuNullState& null_k, const ImuState& x_k1, double dt_s,
                                  const Eigen::Vector3d& g_G, Mat15* Phi) {
  const Eigen::Matrix3d R_null = jplToRot(null_k.q_GtoI);
  const Eigen::Matrix3d R_k1 = jplToRot(x_k1.q_GtoI);
  Phi->block<3, 3>(kOffTheta, kOffTheta) = R_k1 * R_null.transpose();

  const Eigen::Vector3d u = R_null * g_G;
  const Eigen::RowVector3d s = u.transpose() / u.squaredNorm();  // (uᵀu)⁻¹ uᵀ
  // Closest A' to A with A' u = w: A' = A - (A u - w) s.
  const Eigen::Matrix3d A1 = Phi->block<3, 3>(kOffV, kOffTheta);
  const Eigen::Vector3d w1 = skew(null_k.v_IinG - x_k1.v_IinG) * g_G;
  Phi->block<3, 3>(kOffV, kOffTheta) = A1 - (A1 * u - w1) * s;
  const Eigen::Matrix3d A2 = Phi->block<3, 3>(kOffP, kOffTheta);
  const Eigen::Vector3d w2 = skew(dt_s * null_k.v_IinG + null_k.p_IinG - x_k1.p_IinG) * g_G;
  Phi->block<3, 3>(kOffP, kOffTheta) = A2 - (A2 * u - w2) * s;
}

Eigen::Matrix<double, kImuErrorDim, 4> imuNullspace(const QuatJpl& q_GtoI,
                                                    const Eigen::Vector3d& v_IinG,
                                                    const Eigen::Vector3d& p_IinG,
                                                    const Eigen::Vector3d& g_G) {
  Eigen::Matrix<double, kImuErrorDim, 4> N = Eigen::Matrix<double, kImuErrorDim, 4>::Zero();
  N.block<3, 3>(kOffP, 0) = Eigen::Matrix3d::Identity();
  N.block<3, 1>(kOffTheta, 3) = jplToRot(q_GtoI) * g_G;
  N.block<3, 1>(kOffV, 3) = -skew(v_IinG) * g_G;
  N.block<3, 1>(kOffP, 3) = -skew(p_IinG) * g_G;
  return N;
}

}  // namespace dsvio::estimator
