// The vibration envelope on a synthetic rig that stands still, then moves: the rendered IMU's
// windowed std of successive differences follows the envelope (standing at its floor, moving
// higher with the jerk); without an envelope the vibration is unchanged; deterministic.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/imu_synth.hpp"
#include "sim/imu_vibration.hpp"
#include "sim/vibration_envelope.hpp"

namespace dsvio::sim {
namespace {

constexpr double kEnvRateHz = 200.0;
constexpr double kEnvStillS = 5.0;

// Stands for kEnvStillS, then sways (x, y and yaw) until 15 s.
Trajectory standThenMove() {
  std::vector<StampedPose> poses;
  for (int k = 0; k <= 1500; ++k) {
    const double t = 0.01 * k;
    const double u = std::max(0.0, t - kEnvStillS);
    const double w = 2.0 * M_PI * 0.5;
    StampedPose s;
    s.t_ns = static_cast<TimeNs>(k) * 10'000'000;
    s.pose.p_IinG =
        Eigen::Vector3d(0.3 * (1.0 - std::cos(w * u)), 0.2 * (1.0 - std::cos(1.3 * w * u)), 1.0);
    s.pose.q_ItoG = Eigen::Quaterniond(
        Eigen::AngleAxisd(0.05 * (1.0 - std::cos(w * u)), Eigen::Vector3d::UnitZ()));
    poses.push_back(s);
  }
  return *Trajectory::fit(poses);
}

struct EnvRendered {
  std::vector<ImuSample> imu;
  std::vector<Vector6d> envelope;
  std::vector<ImuSample> ideal;  // the motion alone (no noise, no vibration)
};

EnvRendered envRender(const VibrationEnvelopeConfig& env, std::uint64_t seed) {
  const Trajectory traj = standThenMove();
  ImuSynthConfig cfg;
  cfg.rate_hz = kEnvRateHz;
  cfg.seed = seed;
  auto synth = synthesizeImu(traj, traj.startNs(), traj.endNs(), cfg);
  EXPECT_TRUE(synth.isOk());
  EnvRendered r;
  r.imu = synth->imu;
  ImuSynthConfig ideal_cfg = cfg;
  ideal_cfg.noise_scale = 0.0;
  r.ideal = synthesizeImu(traj, traj.startNs(), traj.endNs(), ideal_cfg)->imu;
  std::vector<KinematicState> motion;
  for (const ImuSample& s : r.imu) motion.push_back(traj.evaluate(s.t_ns));
  r.envelope = *vibrationEnvelope(env, motion, kEnvRateHz);
  ImuVibrationConfig bands = eurocMavVibration();
  if (!env.bands.empty()) bands.bands = env.bands;
  bands.seed = seed + 1;
  const auto scales =
      vibrationScales(r.envelope, whiteNoiseDiffStd(cfg.noise, 1.0, kEnvRateHz), bands);
  EXPECT_TRUE(addVibration(bands, kEnvRateHz, &r.imu, &scales).isOk());
  return r;
}

Vector6d meanEnvelope(const EnvRendered& r, std::size_t begin, std::size_t end) {
  Vector6d m = Vector6d::Zero();
  for (std::size_t k = begin; k < end; ++k) m += r.envelope[k];
  return m / static_cast<double>(end - begin);
}

TEST(VibrationEnvelope, RenderedImuFollowsTheEnvelopeStandingThenMoving) {
  const VibrationEnvelopeConfig env = handheldEnvelope();
  const EnvRendered r = envRender(env, 5);
  const auto atS = [&](double t_s) { return static_cast<std::size_t>(t_s * kEnvRateHz); };
  // Standing (away from the start of motion by more than half a window): the standing level.
  const Vector6d still = successiveDifferenceStd(r.imu, atS(0.5), atS(4.5));
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(still[i], env.standing_diff_std[i], 0.1 * env.standing_diff_std[i]) << i;
  }
  // Moving, in 1 s windows: the envelope's mean there, with the motion's own differences (the
  // envelope is what a real IMU shows, motion included; the test's sway is harder than a hand's).
  for (double t = 7.0; t < 14.0; t += 1.0) {
    const Vector6d moving = successiveDifferenceStd(r.imu, atS(t), atS(t + 1.0));
    const Vector6d own = successiveDifferenceStd(r.ideal, atS(t), atS(t + 1.0));
    const Vector6d envelope = meanEnvelope(r, atS(t), atS(t + 1.0));
    const Vector6d target = (envelope.cwiseProduct(envelope) + own.cwiseProduct(own)).cwiseSqrt();
    EXPECT_GT(envelope.minCoeff(), 0.0);
    for (int i = 0; i < 6; ++i) {
      EXPECT_GT(envelope[i], env.moving_floor_diff_std[i]) << t << " " << i;
      EXPECT_NEAR(moving[i], target[i], 0.15 * target[i]) << t << " " << i;
    }
    // Moving is louder than standing (accel x stands near its moving floor: a quiet hand).
    for (int i : {0, 1, 2, 4, 5}) EXPECT_GT(moving[i], still[i]) << t << " " << i;
  }
  // Same seed, same samples.
  const EnvRendered again = envRender(env, 5);
  EXPECT_EQ(again.imu[2345].a_mps2, r.imu[2345].a_mps2);
  EXPECT_EQ(again.imu[2345].w_radps, r.imu[2345].w_radps);
}

TEST(VibrationEnvelope, FlyingIsLoudAndFlatWhileMoving) {
  const VibrationEnvelopeConfig env = flyingEnvelope();
  const EnvRendered r = envRender(env, 9);
  // Over 7 s (the narrow 65 Hz band alone on accel z makes 2 s estimates scatter by ~15 %).
  const Vector6d a = successiveDifferenceStd(r.imu, 7 * 200, 14 * 200);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(a[i], env.moving_floor_diff_std[i], 0.12 * env.moving_floor_diff_std[i]) << i;
  }
}

