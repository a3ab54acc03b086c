// Stage-1 AttitudeFilter: Jacobians against finite differences, convergence from a 10° tilt error
// at rest with EuRoC noise, gyro-bias observability, and the gate under strong linear acceleration.
// DSVIO_ATT_BENCH=1 prints the cost of propagate+update per IMU sample (no timed assertion).
// These are the single-sample form's properties (GravityUpdateConfig::window_s = 0); the windowed
// form on the real IMU: attitude_real_imu_test.cpp.
#include "estimator/attitude/attitude_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "common/numeric_jacobian.hpp"
#include "error_state.hpp"
#include "estimator/msckf/msckf_estimator.hpp"
#include "estimator/msckf/stage_link.hpp"
#include "sim_world.hpp"

namespace dsvio::estimator {
namespace {

using test::perturbQuat;
using test::quatError;
using Vec6 = Eigen::Matrix<double, 6, 1>;
constexpr double kG = 9.81;
constexpr double kDeg = M_PI / 180.0;
constexpr TimeNs kDtNs = 5'000'000;  // 200 Hz

Eigen::Matrix3d rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .matrix();  // R_ItoG
}

// Tilt error [rad]: the angle between the true and estimated gravity directions in the body.
double tiltError(const Eigen::Matrix3d& R_GtoI_true, const Eigen::Matrix3d& R_GtoI_est) {
  const Eigen::Vector3d a = R_GtoI_true.col(2), b = R_GtoI_est.col(2);
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

TEST(AttitudeFilter, GravityJacobianMatchesFiniteDifferences) {
  const QuatJpl q = rotToJpl(rpy(0.3, -0.5, 1.2).transpose());
  const std::function<Eigen::Vector3d(const Eigen::Vector3d&)> f = [&](const Eigen::Vector3d& d) {
    return predictedGravityReading(jplToRot(perturbQuat(q, d)), kG);
  };
  const Eigen::Matrix3d Jn = dsvio::test::numericJacobian<3, 3>(f, Eigen::Vector3d::Zero());
  EXPECT_MATRIX_NEAR(gravityReadingJacobian(jplToRot(q), kG), Jn, 1e-7);
  // At rest the reading is +g along body "up".
  EXPECT_MATRIX_NEAR(predictedGravityReading(Eigen::Matrix3d::Identity(), kG),
                     Eigen::Vector3d(0, 0, kG), 1e-12);
}

TEST(AttitudeFilter, GravityUpdateDoesNotSeeYaw) {
  const Eigen::Matrix3d R = rpy(0.2, 0.4, -0.7).transpose();  // R_GtoI
  // A world rotation about gravity, R_GtoI' = R_GtoI Rz(α), leaves the reading unchanged ...
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()).matrix();
  EXPECT_MATRIX_NEAR(predictedGravityReading(R * Rz, kG), predictedGravityReading(R, kG), 1e-12);
  // ... and the Jacobian's column along that direction (δθ ∝ R g) is zero.
  EXPECT_MATRIX_NEAR(gravityReadingJacobian(R, kG) * R.col(2), Eigen::Vector3d::Zero(), 1e-12);
}

TEST(AttitudeFilter, TransitionMatchesFiniteDifferencesOfThePropagation) {
  AttitudeFilterConfig cfg;
  const QuatJpl q0 = rotToJpl(rpy(0.1, 0.2, 0.3).transpose());
  const Eigen::Vector3d b0(0.01, -0.02, 0.005);
  ImuSample s0, s1;
  s0.t_ns = 0;
  s1.t_ns = 20'000'000;  // a long interval makes the rotation terms visible
  s0.w_radps = Eigen::Vector3d(0.8, -1.5, 2.0);
  s1.w_radps = s0.w_radps;
  auto run = [&](const Vec6& d) {
    AttitudeFilter f(cfg);
    EXPECT_TRUE(
        f.initialize(0, perturbQuat(q0, d.head<3>()), b0 + d.tail<3>(), Mat6::Identity()).isOk());
    EXPECT_TRUE(f.propagate(s0).isOk());
    EXPECT_TRUE(f.propagate(s1).isOk());
    return f;
  };
  const AttitudeFilter ref = run(Vec6::Zero());
  const std::function<Vec6(const Vec6&)> fun = [&](const Vec6& d) {
    const AttitudeFilter f = run(d);
    Vec6 e;
    e << quatError(f.qGtoI(), ref.qGtoI()), f.gyroBias() - ref.gyroBias();
    return e;
  };
  Mat6 Phi, Q;
  attitudeTransition(ref.lastOmegaHat(), 0.02, cfg.imu_noise, &Phi, &Q);
  EXPECT_MATRIX_NEAR(Phi, (dsvio::test::numericJacobian<6, 6>(fun, Vec6::Zero(), 1e-6)), 1e-7);
  // Closed-form mean: a constant rate rotates by exp(-[ω̂ h]×).
  EXPECT_MATRIX_NEAR(ref.rGtoI(), expSO3(-(s0.w_radps - b0) * 0.02) * jplToRot(q0), 1e-12);
}

struct RestRun {
  double final_tilt = 0, max_tilt_after_3s = 0;
  bool tilt_within_3sigma = true;
  Eigen::Vector3d bias_error = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_bb = Eigen::Matrix3d::Zero();
  Eigen::Vector3d up_in_body = Eigen::Vector3d::Zero();
};

// At rest for `seconds`: a_m = R_GtoI (0,0,g) + n_a, w_m = b_g + n_g with EuRoC densities; the
// filter starts with a 10° tilt error (σ 10° per axis) and a zero bias estimate.
RestRun runAtRest(double seconds, std::uint64_t seed) {
  AttitudeFilterConfig cfg;
  cfg.gravity.window_s = 0.0;
  const ImuNoise& n = cfg.imu_noise;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto noise3 = [&](double sigma) -> Eigen::Vector3d {
    return Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)) * sigma;
  };
  const Eigen::Matrix3d R_true = rpy(0.05, -0.08, 0.7).transpose();
  const Eigen::Vector3d b_true(0.004, -0.006, 0.003);
  // 10° about a horizontal body axis.
  const Eigen::Vector3d axis = R_true.col(2).cross(Eigen::Vector3d(1, 0.3, 0)).normalized();
  const QuatJpl q_init = perturbQuat(rotToJpl(R_true), -10.0 * kDeg * axis);
  Mat6 P0 = Mat6::Zero();
  P0.topLeftCorner<3, 3>() = std::pow(10.0 * kDeg, 2) * Eigen::Matrix3d::Identity();
  P0.bottomRightCorner<3, 3>() = std::pow(0.01, 2) * Eigen::Matrix3d::Identity();
  AttitudeFilter f(cfg);
  EXPECT_TRUE(f.initialize(0, q_init, Eigen::Vector3d::Zero(), P0).isOk());
  EXPECT_NEAR(tiltError(R_true, f.rGtoI()), 10.0 * kDeg, 0.05 * kDeg);  // δq is first order
  const double sa = n.accel_noise_density * std::sqrt(200.0);
  const double sg = n.gyro_noise_density * std::sqrt(200.0);
  RestRun out;
  const int steps = static_cast<int>(seconds * 200);
  for (int k = 0; k <= steps; ++k) {
    ImuSample s;
    s.t_ns = k * kDtNs;
    s.a_mps2 = R_true.col(2) * kG + noise3(sa);
    s.w_radps = b_true + noise3(sg);
    EXPECT_TRUE(f.processImu(s).isOk());
    const double tilt = tiltError(R_true, f.rGtoI());
    if (k * 0.005 >= 3.0) out.max_tilt_after_3s = std::max(out.max_tilt_after_3s, tilt);
  }
  out.final_tilt = tiltError(R_true, f.rGtoI());
  // Tilt components of δθ: the two body axes perpendicular to up.
  const Eigen::Vector3d up = f.rGtoI().col(2);
  const Eigen::Vector3d e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  const Eigen::Vector3d dtheta = quatError(rotToJpl(R_true), f.qGtoI());
  for (const Eigen::Vector3d& e : {e1, e2}) {
    const double sigma = std::sqrt(e.dot(f.covariance().topLeftCorner<3, 3>() * e));
    out.tilt_within_3sigma = out.tilt_within_3sigma && std::abs(e.dot(dtheta)) <= 3.0 * sigma;
  }
  out.bias_error = f.gyroBias() - b_true;
  out.P_bb = f.covariance().bottomRightCorner<3, 3>();
  out.up_in_body = up;
  return out;
}

