// Helpers of the IMU synthesis tests: synthesis that must succeed, the noise-free configuration,
// and dead reckoning of the samples back onto the trajectory they were made from.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <string>
#include <utility>
#include <vector>

#include "sim/imu_synth.hpp"
#include "sim/trajectory.hpp"

namespace dsvio::test {

inline sim::SynthesizedImu synthOrDie(const sim::Trajectory& traj, TimeNs t0, TimeNs t1,
                                      const sim::ImuSynthConfig& c) {
  Expected<sim::SynthesizedImu> imu = sim::synthesizeImu(traj, t0, t1, c);
  EXPECT_TRUE(imu.isOk()) << (imu.isOk() ? "" : imu.message());
  return std::move(imu).value();
}

inline sim::ImuSynthConfig noiseFree() {
  sim::ImuSynthConfig c;
  c.noise_scale = 0.0;
  return c;
}

// Dead reckoning on the samples: RK4 with mid-interval values from a 4-point cubic
// (Catmull-Rom-like) interpolation of the 200 Hz measurements.
struct NavState {
  Eigen::Quaterniond q_ItoG;
  Eigen::Vector3d v_IinG, p_IinG;
};

inline NavState integrate(const sim::SynthesizedImu& imu, const sim::KinematicState& start,
                          const Eigen::Vector3d& g) {
  const std::vector<ImuSample>& s = imu.imu;
  auto mid = [&](size_t k, auto member) -> Eigen::Vector3d {
    if (k == 0 || k + 2 >= s.size()) return 0.5 * (s[k].*member + s[k + 1].*member);
    return (9.0 * (s[k].*member + s[k + 1].*member) - (s[k - 1].*member) - (s[k + 2].*member)) /
           16.0;
  };
  struct Deriv {
    Eigen::Vector4d dq;
    Eigen::Vector3d dv, dp;
  };
  auto f = [&](const Eigen::Vector4d& q, const Eigen::Vector3d& v, const Eigen::Vector3d& w,
               const Eigen::Vector3d& a) {
    const Eigen::Quaterniond qq(q(3), q(0), q(1), q(2));
    const Eigen::Quaterniond dq = qq * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
    Deriv d;
    d.dq = 0.5 * dq.coeffs();  // xyzw
    d.dv = qq.normalized().toRotationMatrix() * a + g;
    d.dp = v;
    return d;
  };
  Eigen::Vector4d q = start.pose.q_ItoG.coeffs();
  Eigen::Vector3d v = start.v_IinG, p = start.pose.p_IinG;
  for (size_t k = 0; k + 1 < s.size(); ++k) {
    const double h = nsToSec(s[k + 1].t_ns - s[k].t_ns);
    const Eigen::Vector3d wm = mid(k, &ImuSample::w_radps), am = mid(k, &ImuSample::a_mps2);
    const Deriv k1 = f(q, v, s[k].w_radps, s[k].a_mps2);
    const Deriv k2 = f(q + 0.5 * h * k1.dq, v + 0.5 * h * k1.dv, wm, am);
    const Deriv k3 = f(q + 0.5 * h * k2.dq, v + 0.5 * h * k2.dv, wm, am);
    const Deriv k4 = f(q + h * k3.dq, v + h * k3.dv, s[k + 1].w_radps, s[k + 1].a_mps2);
    q += h / 6.0 * (k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq);
    q.normalize();
    p += h / 6.0 * (k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp);
    v += h / 6.0 * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);
  }
  return {Eigen::Quaterniond(q(3), q(0), q(1), q(2)), v, p};
}

inline void expectDeadReckoningMatches(const sim::Trajectory& traj, TimeNs t0, double duration_s) {
  const TimeNs t1 = t0 + secToNs(duration_s);
  const sim::ImuSynthConfig c = noiseFree();
  const sim::SynthesizedImu imu = synthOrDie(traj, t0, t1, c);
  const NavState end = integrate(imu, traj.evaluate(t0), c.gravity_G);
  const sim::KinematicState truth = traj.evaluate(imu.imu.back().t_ns);
  const double p_err = (end.p_IinG - truth.pose.p_IinG).norm();
  ::testing::Test::RecordProperty("position_error_m", std::to_string(p_err));
  EXPECT_LT(p_err, 0.01);
  EXPECT_LT((end.v_IinG - truth.v_IinG).norm(), 2e-3);
  EXPECT_LT(end.q_ItoG.angularDistance(truth.pose.q_ItoG), 1e-4);
  // The motion is real: it went somewhere.
  EXPECT_GT((truth.pose.p_IinG - traj.evaluate(t0).pose.p_IinG).norm() +
                (truth.v_IinG - traj.evaluate(t0).v_IinG).norm(),
            0.2);
}

}  // namespace dsvio::test
