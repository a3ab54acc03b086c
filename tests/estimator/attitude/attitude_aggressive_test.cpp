// Stage 1 alone (AttitudeFilter) on the simulator's `aggressive` profile (up to 3 rad/s and
// 10 m/s² in a room), with EuRoC IMU noise and biases: it must not diverge. The tilt error
// (angle between the estimated and true gravity directions in the body) stays bounded over the
// whole run, the filter's orientation covariance stays finite and positive, and the gate keeps it
// well below the ungated filter, which the accelerations pull off. Bounded is not accurate: the
// norm gate cannot see accelerations perpendicular to gravity (‖a_m‖ ≈ g + a²/2g), which pull the
// tilt by about a/g; measured mean 6.6-10°, max 21-28°, against 2.0-2.9° / 4.4-6.2° for gyro-only
// integration from the same start (printed). Stage 1 alone is a low-dynamics tilt estimator.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/rotation.hpp"
#include "estimator/attitude/attitude_filter.hpp"
#include "sim/imu_synth.hpp"
#include "sim/profiles.hpp"
#include "sim/trajectory.hpp"

namespace dsvio::estimator {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct TiltRun {
  double max_deg = 0, mean_deg = 0, last_deg = 0;
  bool covariance_ok = true;
  std::uint64_t updates = 0, gated = 0;
};

TiltRun runAggressive(const GravityUpdateConfig& gravity, std::uint64_t seed, double seconds) {
  const auto poses = sim::makeProfile("aggressive", seconds, seed);
  EXPECT_TRUE(poses.isOk());
  const auto traj = sim::Trajectory::fit(*poses);
  EXPECT_TRUE(traj.isOk());
  sim::ImuSynthConfig ic;
  ic.seed = seed;
  ic.initial_b_g_std = 0.005;
  ic.initial_b_a_std = 0.05;
  const auto imu = sim::synthesizeImu(*traj, traj->startNs(), traj->endNs(), ic);
  EXPECT_TRUE(imu.isOk());
  AttitudeFilterConfig cfg;
  cfg.imu_noise = ic.noise;
  cfg.gravity = gravity;
  cfg.gravity.window_s = 0.0;  // the single-sample form (windowed: attitude_real_imu_test.cpp)
  AttitudeFilter f(cfg);
  const sim::KinematicState s0 = traj->evaluate(imu->imu.front().t_ns);
  // Start with a 3° tilt error and zero gyro bias (the truth has ~0.005 rad/s).
  const Eigen::Matrix3d R0 = jplToRot(hamiltonToJpl(s0.pose.q_ItoG));
  const Eigen::Matrix3d R_err = expSO3(Eigen::Vector3d(3.0 * kDeg, 0, 0));
  Mat6 P = Mat6::Zero();
  P.topLeftCorner<3, 3>() = std::pow(5.0 * kDeg, 2) * Eigen::Matrix3d::Identity();
  P.bottomRightCorner<3, 3>() = std::pow(0.01, 2) * Eigen::Matrix3d::Identity();
  EXPECT_TRUE(f.initialize(s0.t_ns, rotToJpl(R_err * R0), Eigen::Vector3d::Zero(), P).isOk());
  TiltRun out;
  const Eigen::Vector3d up(0, 0, 1);
  size_t n = 0;
  for (const ImuSample& s : imu->imu) {
    if (!f.processImu(s).isOk()) continue;
    const Eigen::Matrix3d R_true = jplToRot(hamiltonToJpl(traj->evaluate(s.t_ns).pose.q_ItoG));
    const Eigen::Vector3d g_true = R_true * up, g_est = f.rGtoI() * up;
    const double tilt = std::atan2(g_true.cross(g_est).norm(), g_true.dot(g_est)) / kDeg;
    out.max_deg = std::max(out.max_deg, tilt);
    out.mean_deg += tilt;
    out.last_deg = tilt;
    ++n;
    const Eigen::Matrix3d Pt = f.covariance().topLeftCorner<3, 3>();
    if (!Pt.allFinite() || Pt.diagonal().minCoeff() <= 0) out.covariance_ok = false;
  }
  out.mean_deg /= std::max<size_t>(n, 1);
  out.updates = f.stats().updates;
  out.gated = f.stats().gated;
  EXPECT_GT(n, imu->imu.size() - 2);
  return out;
}

TEST(AttitudeFilter, DoesNotDivergeUnderTheAggressiveProfile) {
  GravityUpdateConfig ungated, gyro_only;
  ungated.gate_mps2 = 1e9;
  ungated.inflation = 0.0;
  gyro_only.gate_mps2 = 1e-12;
  for (std::uint64_t seed : {1u, 2u}) {
    const TiltRun g = runAggressive({}, seed, 60.0);
    const TiltRun u = runAggressive(ungated, seed, 60.0);
    const TiltRun o = runAggressive(gyro_only, seed, 60.0);
    std::cout << "aggressive seed " << seed << ", 60 s: tilt error mean/max/last [deg] gated "
              << g.mean_deg << " / " << g.max_deg << " / " << g.last_deg << " (" << g.updates
              << " updates, " << g.gated << " gated), ungated " << u.mean_deg << " / " << u.max_deg
              << ", gyro only " << o.mean_deg << " / " << o.max_deg << "\n";
    EXPECT_TRUE(g.covariance_ok);
    EXPECT_GT(g.updates, 0u);
    EXPECT_GT(g.gated, 0u);
    EXPECT_LT(g.max_deg, 35.0);  // bounded (ungated: up to 94°)
    EXPECT_LT(g.last_deg, 15.0);
    EXPECT_LT(g.mean_deg, 0.5 * u.mean_deg);
  }
}

}  // namespace
}  // namespace dsvio::estimator