TEST(AttitudeFilter, ConvergesFromTenDegreesTiltAtRest) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const RestRun r = runAtRest(5.0, seed);
    std::cout << "seed " << seed << ": tilt after 5 s " << r.final_tilt / kDeg
              << " deg, max after 3 s " << r.max_tilt_after_3s / kDeg << " deg, bias error "
              << r.bias_error.transpose() << "\n";
    EXPECT_LT(r.max_tilt_after_3s, 0.5 * kDeg);
    EXPECT_LT(r.final_tilt, 0.5 * kDeg);
    EXPECT_TRUE(r.tilt_within_3sigma);
  }
}

TEST(AttitudeFilter, GyroBiasBecomesObservableAboutTheHorizontalAxes) {
  const RestRun r = runAtRest(20.0, 7);
  const Eigen::Vector3d up = r.up_in_body;
  const Eigen::Vector3d e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  const double s_up = std::sqrt(up.dot(r.P_bb * up));
  for (const Eigen::Vector3d& e : {e1, e2}) {
    const double s = std::sqrt(e.dot(r.P_bb * e));
    std::cout << "bias sigma horizontal " << s << " rad/s, error " << e.dot(r.bias_error) << "\n";
    EXPECT_LT(s, 0.1 * 0.01);  // from 0.01 rad/s to below a tenth of it
    EXPECT_LT(std::abs(e.dot(r.bias_error)), std::max(3.0 * s, 2e-4));
  }
  // About gravity (yaw) the bias stays unobservable: its σ hardly moves.
  std::cout << "bias sigma about up " << s_up << " rad/s\n";
  EXPECT_GT(s_up, 0.9 * 0.01);
}

