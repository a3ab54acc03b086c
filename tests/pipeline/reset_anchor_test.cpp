// Resets keep the trajectory's frame: anchorAtTrustedPose against closed forms, and the pipeline
// through a forced divergence (a finite but absurd IMU sample breaks the covariance) on a rig
// that turned 90° in place before it: one reset, re-initialized where the last trusted pose was,
// heading continued, one trajectory without a jump.
#include "pipeline/reset_anchor.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "odometry_fixture.hpp"
#include "pipeline/odometry.hpp"
#include "sim/simulate.hpp"

namespace dsvio::pipeline::reset_anchor_test {
namespace {

using estimator::Mat15;
using estimator::Mat6;

Eigen::Matrix3d rotZ(double psi) {
  return Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// A body orientation R_ItoG = Rz(yaw) * tilt.
QuatJpl orientation(double yaw, const Eigen::Matrix3d& tilt) {
  return rotToJpl((rotZ(yaw) * tilt).transpose());
}

const Eigen::Matrix3d kTilt =
    Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, -0.5, 0).normalized()).toRotationMatrix();

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

TEST(ResetAnchor, KeepsTrustedPositionAndYawAndTheFreshTiltVelocityBiases) {
  FilterStart fresh;
  fresh.t_ns = 7'000'000'000;
  fresh.q_GtoI = orientation(0.3, kTilt);
  fresh.v_IinG = Eigen::Vector3d(0.5, -0.2, 0.1);
  fresh.p_IinG = Eigen::Vector3d(0.2, 0.1, -0.05);  // moved since the initializer's window began
  fresh.b_g = Eigen::Vector3d(0.01, 0.02, 0.03);
  fresh.b_a = Eigen::Vector3d(-0.1, 0.05, 0.2);
  fresh.P0 = Mat15::Identity() * 1e-4;
  fresh.P0(12, 13) = fresh.P0(13, 12) = 5e-5;
  TrustedPose trusted;
  trusted.t_ns = 6'000'000'000;
  const Eigen::Matrix3d other_tilt = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).matrix();
  trusted.q_GtoI = orientation(2.0, other_tilt);
  trusted.p_IinG = Eigen::Vector3d(3, -4, 1.5);
  trusted.P_pose = Mat6::Identity() * 1e-3;
  trusted.P_pose(0, 0) = 4e-3;  // rotation error about I's x

  const FilterStart a = anchorAtTrustedPose(fresh, trusted);
  // Rz(ψ) · M adds ψ to M's heading: the fresh heading is 0.3 + the tilt's, the trusted one 2.0.
  const double tilt_heading = std::atan2(kTilt(1, 0), kTilt(0, 0));
  const double dpsi = 2.0 - 0.3 - tilt_heading;
  EXPECT_NEAR(wrap(yawOf(a.q_GtoI) - 2.0), 0.0, 1e-12);
  // Tilt: the world's z axis seen from I is the fresh one.
  const Eigen::Vector3d z_fresh = jplToRot(fresh.q_GtoI) * Eigen::Vector3d::UnitZ();
  EXPECT_LT((jplToRot(a.q_GtoI) * Eigen::Vector3d::UnitZ() - z_fresh).norm(), 1e-12);
  EXPECT_LT((jplToRot(a.q_GtoI).transpose() - rotZ(dpsi + 0.3) * kTilt).norm(), 1e-12);
  EXPECT_LT((a.p_IinG - (trusted.p_IinG + rotZ(dpsi) * fresh.p_IinG)).norm(), 1e-12);
  EXPECT_LT((a.v_IinG - rotZ(dpsi) * fresh.v_IinG).norm(), 1e-12);
  EXPECT_EQ(a.b_g, fresh.b_g);
  EXPECT_EQ(a.b_a, fresh.b_a);
  EXPECT_EQ(a.t_ns, fresh.t_ns);
  // Covariance: position = rotated fresh + trusted; yaw variance = fresh + trusted.
  const Eigen::Matrix3d Pp = rotZ(dpsi) * fresh.P0.block<3, 3>(12, 12) * rotZ(dpsi).transpose() +
                             trusted.P_pose.bottomRightCorner<3, 3>();
  EXPECT_LT((a.P0.block<3, 3>(12, 12) - Pp).norm(), 1e-15);
  Mat6 fresh_pose = Mat6::Zero();
  fresh_pose.topLeftCorner<3, 3>() = fresh.P0.topLeftCorner<3, 3>();
  Mat6 anchored_pose = Mat6::Zero();
  anchored_pose.topLeftCorner<3, 3>() = a.P0.topLeftCorner<3, 3>();
  EXPECT_NEAR(yawVariance(a.q_GtoI, anchored_pose),
              yawVariance(fresh.q_GtoI, fresh_pose) + yawVariance(trusted.q_GtoI, trusted.P_pose),
              1e-15);
  EXPECT_EQ(a.P0, a.P0.transpose());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat15>(a.P0).eigenvalues().minCoeff(), 0.0);
}

TEST(ResetAnchor, YawVarianceIsTheRotationVarianceAboutGravity) {
  Mat6 P = Mat6::Zero();
  P.topLeftCorner<3, 3>() = Eigen::Vector3d(1e-2, 2e-2, 3e-2).asDiagonal();
  // Level body: gravity is I's z axis.
  EXPECT_NEAR(yawVariance(orientation(1.0, Eigen::Matrix3d::Identity()), P), 3e-2, 1e-15);
  // Rolled by 90° about x: the world's z is I's -y... or +y; either way the y variance.
  const Eigen::Matrix3d roll = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).matrix();
  EXPECT_NEAR(yawVariance(orientation(0.0, roll), P), 2e-2, 1e-15);
}