TEST(VibrationEnvelope, ASetDownJoltsThenTheRigStandsQuiet) {
  // 3 s moving at 0.5 m/s, then standing: the set-down level for setdown_s, then standing.
  std::vector<KinematicState> motion(1600);
  for (std::size_t k = 0; k < motion.size(); ++k) {
    motion[k].t_ns = static_cast<TimeNs>(k) * 5'000'000;
    if (k < 600) motion[k].v_IinG = Eigen::Vector3d(0.5, 0.0, 0.0);
  }
  const VibrationEnvelopeConfig c = handheldEnvelope();
  const auto e = *vibrationEnvelope(c, motion, kEnvRateHz);
  EXPECT_EQ(e[300], c.moving_floor_diff_std);
  // The window mean speed drops under the threshold about half a window after the stop.
  const std::size_t stop = 600 + 50;
  EXPECT_EQ(e[stop + 10], c.setdown_diff_std);
  EXPECT_EQ(e[stop + 250], c.setdown_diff_std);
  EXPECT_EQ(e[stop + 400], c.standing_diff_std);
  EXPECT_GT(c.setdown_diff_std[3], 5.0 * c.standing_diff_std[3]);
}

TEST(VibrationEnvelope, UnitScalesLeaveTheVibrationUnchangedAndNamesParse) {
  std::vector<ImuSample> a(3000), b(3000);
  for (std::size_t k = 0; k < a.size(); ++k)
    a[k].t_ns = b[k].t_ns = static_cast<TimeNs>(k) * 5'000'000;
  const ImuVibrationConfig bands = eurocMavVibration();
  const std::vector<Vector6d> ones(a.size(), Vector6d::Ones());
  ASSERT_TRUE(addVibration(bands, kEnvRateHz, &a).isOk());
  ASSERT_TRUE(addVibration(bands, kEnvRateHz, &b, &ones).isOk());
  EXPECT_EQ(a[1000].a_mps2, b[1000].a_mps2);
  EXPECT_EQ(a[2000].w_radps, b[2000].w_radps);
  const std::vector<Vector6d> short_scales(10, Vector6d::Ones());
  EXPECT_FALSE(addVibration(bands, kEnvRateHz, &b, &short_scales).isOk());
  EXPECT_TRUE(vibrationEnvelopeByName("handheld").isOk());
  EXPECT_TRUE(vibrationEnvelopeByName("flying").isOk());
  EXPECT_FALSE(vibrationEnvelopeByName("fixed")->enabled);
  EXPECT_FALSE(vibrationEnvelopeByName("rotor").isOk());
}

}  // namespace
}  // namespace dsvio::sim