// Constant attitude, horizontal acceleration a(t) = (A sin 2πft, A' cos 2πf't, 0) with magnitudes
// up to ~10 m/s², exact gyro. Returns the largest tilt error over the run.
double maxTiltUnderAcceleration(const GravityUpdateConfig& gcfg) {
  AttitudeFilterConfig cfg;
  cfg.gravity = gcfg;
  cfg.gravity.window_s = 0.0;
  const Eigen::Matrix3d R_true = rpy(0.1, 0.05, 0.3).transpose();
  Mat6 P0 = Mat6::Zero();
  P0.topLeftCorner<3, 3>() = std::pow(1.0 * kDeg, 2) * Eigen::Matrix3d::Identity();
  P0.bottomRightCorner<3, 3>() = std::pow(1e-3, 2) * Eigen::Matrix3d::Identity();
  AttitudeFilter f(cfg);
  EXPECT_TRUE(f.initialize(0, rotToJpl(R_true), Eigen::Vector3d::Zero(), P0).isOk());
  double worst = 0.0;
  for (int k = 0; k <= 200 * 20; ++k) {
    const double t = k * 0.005;
    const Eigen::Vector3d a_G(8.0 * std::sin(2 * M_PI * 0.4 * t),
                              5.0 * std::cos(2 * M_PI * 0.25 * t), 0.0);
    ImuSample s;
    s.t_ns = k * kDtNs;
    s.a_mps2 = R_true * (a_G + Eigen::Vector3d(0, 0, kG));
    s.w_radps.setZero();
    EXPECT_TRUE(f.processImu(s).isOk());
    worst = std::max(worst, tiltError(R_true, f.rGtoI()));
  }
  return worst;
}

TEST(AttitudeFilter, GateKeepsTiltUnderStrongLinearAcceleration) {
  const double gated = maxTiltUnderAcceleration(GravityUpdateConfig{});
  GravityUpdateConfig ungated;
  ungated.gate_mps2 = 1e9;
  ungated.inflation = 0.0;
  const double pulled = maxTiltUnderAcceleration(ungated);
  std::cout << "max tilt error: gated " << gated / kDeg << " deg, ungated " << pulled / kDeg
            << " deg\n";
  EXPECT_LT(gated, 3.0 * kDeg);
  EXPECT_GT(pulled, 15.0 * kDeg);
}

