// The smooth ground-truth error of replays (truth_error.hpp) against its closed forms: RMS, band
// (bounded rate), composition with the pose, determinism; and the ground-truth rows it moves.
#include "sim/truth_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/rotation.hpp"

namespace dsvio::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

TruthErrorConfig config(std::uint64_t seed) {
  TruthErrorConfig c;
  c.position_rms_m = 1e-3;
  c.rotation_rms_rad = 0.05 * kPi / 180.0;
  c.t0_ns = 1'403'636'582'763'560'000;
  c.seed = seed;
  return c;
}

TEST(TruthError, HasTheAskedRmsPerAxis) {
  const TruthErrorConfig c = config(3);
  const TruthError e(c);
  ASSERT_TRUE(e.active());
  // The time mean of a sum of sinusoids of distinct frequencies is Σ a²/2 (the RMS asked); over
  // 2000 s the cross terms average out to well under a percent of it.
  Eigen::Array3d p2 = Eigen::Array3d::Zero(), r2 = Eigen::Array3d::Zero();
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const TimeNs t = c.t0_ns + static_cast<TimeNs>(k) * 10'000'000;
    p2 += e.positionError(t).array().square();
    r2 += e.rotationError(t).array().square();
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(std::sqrt(p2[a] / n), c.position_rms_m, 0.03 * c.position_rms_m) << a;
    EXPECT_NEAR(std::sqrt(r2[a] / n), c.rotation_rms_rad, 0.03 * c.rotation_rms_rad) << a;
  }
}

TEST(TruthError, IsSmoothWithinItsBand) {
  const TruthErrorConfig c = config(4);
  const TruthError e(c);
  // |d/dt Σ a sin(ωt + φ)| <= Σ a ω <= ω_max Σ a, and Σ a <= sqrt(2 n) RMS (Cauchy-Schwarz on
  // Σ a²/2 = RMS²): the error cannot jump from frame to frame.
  const double bound =
      2.0 * kPi * c.max_frequency_hz * std::sqrt(2.0 * TruthError::kTerms) * c.position_rms_m;
  const TimeNs dt = 1'000'000;  // 1 ms
  double fastest = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const TimeNs t = c.t0_ns + static_cast<TimeNs>(k) * dt;
    const double rate = (e.positionError(t + dt) - e.positionError(t)).cwiseAbs().maxCoeff() / 1e-3;
    fastest = std::max(fastest, rate);
  }
  EXPECT_LE(fastest, bound);
  EXPECT_GT(fastest, 0.1 * bound);  // and it does move
}

// A state moving at least as fast as the references (full error), at the given pose.
KinematicState moving(const Eigen::Quaterniond& q_ItoG, const Eigen::Vector3d& p_IinG) {
  KinematicState s;
  s.pose.q_ItoG = q_ItoG;
  s.pose.p_IinG = p_IinG;
  s.v_IinG = Eigen::Vector3d(0.3, -0.2, 0.1);
  s.w_IinI = Eigen::Vector3d(0.0, 0.25, -0.1);
  return s;
}

TEST(TruthError, AppliesPositionInGAndRotationInTheBody) {
  const TruthError e(config(5));
  const KinematicState truth =
      moving(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())),
             Eigen::Vector3d(4.0, -1.0, 0.9));
  const TimeNs t = config(5).t0_ns + 1'234'567'890;
  const Pose p = e.apply(t, truth);
  EXPECT_LT((p.p_IinG - truth.pose.p_IinG - e.positionError(t)).norm(), 1e-15);
  const Eigen::Matrix3d R_err =
      truth.pose.q_ItoG.toRotationMatrix().transpose() * p.q_ItoG.toRotationMatrix();
  EXPECT_LT((logSO3(R_err) - e.rotationError(t)).norm(), 1e-12);
  // Deterministic per seed, different across seeds; none without a size.
  EXPECT_EQ(TruthError(config(5)).positionError(t), e.positionError(t));
  EXPECT_NE(TruthError(config(6)).positionError(t), e.positionError(t));
  const TruthError none{TruthErrorConfig{}};
  EXPECT_FALSE(none.active());
  EXPECT_EQ(none.apply(t, truth).p_IinG, truth.pose.p_IinG);
}

