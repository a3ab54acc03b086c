// IMU synthesis: closed forms (rest, circle), dead-reckoning the noise-free IMU back onto the
// ground truth, noise statistics, determinism, ground-truth rows, bad input. The bias random walk's
// statistics: imu_random_walk_test.cpp; dead reckoning along real mocap: real_data_test.cpp.
#include "sim/imu_synth.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "common/numeric_jacobian.hpp"
#include "sim/fit_or_die.hpp"
#include "sim/imu_dead_reckoning.hpp"
#include "sim/profiles.hpp"

namespace dsvio::sim {
namespace {
using dsvio::test::expectDeadReckoningMatches;
using dsvio::test::fitOrDie;
using dsvio::test::noiseFree;
using dsvio::test::synthOrDie;

Trajectory profileTrajectory(const std::string& name, double duration_s, std::uint64_t seed = 1) {
  const Expected<std::vector<StampedPose>> poses = makeProfile(name, duration_s, seed);
  EXPECT_TRUE(poses.isOk()) << (poses.isOk() ? "" : poses.message());
  return fitOrDie(*poses);
}

TEST(ImuSynth, SamplesOnAnExactNanosecondClock) {
  const Trajectory traj = profileTrajectory("mav", 5.0);
  const SynthesizedImu imu =
      synthOrDie(traj, traj.startNs() + 3, traj.startNs() + 2'000'000'003, ImuSynthConfig{});
  ASSERT_EQ(imu.imu.size(), 401u);
  ASSERT_EQ(imu.b_g.size(), 401u);
  ASSERT_EQ(imu.b_a.size(), 401u);
  for (size_t k = 0; k < imu.imu.size(); ++k) {
    EXPECT_EQ(imu.imu[k].t_ns, traj.startNs() + 3 + static_cast<TimeNs>(k) * 5'000'000);
  }
}

TEST(ImuSynth, AtRestMeasuresGravityExactly) {
  const Trajectory traj = profileTrajectory("static-start", 5.0, 7);
  const SynthesizedImu imu =
      synthOrDie(traj, traj.startNs(), traj.startNs() + secToNs(2.0), noiseFree());
  const Eigen::Matrix3d R_GtoI =
      traj.evaluate(traj.startNs()).pose.q_ItoG.toRotationMatrix().transpose();
  for (const ImuSample& m : imu.imu) {
    EXPECT_EQ(m.w_radps, Eigen::Vector3d::Zero().eval());
    EXPECT_MATRIX_NEAR(m.a_mps2, R_GtoI * Eigen::Vector3d(0, 0, 9.81), 1e-12);
  }
  EXPECT_NEAR(imu.imu.front().a_mps2.norm(), 9.81, 1e-12);
}

TEST(ImuSynth, CircleGivesCentripetalForceAndYawRate) {
  // Horizontal circle of radius r at rate ω, body x along the tangent, y toward the centre, z up.
  const double r = 2.0, omega = 0.8, height = 1.3;
  std::vector<StampedPose> poses;
  for (TimeNs t = 0; t <= secToNs(20.0); t += 5'000'000) {
    const double th = omega * nsToSec(t);
    StampedPose sp;
    sp.t_ns = t;
    sp.pose.p_IinG = Eigen::Vector3d(r * std::cos(th), r * std::sin(th), height);
    sp.pose.q_ItoG =
        Eigen::Quaterniond(Eigen::AngleAxisd(th + 1.5707963267948966, Eigen::Vector3d::UnitZ()));
    poses.push_back(sp);
  }
  const Trajectory traj = fitOrDie(poses);
  const SynthesizedImu imu = synthOrDie(traj, secToNs(1.0), secToNs(19.0), noiseFree());
  const Eigen::Vector3d a_expected(0.0, omega * omega * r, 9.81);  // centripetal + gravity
  const Eigen::Vector3d w_expected(0.0, 0.0, omega);
  for (const ImuSample& m : imu.imu) {
    EXPECT_MATRIX_NEAR(m.a_mps2, a_expected, 5e-3);
    EXPECT_MATRIX_NEAR(m.w_radps, w_expected, 1e-4);
  }
}

TEST(ImuSynth, DeadReckoningReproducesGroundTruthMav) {
  const Trajectory traj = profileTrajectory("mav", 25.0, 3);
  expectDeadReckoningMatches(traj, traj.startNs() + secToNs(1.0), 20.0);
}

TEST(ImuSynth, DeadReckoningReproducesGroundTruthAggressive) {
  const Trajectory traj = profileTrajectory("aggressive", 25.0, 3);
  expectDeadReckoningMatches(traj, traj.startNs() + secToNs(1.0), 20.0);
}

TEST(ImuSynth, WhiteNoiseMatchesDiscretizedDensity) {
  const Trajectory traj = profileTrajectory("mav", 65.0);
  ImuSynthConfig noisy;
  noisy.noise.gyro_random_walk = 0.0;  // biases fixed
  noisy.noise.accel_random_walk = 0.0;
  noisy.initial_b_g = Eigen::Vector3d(0.01, -0.02, 0.005);
  noisy.initial_b_a = Eigen::Vector3d(0.1, 0.05, -0.2);
  noisy.seed = 11;
  ImuSynthConfig clean = noisy;
  clean.noise_scale = 0.0;
  const TimeNs t0 = traj.startNs(), t1 = t0 + secToNs(60.0);
  const SynthesizedImu a = synthOrDie(traj, t0, t1, noisy), b = synthOrDie(traj, t0, t1, clean);
  ASSERT_EQ(a.imu.size(), b.imu.size());
  const double n = static_cast<double>(a.imu.size());
  for (int axis = 0; axis < 3; ++axis) {
    double sg = 0, sg2 = 0, sa = 0, sa2 = 0;
    for (size_t k = 0; k < a.imu.size(); ++k) {
      EXPECT_EQ(a.b_g[k], noisy.initial_b_g);
      const double eg = a.imu[k].w_radps(axis) - b.imu[k].w_radps(axis);
      const double ea = a.imu[k].a_mps2(axis) - b.imu[k].a_mps2(axis);
      sg += eg, sg2 += eg * eg, sa += ea, sa2 += ea * ea;
    }
    const double sigma_g = 1.6968e-04 * std::sqrt(200.0), sigma_a = 2.0e-3 * std::sqrt(200.0);
    const double std_g = std::sqrt(sg2 / n - (sg / n) * (sg / n));
    const double std_a = std::sqrt(sa2 / n - (sa / n) * (sa / n));
    EXPECT_NEAR(std_g / sigma_g, 1.0, 0.03) << "axis " << axis;
    EXPECT_NEAR(std_a / sigma_a, 1.0, 0.03) << "axis " << axis;
    EXPECT_LT(std::abs(sg / n), 4.0 * sigma_g / std::sqrt(n));  // zero mean
    EXPECT_LT(std::abs(sa / n), 4.0 * sigma_a / std::sqrt(n));
  }
  // The clean run carries the biases themselves.
  const Eigen::Vector3d w_true = traj.evaluate(t0).w_IinI;
  EXPECT_MATRIX_NEAR(b.imu.front().w_radps - w_true, noisy.initial_b_g, 1e-15);
}

// Airframe vibration: the stated RMS per axis, zero-mean over 0.05 s blocks (what the static
// initializer averages), from its own random stream (the noise draws are unchanged).
TEST(ImuSynth, VibrationHasItsRmsAndAveragesOut) {
  const Trajectory traj = profileTrajectory("static-start", 5.0);
  ImuSynthConfig quiet = noiseFree();
  ImuSynthConfig shaken = quiet;
  shaken.vibration.accel_rms_mps2 = 0.3;
  shaken.vibration.gyro_rms_radps = 0.015;
  const TimeNs t0 = traj.startNs(), t1 = t0 + secToNs(2.0);
  const SynthesizedImu a = synthOrDie(traj, t0, t1, quiet);
  const SynthesizedImu b = synthOrDie(traj, t0, t1, shaken);
  ASSERT_EQ(a.imu.size(), b.imu.size());
  Eigen::Vector3d acc_sq = Eigen::Vector3d::Zero(), gyro_sq = Eigen::Vector3d::Zero();
  double worst_block = 0.0;
  Eigen::Vector3d block = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < a.imu.size(); ++k) {
    const Eigen::Vector3d da = b.imu[k].a_mps2 - a.imu[k].a_mps2;
    acc_sq += da.cwiseAbs2() / static_cast<double>(a.imu.size());
    gyro_sq +=
        (b.imu[k].w_radps - a.imu[k].w_radps).cwiseAbs2() / static_cast<double>(a.imu.size());
    block += da / 10.0;
    if (k % 10 == 9) {
      worst_block = std::max(worst_block, block.cwiseAbs().maxCoeff());
      block.setZero();
    }
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(acc_sq(i)), 0.3, 0.06);
    EXPECT_NEAR(std::sqrt(gyro_sq(i)), 0.015, 0.003);
  }
  EXPECT_LT(worst_block, 0.15);
}

TEST(ImuSynth, SameSeedSameSamplesOtherSeedOther) {
  const Trajectory traj = profileTrajectory("handheld", 10.0);
  ImuSynthConfig c;
  c.initial_b_g_std = 0.01;
  c.initial_b_a_std = 0.1;
  c.seed = 5;
  const TimeNs t0 = traj.startNs(), t1 = traj.endNs();
  const SynthesizedImu a = synthOrDie(traj, t0, t1, c), b = synthOrDie(traj, t0, t1, c);
  c.seed = 6;
  const SynthesizedImu other = synthOrDie(traj, t0, t1, c);
  ASSERT_EQ(a.imu.size(), b.imu.size());
  size_t differing = 0;
  for (size_t k = 0; k < a.imu.size(); ++k) {
    EXPECT_EQ(a.imu[k].w_radps, b.imu[k].w_radps);
    EXPECT_EQ(a.imu[k].a_mps2, b.imu[k].a_mps2);
    EXPECT_EQ(a.b_g[k], b.b_g[k]);
    EXPECT_EQ(a.b_a[k], b.b_a[k]);
    differing += a.imu[k].a_mps2 != other.imu[k].a_mps2 ? 1 : 0;
  }
  EXPECT_EQ(differing, a.imu.size());
  EXPECT_NE(a.b_g.front(), other.b_g.front());  // randomised initial biases
  EXPECT_GT(a.b_g.front().norm(), 1e-4);
}

TEST(ImuSynth, GroundTruthRowsCarryPoseVelocityAndBiases) {
  const Trajectory traj = profileTrajectory("mav", 5.0);
  ImuSynthConfig c;
  c.seed = 9;
  const SynthesizedImu imu = synthOrDie(traj, traj.startNs(), traj.startNs() + secToNs(3.0), c);
  const std::vector<GroundTruthState> rows = groundTruthAtImu(traj, imu);
  ASSERT_EQ(rows.size(), imu.imu.size());
  for (size_t k = 0; k < rows.size(); k += 37) {
    const KinematicState s = traj.evaluate(imu.imu[k].t_ns);
    EXPECT_EQ(rows[k].t_ns, imu.imu[k].t_ns);
    EXPECT_EQ(rows[k].pose.p_IinG, s.pose.p_IinG);
    EXPECT_EQ(rows[k].pose.q_ItoG.coeffs(), s.pose.q_ItoG.coeffs());
    ASSERT_TRUE(rows[k].v_IinG && rows[k].b_g && rows[k].b_a);
    EXPECT_EQ(*rows[k].v_IinG, s.v_IinG);
    EXPECT_EQ(*rows[k].b_g, imu.b_g[k]);
    EXPECT_EQ(*rows[k].b_a, imu.b_a[k]);
  }
  // Between two samples the biases are interpolated; outside the span is an error.
  const TimeNs t_mid = imu.imu[10].t_ns + 2'500'000;
  const Expected<std::vector<GroundTruthState>> at =
      groundTruthAt(traj, imu, {t_mid, imu.imu[20].t_ns});
  ASSERT_TRUE(at.isOk()) << at.message();
  EXPECT_MATRIX_NEAR(*at->at(0).b_a, 0.5 * (imu.b_a[10] + imu.b_a[11]), 1e-15);
  EXPECT_EQ(*at->at(1).b_g, imu.b_g[20]);
  EXPECT_EQ(at->at(0).pose.p_IinG, traj.evaluate(t_mid).pose.p_IinG);
  EXPECT_FALSE(groundTruthAt(traj, imu, {imu.imu.back().t_ns + 1}).isOk());
}

TEST(ImuSynth, BadInputGivesClearErrors) {
  const Trajectory traj = profileTrajectory("mav", 5.0);
  auto expectError = [&](TimeNs t0, TimeNs t1, const ImuSynthConfig& c, const std::string& part) {
    const Expected<SynthesizedImu> imu = synthesizeImu(traj, t0, t1, c);
    ASSERT_FALSE(imu.isOk());
    EXPECT_NE(imu.message().find(part), std::string::npos) << imu.message();
  };
  const TimeNs s = traj.startNs(), e = traj.endNs();
  expectError(s - 1, e, ImuSynthConfig{}, "not inside the trajectory");
  expectError(s, e + 1, ImuSynthConfig{}, "not inside the trajectory");
  expectError(s + 10, s + 5, ImuSynthConfig{}, "not inside the trajectory");
  ImuSynthConfig c;
  c.rate_hz = 0.0;
  expectError(s, e, c, "rate");
  c = ImuSynthConfig{};
  c.noise.accel_noise_density = -1.0;
  expectError(s, e, c, "negative or non-finite");
  c = ImuSynthConfig{};
  c.gravity_G.z() = std::nan("");
  expectError(s, e, c, "non-finite gravity");
}

}  // namespace
}  // namespace dsvio::sim