struct FlightTilt {
  double mean = 0, max = 0;
};

// Stage 1 alone along the synthetic world's flight (figure-eight with bob, drifting yaw; speed
// scaled, so accelerations scale with speed²), EuRoC noise and accelerometer bias, 30 s.
FlightTilt flightTilt(double speed, const GravityUpdateConfig& gravity) {
  test::SimConfig sc;
  sc.duration_s = 30.0;
  sc.speed_scale = speed;
  sc.seed = 21;
  const test::SimData sim = test::simulate(sc);
  AttitudeFilterConfig cfg;
  cfg.imu_noise = sc.imu_noise;
  cfg.gravity = gravity;
  cfg.gravity.window_s = 0.0;
  AttitudeFilter f(cfg);
  const ImuState x0 = test::truthImuState(sim, 0);
  Mat6 P0 = Mat6::Zero();
  P0.topLeftCorner<3, 3>() = std::pow(2.0 * kDeg, 2) * Eigen::Matrix3d::Identity();
  P0.bottomRightCorner<3, 3>() = std::pow(0.005, 2) * Eigen::Matrix3d::Identity();
  EXPECT_TRUE(f.initialize(x0.t_ns, x0.q_GtoI, Eigen::Vector3d::Zero(), P0).isOk());
  FlightTilt out;
  for (size_t k = 0; k < sim.imu.size(); ++k) {
    EXPECT_TRUE(f.processImu(sim.imu[k]).isOk());
    const double tilt = tiltError(jplToRot(test::truthImuState(sim, k).q_GtoI), f.rGtoI());
    out.max = std::max(out.max, tilt);
    out.mean += tilt / sim.imu.size();
  }
  return out;
}

// Sustained, slowly varying accelerations that barely change ‖a_m‖ pass any norm gate and pull
// the tilt by about a/g: stage 1 alone is a low-dynamics tilt estimator. This pins down what it
// does in flight: bounded, and better than without the gate; gyro-only integration is printed
// for comparison (over 30 s it is better at 2.5×, an honest limit of the paper's stage 1).
TEST(AttitudeFilter, StaysBoundedInSimulatedFlight) {
  GravityUpdateConfig ungated, gyro_only;
  ungated.gate_mps2 = 1e9;
  ungated.inflation = 0.0;
  gyro_only.gate_mps2 = 1e-12;
  for (double speed : {1.0, 2.5}) {
    const FlightTilt g = flightTilt(speed, {}), u = flightTilt(speed, ungated),
                     o = flightTilt(speed, gyro_only);
    std::cout << "speed x" << speed << " tilt error mean/max [deg]: gated " << g.mean / kDeg
              << " / " << g.max / kDeg << ", ungated " << u.mean / kDeg << " / " << u.max / kDeg
              << ", gyro only " << o.mean / kDeg << " / " << o.max / kDeg << "\n";
    EXPECT_LT(g.mean, u.mean);
    EXPECT_LT(g.max, u.max);
    EXPECT_LT(g.max, (speed < 2 ? 5.0 : 20.0) * kDeg);
  }
}