TEST(TruthError, FollowsTheMotionAndVanishesAtRest) {
  TruthErrorConfig c = config(7);
  c.reference_speed_mps = 0.2;  // full size from 0.2 m/s and 0.2 rad/s
  c.reference_rate_radps = 0.2;
  const TruthError e(c);
  const TimeNs t = c.t0_ns + 987'654'321;
  KinematicState s = moving(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1.0, 2.0, 3.0));
  // At rest the rendered rig is the ground truth.
  s.v_IinG.setZero();
  s.w_IinI.setZero();
  Pose p = e.apply(t, s);
  EXPECT_EQ(p.p_IinG, s.pose.p_IinG);
  EXPECT_LT(p.q_ItoG.angularDistance(s.pose.q_ItoG), 1e-15);
  // Half the reference speed and rate: half the error; each scale from its own motion.
  s.v_IinG = Eigen::Vector3d(0.0, 0.1, 0.0);
  s.w_IinI = Eigen::Vector3d(0.1, 0.0, 0.0);
  p = e.apply(t, s);
  EXPECT_LT((p.p_IinG - s.pose.p_IinG - 0.5 * e.positionError(t)).norm(), 1e-15);
  EXPECT_LT((logSO3(p.q_ItoG.toRotationMatrix()) - 0.5 * e.rotationError(t)).norm(), 1e-12);
  s.w_IinI.setZero();
  EXPECT_LT(e.apply(t, s).q_ItoG.angularDistance(s.pose.q_ItoG), 1e-15);
  // Reference 0: the full error whatever the motion.
  TruthErrorConfig always = c;
  always.reference_speed_mps = 0.0;
  always.reference_rate_radps = 0.0;
  s.v_IinG.setZero();
  EXPECT_LT((TruthError(always).apply(t, s).p_IinG - s.pose.p_IinG - e.positionError(t)).norm(),
            1e-15);
}

// A straight line at 0.5 m/s, turning at 0.3 rad/s: fast enough for the full error.
Trajectory movingLine(TimeNs t0_ns) {
  std::vector<StampedPose> poses;
  for (int k = 0; k <= 40; ++k) {
    StampedPose s;
    s.t_ns = t0_ns + k * 50'000'000LL;
    s.pose.p_IinG = Eigen::Vector3d(0.025 * k, 0.0, 1.0);
    s.pose.q_ItoG = Eigen::Quaterniond(Eigen::AngleAxisd(0.015 * k, Eigen::Vector3d::UnitZ()));
    poses.push_back(s);
  }
  return *Trajectory::fit(poses, 0.1);
}

TEST(TruthError, MovesTheWrittenPosesAndKeepsEverythingElse) {
  const TruthErrorConfig c = config(8);
  const TruthError e(c);
  const Trajectory traj = movingLine(c.t0_ns);
  const TimeNs t = c.t0_ns + 1'000'000'000;
  const std::string header = "#timestamp, p_RS_R_x [m], ...\r\n";
  const std::string row = std::to_string(t) + ",1.5,-2.25,0.75,1,0,0,0,0.5,0.0001,x\r\n";
  auto out = perturbTruthRows(header + row, traj, e, "gt.csv");
  ASSERT_TRUE(out.isOk()) << out.message();
  ASSERT_EQ(out->substr(0, header.size()), header);
  const std::string moved = out->substr(header.size());
  ASSERT_EQ(moved.substr(0, moved.find(',')), std::to_string(t));
  const std::string tail = ",0.5,0.0001,x\r\n";  // further columns, CRLF
  ASSERT_EQ(moved.substr(moved.size() - tail.size()), tail);
  double v[7];
  ASSERT_EQ(std::sscanf(moved.c_str() + moved.find(',') + 1, "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0],
                        &v[1], &v[2], &v[3], &v[4], &v[5], &v[6]),
            7);
  EXPECT_LT(
      (Eigen::Vector3d(v[0], v[1], v[2]) - Eigen::Vector3d(1.5, -2.25, 0.75) - e.positionError(t))
          .norm(),
      1e-6);  // written to the micrometre, as EuRoC's rows are
  const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  EXPECT_LT((logSO3(q.toRotationMatrix()) - e.rotationError(t)).norm(), 3e-6);
  // No error asked: the bytes as they were; a row that does not parse names the file and line.
  EXPECT_EQ(*perturbTruthRows(header + row, traj, TruthError(), "gt.csv"), header + row);
  auto bad = perturbTruthRows(header + row + "123,4,5\n", traj, e, "gt.csv");
  ASSERT_FALSE(bad.isOk());
  EXPECT_NE(bad.message().find("gt.csv:3"), std::string::npos) << bad.message();
}

TEST(TruthError, ParsesDegMm) {
  double deg = -1, mm = -1;
  EXPECT_TRUE(parseTruthError("0.05,1.5", &deg, &mm).isOk());
  EXPECT_DOUBLE_EQ(deg, 0.05);
  EXPECT_DOUBLE_EQ(mm, 1.5);
  for (const char* bad : {"", "1", "1,", ",1", "-1,1", "a,b", "1,2,3", "nan,1"}) {
    const Status s = parseTruthError(bad, &deg, &mm);
    EXPECT_FALSE(s.isOk()) << bad;
    EXPECT_NE(s.message().find("--truth-error"), std::string::npos);
  }
}

}  // namespace
}  // namespace dsvio::sim
