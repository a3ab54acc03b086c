#include "estimator/init/preintegration.hpp"

#include <cmath>

#include "core/rotation.hpp"

namespace dsvio::estimator {
namespace {

constexpr const char* kWhere = "estimator/preintegration";

// Right Jacobian of SO(3): Exp(θ + δ) ≈ Exp(θ) Exp(Jr(θ) δ).
Eigen::Matrix3d rightJacobian(const Eigen::Vector3d& theta) {
  const double a = theta.norm();
  const Eigen::Matrix3d K = skew(theta);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * K;
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(a)) / (a * a) * K +
         (a - std::sin(a)) / (a * a * a) * K * K;
}

ImuSample lerp(const ImuSample& s0, const ImuSample& s1, TimeNs t) {
  const double u = static_cast<double>(t - s0.t_ns) / static_cast<double>(s1.t_ns - s0.t_ns);
  ImuSample s;
  s.t_ns = t;
  s.w_radps = (1.0 - u) * s0.w_radps + u * s1.w_radps;
  s.a_mps2 = (1.0 - u) * s0.a_mps2 + u * s1.a_mps2;
  return s;
}

// The inputs at t: interpolated inside the data, the nearest end sample held just outside.
bool sampleAt(const std::vector<ImuSample>& imu, TimeNs t, TimeNs max_hold_ns, ImuSample* out) {
  if (imu.empty()) return false;
  if (t <= imu.front().t_ns) {
    if (imu.front().t_ns - t > max_hold_ns) return false;
    *out = imu.front();
    out->t_ns = t;
    return true;
  }
  if (t >= imu.back().t_ns) {
    if (t - imu.back().t_ns > max_hold_ns) return false;
    *out = imu.back();
    out->t_ns = t;
    return true;
  }
  size_t lo = 0, hi = imu.size() - 1;  // imu[lo].t < t < imu[hi].t
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    (imu[mid].t_ns <= t ? lo : hi) = mid;
  }
  *out = imu[lo].t_ns == t ? imu[lo] : lerp(imu[lo], imu[hi], t);
  return true;
}

}  // namespace

Expected<Preintegrated> preintegrate(const std::vector<ImuSample>& imu, TimeNs t0_ns, TimeNs t1_ns,
                                     const Eigen::Vector3d& b_g, const Eigen::Vector3d& b_a,
                                     const ImuNoise& noise, double max_hold_s) {
  if (t1_ns <= t0_ns) return makeError(kWhere, "the interval is empty");
  const TimeNs hold_ns = secToNs(max_hold_s);
  std::vector<ImuSample> s(1);
  if (!sampleAt(imu, t0_ns, hold_ns, &s[0])) return makeError(kWhere, "no IMU data at the start");
  for (const ImuSample& u : imu) {
    if (u.t_ns > t0_ns && u.t_ns < t1_ns) s.push_back(u);
  }
  ImuSample last;
  if (!sampleAt(imu, t1_ns, hold_ns, &last)) return makeError(kWhere, "no IMU data at the end");
  s.push_back(last);

  Preintegrated p;
  p.b_g = b_g;
  p.b_a = b_a;
  const double var_g = noise.gyro_noise_density * noise.gyro_noise_density;
  const double var_a = noise.accel_noise_density * noise.accel_noise_density;
  for (size_t k = 0; k + 1 < s.size(); ++k) {
    const double dt = nsToSec(s[k + 1].t_ns - s[k].t_ns);
    if (dt <= 0.0) continue;
    if (dt > 0.1) return makeError(kWhere, "IMU gap of more than 0.1 s");
    // Midpoint inputs: the rotation is applied at mid-interval to the mean specific force.
    const Eigen::Vector3d w = 0.5 * (s[k].w_radps + s[k + 1].w_radps) - b_g;
    const Eigen::Vector3d a = 0.5 * (s[k].a_mps2 + s[k + 1].a_mps2) - b_a;
    const Eigen::Vector3d theta = w * dt;
    const Eigen::Matrix3d dRk = expSO3(theta);
    const Eigen::Matrix3d Jr = rightJacobian(theta);
    const Eigen::Matrix3d R = p.dR * expSO3(0.5 * theta);  // rotation at mid-interval
    const Eigen::Matrix3d Ra = R * skew(a);

    // Covariance: x = [δθ, δβ, δα], x' = A x + B n with discrete noise densities / dt.
    Eigen::Matrix<double, 9, 9> A = Eigen::Matrix<double, 9, 9>::Identity();
    A.block<3, 3>(0, 0) = dRk.transpose();
    A.block<3, 3>(3, 0) = -Ra * dt;
    A.block<3, 3>(6, 0) = -0.5 * Ra * dt * dt;
    A.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity() * dt;
    Eigen::Matrix<double, 9, 3> Bg = Eigen::Matrix<double, 9, 3>::Zero();
    Eigen::Matrix<double, 9, 3> Ba = Eigen::Matrix<double, 9, 3>::Zero();
    Bg.block<3, 3>(0, 0) = Jr * dt;
    Ba.block<3, 3>(3, 0) = R * dt;
    Ba.block<3, 3>(6, 0) = 0.5 * R * dt * dt;
    p.cov = A * p.cov * A.transpose() + (var_g / dt) * Bg * Bg.transpose() +
            (var_a / dt) * Ba * Ba.transpose();

    // Bias Jacobians (before the mean update: they use the old β and ΔR).
    p.dalpha_dba += p.dbeta_dba * dt - 0.5 * R * dt * dt;
    p.dalpha_dbg += p.dbeta_dbg * dt - 0.5 * Ra * p.dR_dbg * dt * dt;
    p.dbeta_dba -= R * dt;
    p.dbeta_dbg -= Ra * p.dR_dbg * dt;
    p.dR_dbg = dRk.transpose() * p.dR_dbg - Jr * dt;

    p.alpha += p.beta * dt + 0.5 * R * a * dt * dt;
    p.beta += R * a * dt;
    p.dR = orthonormalize(p.dR * dRk);
    p.dt_s += dt;
  }
  return p;
}

Eigen::Matrix3d correctedDeltaR(const Preintegrated& p, const Eigen::Vector3d& dbg) {
  return p.dR * expSO3(p.dR_dbg * dbg);
}

Eigen::Vector3d correctedBeta(const Preintegrated& p, const Eigen::Vector3d& dbg,
                              const Eigen::Vector3d& dba) {
  return p.beta + p.dbeta_dbg * dbg + p.dbeta_dba * dba;
}

Eigen::Vector3d correctedAlpha(const Preintegrated& p, const Eigen::Vector3d& dbg,
                               const Eigen::Vector3d& dba) {
  return p.alpha + p.dalpha_dbg * dbg + p.dalpha_dba * dba;
}

}  // namespace dsvio::estimator