TEST(AttitudeFilter, CascadeWriteBackCopiesOrientationBiasAndCovariance) {
  MsckfEstimator stage2(MsckfConfig{}, RigModel{});
  AttitudeFilter stage1(AttitudeFilterConfig{});
  ASSERT_TRUE(
      stage1.initialize(100, jplIdentity(), Eigen::Vector3d::Zero(), Mat6::Identity()).isOk());
  EXPECT_FALSE(writeBackFromStage2(stage2, &stage1).isOk());  // stage 2 not initialized
  Mat15 P0 = Mat15::Identity() * 1e-4;
  P0(0, 4) = P0(4, 0) = 3e-5;  // a δθ–b̃_g cross term
  P0(1, 7) = P0(7, 1) = 2e-5;  // a δθ–ṽ cross term (not copied)
  const QuatJpl q = rotToJpl(rpy(0.1, 0.2, 0.3).transpose());
  const Eigen::Vector3d bg(0.01, 0.02, -0.03);
  ASSERT_TRUE(stage2
                  .initialize(50, q, bg, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                              Eigen::Vector3d::Zero(), P0)
                  .isOk());
  EXPECT_FALSE(writeBackFromStage2(stage2, &stage1).isOk());  // stage 2 behind
  ASSERT_TRUE(stage2
                  .initialize(100, q, bg, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                              Eigen::Vector3d::Zero(), P0)
                  .isOk());
  ASSERT_TRUE(writeBackFromStage2(stage2, &stage1).isOk());
  EXPECT_MATRIX_NEAR(stage1.qGtoI(), q, 1e-12);
  EXPECT_MATRIX_NEAR(stage1.gyroBias(), bg, 1e-15);
  const Mat6 P_expected = P0.topLeftCorner<6, 6>();
  EXPECT_MATRIX_NEAR(stage1.covariance(), P_expected, 1e-15);
  EXPECT_EQ(stage1.timeNs(), 100);
}

// Real cameras are off the IMU's clock grid: stage 2 extrapolates to the frame time, and the
// write-back must move stage 1 there, or its next step integrates that stretch a second time.
TEST(AttitudeFilter, WriteBackAtAnExtrapolatedFrameTimeIntegratesOnce) {
  const Eigen::Vector3d w(0.3, -0.5, 0.8);  // constant rate, zero bias
  const TimeNs t_imu = 1'000'000'000, t_frame = t_imu + 4'240'000, t_next = t_imu + 5'000'000;
  const Eigen::Matrix3d R0 = rpy(0.1, -0.2, 0.4).transpose();
  const auto truth = [&](TimeNs t) {
    return Eigen::Matrix3d(expSO3(-w * nsToSec(t - t_imu)) * R0);
  };
  AttitudeFilter stage1(AttitudeFilterConfig{});
  ASSERT_TRUE(
      stage1.initialize(t_imu, rotToJpl(R0), Eigen::Vector3d::Zero(), Mat6::Identity() * 1e-4)
          .isOk());
  ImuSample s;
  s.t_ns = t_imu;
  s.w_radps = w;
  ASSERT_TRUE(stage1.propagate(s).isOk());
  MsckfEstimator stage2(MsckfConfig{}, RigModel{});
  ASSERT_TRUE(stage2
                  .initialize(t_frame, rotToJpl(truth(t_frame)), Eigen::Vector3d::Zero(),
                              Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                              Eigen::Vector3d::Zero(), Mat15::Identity() * 1e-4)
                  .isOk());
  ASSERT_TRUE(writeBackFromStage2(stage2, &stage1).isOk());
  EXPECT_EQ(stage1.timeNs(), t_frame);
  s.t_ns = t_next;
  ASSERT_TRUE(stage1.propagate(s).isOk());
  EXPECT_LT(logSO3(stage1.rGtoI() * truth(t_next).transpose()).norm(), 1e-9);
}

TEST(AttitudeFilter, RefusesBadInput) {
  AttitudeFilter f(AttitudeFilterConfig{});
  ImuSample s;
  EXPECT_FALSE(f.propagate(s).isOk());  // not initialized
  ASSERT_TRUE(f.initialize(100, jplIdentity(), Eigen::Vector3d::Zero(), Mat6::Identity()).isOk());
  s.t_ns = 50;
  EXPECT_FALSE(f.propagate(s).isOk());
  s.t_ns = 200;
  s.w_radps.x() = NAN;
  EXPECT_FALSE(f.propagate(s).isOk());
  EXPECT_FALSE(f.setState(jplIdentity(), Eigen::Vector3d::Zero(), -Mat6::Identity()).isOk());
  AttitudeFilterConfig bad;
  bad.gravity.gate_mps2 = 0;
  EXPECT_FALSE(AttitudeFilter(bad)
                   .initialize(0, jplIdentity(), Eigen::Vector3d::Zero(), Mat6::Identity())
                   .isOk());
}

}  // namespace
}  // namespace dsvio::estimator