// A still rig with a fixed tilt that turns 90° about the vertical between 1.5 s and 2.5 s
// (smoothstep), on blank images; the IMU reads the exact rates and specific force plus biases.
constexpr TimeNs kT0 = 1'000'000'000'000;
constexpr TimeNs kImuDt = 5'000'000;
constexpr TimeNs kFrameDt = 50'000'000;
const Eigen::Vector3d kGyroBias(0.004, -0.003, 0.002);

double headingAt(TimeNs t) {
  const double tau = std::clamp((nsToSec(t - kT0) - 1.5) / 1.0, 0.0, 1.0);
  return 0.5 * M_PI * tau * tau * (3.0 - 2.0 * tau);
}

ImuSample turningImu(TimeNs t) {
  const double tau = std::clamp((nsToSec(t - kT0) - 1.5) / 1.0, 0.0, 1.0);
  const double rate = 0.5 * M_PI * 6.0 * tau * (1.0 - tau);  // d heading / dt, rad/s
  const Eigen::Matrix3d R_ItoG = rotZ(headingAt(t)) * kTilt;
  ImuSample s;
  s.t_ns = t;
  s.w_radps = R_ItoG.transpose() * Eigen::Vector3d(0, 0, rate) + kGyroBias;
  s.a_mps2 = R_ItoG.transpose() * Eigen::Vector3d(0, 0, kDefaultGravity_mps2);
  return s;
}

using odometry_fixture::blankFrame;

double headingOf(const Pose& p) {
  const Eigen::Matrix3d R = p.q_ItoG.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

TEST(Odometry, ForcedDivergenceResetsOnceAndContinuesTheTrajectoryInItsFrame) {
  const StereoRigCalibration rig = sim::scaledRig(sim::eurocDefaultRig(), 0.25);
  OdometryConfig config;
  config.init = InitMode::kStatic;
  auto created = Odometry::create(rig, config);
  ASSERT_TRUE(created.isOk()) << created.message();
  Odometry odo = std::move(*created);
  const TimeNs t_spike = kT0 + 3 * kNsPerSec + kImuDt;
  const TimeNs t_end = kT0 + 5 * kNsPerSec;
  for (TimeNs t = kT0; t <= t_end + kImuDt; t += kImuDt) {
    ImuSample s = turningImu(t);
    if (t == t_spike) s.a_mps2.x() = 1e9;  // finite, absurd: the covariance breaks down
    ASSERT_TRUE(odo.pushImu(s).isOk());
    if ((t - kT0) % kFrameDt == 0) ASSERT_TRUE(odo.pushFrame(blankFrame(rig, t)).isOk());
  }
  odo.finish();
  const std::vector<OdometryOutput> out = odo.takeOutputs();
  const OdometryStats& stats = odo.stats();
  ASSERT_EQ(stats.resets, 1u);
  ASSERT_EQ(stats.reset_events.size(), 1u);
  const ResetEvent& reset = stats.reset_events[0];
  EXPECT_EQ(reset.reason.find("update"), std::string::npos) << reset.reason;
  EXPECT_GT(reset.t_ns, t_spike);
  EXPECT_LE(reset.t_ns, t_spike + kFrameDt);
  ASSERT_TRUE(reset.handover.has_value());
  EXPECT_TRUE(reset.handover->anchored);
  EXPECT_LT(reset.handover->anchor_t_ns, t_spike);
  EXPECT_EQ(stats.initializations, 2u);

  // Split the outputs: before the reset, the gap, after the re-initialization.
  const OdometryOutput* first = nullptr;
  const OdometryOutput* last_before = nullptr;
  const OdometryOutput* first_after = nullptr;
  for (const OdometryOutput& o : out) {
    if (!o.initialized) continue;
    ASSERT_TRUE(o.pose.p_IinG.allFinite());
    if (!first) first = &o;
    if (o.t_ns < reset.t_ns) last_before = &o;
    if (o.t_ns > reset.t_ns && !first_after) first_after = &o;
  }
  ASSERT_TRUE(first && last_before && first_after);
  EXPECT_EQ(last_before->t_ns, reset.handover->anchor_t_ns);
  EXPECT_GE(first_after->t_ns, reset.t_ns + kNsPerSec - kFrameDt);  // a still second again
  // Every pose after the restart continues the trajectory: the rig stands still there, so the
  // position stays where the trusted pose was and the heading is the first start's plus the
  // turn. A restart in the initializer's own frame would put the rig back at the origin of its
  // window and the heading off by the turn's 90°.
  for (const OdometryOutput& o : out) {
    if (!o.initialized || o.t_ns < first_after->t_ns) continue;
    EXPECT_LT((o.pose.p_IinG - last_before->pose.p_IinG).norm(), 0.01) << nsToSec(o.t_ns - kT0);
    const double turned = wrap(headingOf(o.pose) - headingOf(first->pose));
    EXPECT_NEAR(turned, headingAt(o.t_ns) - headingAt(first->t_ns), 0.5 * M_PI / 180.0)
        << nsToSec(o.t_ns - kT0);
  }
  // No jump at the hand-over beyond the true motion (none: the rig is still).
  EXPECT_LT((first_after->pose.p_IinG - last_before->pose.p_IinG).norm(), 0.01);
  EXPECT_LT(std::abs(wrap(headingOf(first_after->pose) - headingOf(last_before->pose))),
            0.5 * M_PI / 180.0);
  // The covariance handed over holds the trusted position's.
  const auto position = [](const Mat6& P) { return P.bottomRightCorner(3, 3).trace(); };
  EXPECT_GE(position(reset.handover->pose_covariance), position(last_before->pose_covariance));
}

}  // namespace
}  // namespace dsvio::pipeline::reset_anchor_test
