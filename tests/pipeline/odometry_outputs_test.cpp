// pipeline::Odometry's outputs through a visual outage and at IMU rate, on blank images (no
// features) and the IMU of a known motion (odometry_fixture.hpp): a pose per frame on the IMU
// alone, the frame-mode log, and IMU-rate poses that leave the frame outputs alone.
#include <gtest/gtest.h>

#include "odometry_fixture.hpp"
#include "pipeline/frame_modes.hpp"
#include "pipeline/odometry.hpp"

namespace dsvio::pipeline {
namespace {

using namespace odometry_fixture;  // NOLINT(google-build-using-namespace)

TEST(Odometry, OutageRunsOnTheImuWithAPosePerFrameAndNoReset) {
  // Blank images give no visual update; with the default health limits (no starvation reset) the
  // filter propagates on the IMU through 5 s: a pose for every frame, exact for this motion, the
  // covariance growing, one inertial-only span.
  const Motion m;
  OdometryConfig config = groundTruthConfig();
  config.health = estimator::HealthConfig{};
  Odometry odo = makeOdometry(config, m, kT0 + 6 * kNsPerSec);
  const int frames = 101;
  for (TimeNs t = kT0; t <= kT0 + (frames - 1) * kFrameDt + kImuDt; t += kImuDt) {
    ASSERT_TRUE(odo.pushImu(m.imu(t)).isOk());
    if ((t - kT0) % kFrameDt == 0) ASSERT_TRUE(odo.pushFrame(blankFrame(smallRig(), t)).isOk());
  }
  odo.finish();
  const auto out = odo.takeOutputs();
  ASSERT_EQ(out.size(), static_cast<size_t>(frames));
  EXPECT_EQ(odo.stats().resets, 0u);
  double previous_var = 0.0;
  for (const auto& o : out) {
    ASSERT_TRUE(o.initialized);
    EXPECT_EQ(o.mode, FrameMode::kInertial);
    EXPECT_LT((o.pose.p_IinG - m.position(o.t_ns)).norm(), 1e-6);
    const double var = o.pose_covariance.bottomRightCorner<3, 3>().trace();
    EXPECT_GT(var, previous_var);
    previous_var = var;
  }
  const FrameModeLog& modes = odo.stats().modes;
  EXPECT_EQ(modes.frames(FrameMode::kInertial), static_cast<std::uint64_t>(frames));
  EXPECT_EQ(modes.frames(FrameMode::kVisual), 0u);
  ASSERT_EQ(modes.inertialSpans().size(), 1u);
  EXPECT_EQ(modes.inertialSpanCount(), 1u);
  EXPECT_EQ(modes.inertialSpans()[0].start_ns, kT0);
  EXPECT_EQ(modes.inertialSpans()[0].end_ns, kT0 + (frames - 1) * kFrameDt);
  EXPECT_EQ(modes.inertialSpans()[0].frames, static_cast<std::uint64_t>(frames));
}

TEST(Odometry, ImuRatePosesFollowTheMotionAndLeaveTheFrameOutputsAlone) {
  const Motion m;
  const auto run = [&](bool imu_rate, std::vector<ImuRatePose>* fast) {
    Odometry odo = makeOdometry(groundTruthConfig(), m, kT0 + 2 * kNsPerSec);
    odo.enableImuRatePoses(imu_rate);
    for (TimeNs t = kT0 - 4 * kImuDt; t <= kT0 + kNsPerSec; t += kImuDt) {
      if (t >= kT0 && (t - kT0) % kFrameDt == 0) {
        EXPECT_TRUE(odo.pushFrame(blankFrame(smallRig(), t)).isOk());
      }
      EXPECT_TRUE(odo.pushImu(m.imu(t)).isOk());
      if (fast) {
        for (const ImuRatePose& p : odo.takeImuRatePoses()) fast->push_back(p);
      }
    }
    odo.finish();
    return odo.takeOutputs();
  };
  std::vector<ImuRatePose> fast;
  const auto with = run(true, &fast);
  const auto without = run(false, nullptr);
  ASSERT_EQ(with.size(), without.size());
  for (size_t i = 0; i < with.size(); ++i) {
    EXPECT_EQ(with[i].pose.p_IinG, without[i].pose.p_IinG);
    EXPECT_EQ(with[i].pose.q_ItoG.coeffs(), without[i].pose.q_ItoG.coeffs());
  }
  // One pose per sample from the first frame on (the filter starts there), on the motion.
  ASSERT_EQ(fast.size(), static_cast<size_t>(kNsPerSec / kImuDt + 1));
  EXPECT_EQ(fast.front().t_ns, kT0);
  for (size_t i = 0; i < fast.size(); ++i) {
    EXPECT_EQ(fast[i].t_ns, kT0 + static_cast<TimeNs>(i) * kImuDt);
    EXPECT_LT((fast[i].pose.p_IinG - m.position(fast[i].t_ns)).norm(), 1e-6);
    EXPECT_LT((fast[i].v_IinG - m.v).norm(), 1e-6);
    EXPECT_LT(fast[i].pose.q_ItoG.angularDistance(m.q_ItoG), 1e-6);
    EXPECT_LT(fast[i].w_IinI.norm(), 1e-9);  // the gyro bias removed
  }
  // At a frame's time the prediction is the filter's state after the frame.
  for (const auto& o : with) {
    const size_t i = static_cast<size_t>((o.t_ns - kT0) / kImuDt);
    ASSERT_LT(i, fast.size());
    EXPECT_EQ(fast[i].pose.p_IinG, o.pose.p_IinG);
  }
}

TEST(FrameModeLog, ListsRunsOfInertialFramesFromTheMinimumLength) {
  FrameModeLog log;
  const FrameMode pattern[] = {FrameMode::kNoState,  FrameMode::kVisual,   FrameMode::kInertial,
                               FrameMode::kInertial, FrameMode::kVisual,   FrameMode::kInertial,
                               FrameMode::kInertial, FrameMode::kInertial, FrameMode::kInertial,
                               FrameMode::kVisual};
  TimeNs t = 0;
  for (FrameMode mode : pattern) log.add(t += kFrameDt, mode);
  EXPECT_EQ(log.frames(FrameMode::kNoState), 1u);
  EXPECT_EQ(log.frames(FrameMode::kVisual), 3u);
  EXPECT_EQ(log.frames(FrameMode::kInertial), 6u);
  ASSERT_EQ(log.inertialSpans().size(), 1u);  // the run of 2 is below the minimum of 3
  EXPECT_EQ(log.inertialSpans()[0].start_ns, 6 * kFrameDt);
  EXPECT_EQ(log.inertialSpans()[0].end_ns, 9 * kFrameDt);
  EXPECT_EQ(log.inertialSpans()[0].frames, 4u);
  EXPECT_EQ(log.longestInertialFrames(), 4u);
}

}  // namespace
}  // namespace dsvio::pipeline
