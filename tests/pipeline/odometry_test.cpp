// pipeline::Odometry on synthetic input with a closed-form answer: blank images (no features, so
// the estimator only propagates) and the IMU of a known motion (constant velocity, fixed tilt).
// Checks time ordering (frames held until IMU covers them, any interleaving gives the same
// outputs), refusal and counting of bad input, initialization and health resets.
#include "pipeline/odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/rotation.hpp"
#include "odometry_fixture.hpp"

namespace dsvio::pipeline {
namespace {

using namespace odometry_fixture;  // NOLINT(google-build-using-namespace)

// Frames at kT0 + k·50 ms (camera clock = IMU clock: no timeshift in the rig).
std::vector<OdometryOutput> runInterleaved(const Motion& m, int frames, TimeNs frame_lead_ns) {
  const StereoRigCalibration rig = smallRig();
  Odometry odo = makeOdometry(groundTruthConfig(), m, kT0 + frames * kFrameDt + kFrameDt);
  // frame_lead_ns > 0: frames are pushed that long before the IMU reaches them; < 0: after.
  TimeNs t_imu = kT0 - 4 * kImuDt;
  const TimeNs t_imu_end = kT0 + frames * kFrameDt + 400'000'000;
  int k = 0;
  while (k < frames || t_imu <= t_imu_end) {
    const TimeNs t_frame = kT0 + k * kFrameDt;
    if (k < frames && (t_frame <= t_imu + frame_lead_ns || t_imu > t_imu_end)) {
      EXPECT_TRUE(odo.pushFrame(blankFrame(rig, t_frame)).isOk());
      ++k;
    } else {
      EXPECT_TRUE(odo.pushImu(m.imu(t_imu)).isOk());
      t_imu += kImuDt;
    }
  }
  odo.finish();
  EXPECT_EQ(odo.stats().frames_without_imu + odo.stats().frames_late, 0u);
  return odo.takeOutputs();
}

TEST(Odometry, FrameIsHeldUntilImuCoversItAndPoseMatchesTheMotion) {
  const Motion m;
  const StereoRigCalibration rig = smallRig();
  Odometry odo = makeOdometry(groundTruthConfig(), m, kT0 + 2 * kNsPerSec);
  for (TimeNs t = kT0 - 2 * kImuDt; t <= kT0; t += kImuDt)
    ASSERT_TRUE(odo.pushImu(m.imu(t)).isOk());
  ASSERT_TRUE(odo.pushFrame(blankFrame(rig, kT0)).isOk());
  const auto first = odo.takeOutputs();
  ASSERT_EQ(first.size(), 1u);  // IMU already at the frame time
  EXPECT_TRUE(first[0].initialized);
  // The next frame comes before its IMU: held, then released by the sample at its time.
  const TimeNs t1 = kT0 + kFrameDt;
  ASSERT_TRUE(odo.pushFrame(blankFrame(rig, t1)).isOk());
  for (TimeNs t = kT0 + kImuDt; t < t1; t += kImuDt) {
    ASSERT_TRUE(odo.pushImu(m.imu(t)).isOk());
    EXPECT_EQ(odo.pendingFrames(), 1u);
    EXPECT_TRUE(odo.takeOutputs().empty());
  }
  ASSERT_TRUE(odo.pushImu(m.imu(t1)).isOk());
  const auto second = odo.takeOutputs();
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(odo.pendingFrames(), 0u);
  EXPECT_EQ(second[0].t_ns, t1);
  ASSERT_TRUE(second[0].initialized);
  EXPECT_EQ(second[0].init, InitMode::kGroundTruth);
  // Exact biases and constant inputs: propagation reproduces the motion.
  EXPECT_LT((second[0].pose.p_IinG - m.position(t1)).norm(), 1e-6);
  EXPECT_LT((second[0].v_IinG - m.v).norm(), 1e-6);
  EXPECT_LT(second[0].pose.q_ItoG.angularDistance(m.q_ItoG), 1e-6);
  EXPECT_TRUE(second[0].pose_covariance.allFinite());
  EXPECT_GT(second[0].pose_covariance.diagonal().minCoeff(), 0.0);
}

TEST(Odometry, AnyInterleavingGivesBitIdenticalOutputs) {
  Motion m;
  const auto reference = runInterleaved(m, 30, 0);
  ASSERT_EQ(reference.size(), 30u);
  for (const TimeNs lead : {TimeNs{40'000'000}, TimeNs{-300'000'000}, TimeNs{-3 * kImuDt / 2}}) {
    const auto other = runInterleaved(m, 30, lead);
    ASSERT_EQ(other.size(), reference.size()) << lead;
    for (size_t i = 0; i < other.size(); ++i) {
      EXPECT_EQ(other[i].t_ns, reference[i].t_ns);
      EXPECT_EQ(other[i].pose.p_IinG, reference[i].pose.p_IinG)
          << "frame " << i << " lead " << lead;
      EXPECT_EQ(other[i].pose.q_ItoG.coeffs(), reference[i].pose.q_ItoG.coeffs());
    }
  }
  EXPECT_LT((reference.back().pose.p_IinG - m.position(reference.back().t_ns)).norm(), 1e-6);
}

TEST(Odometry, OutOfOrderAndNonFiniteImuAreRefusedAndCounted) {
  const Motion m;
  const StereoRigCalibration rig = smallRig();
  Odometry odo = makeOdometry(groundTruthConfig(), m, kT0 + kNsPerSec);
  ASSERT_TRUE(odo.pushImu(m.imu(kT0)).isOk());
  ASSERT_TRUE(odo.pushFrame(blankFrame(rig, kT0)).isOk());
  ASSERT_TRUE(odo.pushImu(m.imu(kT0 + kImuDt)).isOk());
  const Status dup = odo.pushImu(m.imu(kT0 + kImuDt));
  EXPECT_FALSE(dup.isOk());
  EXPECT_NE(dup.message().find("not after the previous"), std::string::npos) << dup.message();
  EXPECT_FALSE(odo.pushImu(m.imu(kT0 - kImuDt)).isOk());
  ImuSample nan = m.imu(kT0 + 2 * kImuDt);
  nan.a_mps2.y() = std::numeric_limits<double>::quiet_NaN();
  const Status bad = odo.pushImu(nan);
  EXPECT_NE(bad.message().find("not finite"), std::string::npos) << bad.message();
  ImuSample inf = m.imu(kT0 + 2 * kImuDt);
  inf.w_radps.x() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(odo.pushImu(inf).isOk());
  EXPECT_EQ(odo.stats().imu_rejected_out_of_order, 2u);
  EXPECT_EQ(odo.stats().imu_rejected_non_finite, 2u);
  // The stream continues as if the bad rows were not there.
  for (TimeNs t = kT0 + 2 * kImuDt; t <= kT0 + kFrameDt; t += kImuDt) {
    ASSERT_TRUE(odo.pushImu(m.imu(t)).isOk());
  }
  ASSERT_TRUE(odo.pushFrame(blankFrame(rig, kT0 + kFrameDt)).isOk());
  odo.finish();
  const auto out = odo.takeOutputs();
  ASSERT_EQ(out.size(), 2u);
  ASSERT_TRUE(out[1].initialized);
  EXPECT_LT((out[1].pose.p_IinG - m.position(kT0 + kFrameDt)).norm(), 1e-6);
}

TEST(Odometry, BadFramesAreRefusedAndFramesWithoutImuSkipped) {
  const Motion m;
  const StereoRigCalibration rig = smallRig();
  Odometry odo = makeOdometry(groundTruthConfig(), m, kT0 + 3 * kNsPerSec);
  // A frame before any IMU: released by the first sample, but nothing supports it.
  ASSERT_TRUE(odo.pushFrame(blankFrame(rig, kT0 - kFrameDt)).isOk());
  StereoImages small = blankFrame(rig, kT0);
  small.right.width -= 1;
  EXPECT_FALSE(odo.pushFrame(small).isOk());
  EXPECT_FALSE(odo.pushFrame(StereoImages{}).isOk());
  EXPECT_FALSE(odo.pushFrame(blankFrame(rig, kT0 - kFrameDt)).isOk());  // not after the previous
  EXPECT_EQ(odo.stats().frames_refused, 3u);
  for (TimeNs t = kT0; t <= kT0 + kNsPerSec; t += kImuDt) ASSERT_TRUE(odo.pushImu(m.imu(t)).isOk());
  EXPECT_EQ(odo.stats().frames_without_imu, 1u);
  EXPECT_TRUE(odo.takeOutputs().empty());
  // An IMU gap of 0.5 s: frames inside it are skipped, the estimator bridges the gap.
  const TimeNs gap_end = kT0 + kNsPerSec + kNsPerSec / 2;
  for (TimeNs t = kT0 + kNsPerSec; t <= kT0 + 2 * kNsPerSec; t += kFrameDt) {
    ASSERT_TRUE(odo.pushFrame(blankFrame(rig, t)).isOk());
  }
  for (TimeNs t = gap_end; t <= kT0 + 2 * kNsPerSec + kFrameDt; t += kImuDt) {
    ASSERT_TRUE(odo.pushImu(m.imu(t)).isOk());
  }
  odo.finish();
  const auto out = odo.takeOutputs();
  // Frame at 1.0 s (initializes), frames at 1.5 .. 2.0 s; 1.05 .. 1.45 s are inside the gap.
  EXPECT_EQ(odo.stats().frames_without_imu, 1u + 9u);
  ASSERT_EQ(out.size(), 11u + 1u);
  EXPECT_GE(odo.estimatorStats().imu_gaps, 1u);
  for (const auto& o : out) {
    ASSERT_TRUE(o.initialized);
    EXPECT_TRUE(o.pose.p_IinG.allFinite());
    // Constant inputs: even the bridged gap is propagated exactly.
    EXPECT_LT((o.pose.p_IinG - m.position(o.t_ns)).norm(), 1e-6);
  }
}

TEST(Odometry, StarvationResetsAndReinitializesFromGroundTruth) {
  const Motion m;
  const StereoRigCalibration rig = smallRig();
  OdometryConfig config = groundTruthConfig();
  config.health.max_frames_without_update = 5;
  Odometry odo = makeOdometry(config, m, kT0 + 2 * kNsPerSec);
  int k = 0;
  for (TimeNs t = kT0; t <= kT0 + kNsPerSec; t += kImuDt) {
    ASSERT_TRUE(odo.pushImu(m.imu(t)).isOk());
    if (t == kT0 + k * kFrameDt) {
      ASSERT_TRUE(odo.pushFrame(blankFrame(rig, t)).isOk());
      ++k;
    }
  }
  odo.finish();
  const auto out = odo.takeOutputs();
  ASSERT_EQ(out.size(), 21u);
  // The count of frames without an update restarts at each initialization; the 6th such frame
  // (index 5) fails the check and the next one re-initializes: a cycle of 6 frames.
  EXPECT_EQ(odo.stats().resets, 3u);
  EXPECT_EQ(odo.stats().initializations, 4u);
  ASSERT_FALSE(odo.stats().reset_events.empty());
  EXPECT_NE(odo.stats().reset_events[0].reason.find("update"), std::string::npos)
      << odo.stats().reset_events[0].reason;
  for (size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i].initialized, i % 6 != 5) << i;
  for (const auto& o : out) {
    if (o.initialized) {
      EXPECT_LT((o.pose.p_IinG - m.position(o.t_ns)).norm(), 1e-6);
    }
  }
}

TEST(Odometry, PositionUncertaintyAboveTheThresholdResets) {
  const Motion m;
  OdometryConfig config = groundTruthConfig();
  config.health.max_position_std_m = 1e-4;  // below the initial 1 mm
  Odometry odo = makeOdometry(config, m, kT0 + kNsPerSec);
  for (TimeNs t = kT0; t <= kT0 + 4 * kFrameDt; t += kImuDt) {
    ASSERT_TRUE(odo.pushImu(m.imu(t)).isOk());
    if ((t - kT0) % kFrameDt == 0) {
      ASSERT_TRUE(odo.pushFrame(blankFrame(smallRig(), t)).isOk());
    }
  }
  odo.finish();
  for (const auto& o : odo.takeOutputs()) EXPECT_FALSE(o.initialized);
  EXPECT_EQ(odo.stats().resets, 5u);
  EXPECT_NE(odo.stats().reset_events[0].reason.find("position std"), std::string::npos);
}

TEST(Odometry, StaticInitializationWaitsForStillnessAndRecoversTiltAndGyroBias) {
  Motion m;
  m.v.setZero();
  const StereoRigCalibration rig = smallRig();
  OdometryConfig config;
  config.init = InitMode::kStatic;
  config.health.max_frames_without_update = 0;
  auto created = Odometry::create(rig, config);
  ASSERT_TRUE(created.isOk()) << created.message();
  Odometry odo = std::move(*created);
  std::vector<OdometryOutput> out;
  for (TimeNs t = kT0; t <= kT0 + 2 * kNsPerSec; t += kImuDt) {
    ImuSample s = m.imu(t);
    if (t < kT0 + kNsPerSec / 2) {  // wobbling at first
      s.w_radps.x() += 0.3 * std::sin(2 * M_PI * 3.0 * nsToSec(t - kT0));
    }
    ASSERT_TRUE(odo.pushImu(s).isOk());
    if ((t - kT0) % kFrameDt == 0) {
      ASSERT_TRUE(odo.pushFrame(blankFrame(rig, t)).isOk());
    }
  }
  odo.finish();
  out = odo.takeOutputs();
  ASSERT_EQ(out.size(), 41u);
  ASSERT_TRUE(odo.stats().initialized_at_ns.has_value()) << odo.stats().last_init_message;
  // A still second is needed after the motion ends at 0.5 s.
  EXPECT_GE(*odo.stats().initialized_at_ns, kT0 + 3 * kNsPerSec / 2);
  EXPECT_LE(*odo.stats().initialized_at_ns, kT0 + 3 * kNsPerSec / 2 + 2 * kFrameDt);
  const OdometryOutput& last = out.back();
  ASSERT_TRUE(last.initialized);
  // Roll and pitch: gravity direction in I as the truth (the accelerometer bias tilts it by about
  // |b_a|/g); yaw is free.
  const Eigen::Vector3d up_true = m.q_ItoG.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_est = last.pose.q_ItoG.conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, up_true.dot(up_est))), 0.06 / kDefaultGravity_mps2 + 1e-3);
  // Position: the accelerometer bias along gravity is not separable at rest, so the filter sees
  // a vertical acceleration of |a_m| - g from the start (closed form of constant acceleration).
  const double a_z = m.imu(kT0).a_mps2.norm() - kDefaultGravity_mps2;
  const double T = nsToSec(last.t_ns - *odo.stats().initialized_at_ns);
  EXPECT_LT((last.pose.p_IinG - Eigen::Vector3d(0, 0, 0.5 * a_z * T * T)).norm(), 1e-6);
  EXPECT_EQ(last.init, InitMode::kStatic);
}

TEST(Odometry, CameraTimeIsMovedOntoTheImuClockByTheTimeshift) {
  const Motion m;
  StereoRigCalibration rig = smallRig();
  rig.timeshift_cam_imu_ns = 3'000'000;  // t_imu = t_cam + 3 ms
  auto created = Odometry::create(rig, groundTruthConfig(), m.groundTruth(kT0 + kNsPerSec, true));
  ASSERT_TRUE(created.isOk()) << created.message();
  Odometry odo = std::move(*created);
  for (TimeNs t = kT0; t <= kT0 + kFrameDt; t += kImuDt) ASSERT_TRUE(odo.pushImu(m.imu(t)).isOk());
  // Camera stamp kT0 + 45 ms is kT0 + 48 ms on the IMU clock: covered, processed at once.
  ASSERT_TRUE(odo.pushFrame(blankFrame(rig, kT0 + kFrameDt - 5'000'000)).isOk());
  // Camera stamp kT0 + 50 ms is kT0 + 53 ms: held until an IMU sample at or after it.
  ASSERT_TRUE(odo.pushFrame(blankFrame(rig, kT0 + kFrameDt)).isOk());
  EXPECT_EQ(odo.pendingFrames(), 1u);
  ASSERT_TRUE(odo.pushImu(m.imu(kT0 + kFrameDt + kImuDt)).isOk());
  const auto out = odo.takeOutputs();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].t_ns, kT0 + kFrameDt - 2'000'000);
  EXPECT_EQ(out[1].t_ns, kT0 + kFrameDt + 3'000'000);
  for (const auto& o : out) {
    ASSERT_TRUE(o.initialized);
    EXPECT_LT((o.pose.p_IinG - m.position(o.t_ns)).norm(), 1e-6);  // the truth at the IMU time
  }
}

TEST(Odometry, NonFiniteGroundTruthIsNotUsedToInitialize) {
  const Motion m;
  std::vector<GroundTruthState> gt = m.groundTruth(kT0 + kNsPerSec, true);
  for (auto& g : gt) {
    if (g.t_ns >= kT0 - kImuDt && g.t_ns <= kT0 + kImuDt) g.pose.p_IinG.x() = std::nan("");
  }
  auto created = Odometry::create(smallRig(), groundTruthConfig(), gt);
  ASSERT_TRUE(created.isOk()) << created.message();
  Odometry odo = std::move(*created);
  for (TimeNs t = kT0; t <= kT0 + kFrameDt; t += kImuDt) {
    ASSERT_TRUE(odo.pushImu(m.imu(t)).isOk());
    if ((t - kT0) % kFrameDt == 0) {
      ASSERT_TRUE(odo.pushFrame(blankFrame(smallRig(), t)).isOk());
    }
  }
  odo.finish();
  const auto out = odo.takeOutputs();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FALSE(out[0].initialized);  // NaN rows around the first frame
  EXPECT_NE(odo.stats().initialized_at_ns, std::optional<TimeNs>(kT0));
  ASSERT_TRUE(out[1].initialized);  // the next frame has clean rows
  EXPECT_LT((out[1].pose.p_IinG - m.position(out[1].t_ns)).norm(), 1e-9);
}

TEST(Odometry, BuffersAreBounded) {
  const Motion m;
  OdometryConfig config = groundTruthConfig();
  config.buffer.max_pending_frames = 3;
  Odometry odo = makeOdometry(config, m, kT0 + 3 * kNsPerSec);
  // IMU without frames: only buffer.max_imu_buffer_s (1 s) of it is kept.
  for (TimeNs t = kT0; t <= kT0 + 2 * kNsPerSec; t += kImuDt) {
    ASSERT_TRUE(odo.pushImu(m.imu(t)).isOk());
  }
  EXPECT_EQ(odo.pendingImu(), 201u);
  // Frames while the IMU stalls: at most 3 wait; the oldest beyond that is processed with the
  // IMU there is (here: none close enough, so it is skipped and counted).
  for (int k = 1; k <= 6; ++k) {
    ASSERT_TRUE(odo.pushFrame(blankFrame(smallRig(), kT0 + 2 * kNsPerSec + k * kFrameDt)).isOk());
    EXPECT_LE(odo.pendingFrames(), 3u);
  }
  EXPECT_EQ(odo.stats().frames_without_imu, 3u);
  EXPECT_TRUE(odo.takeOutputs().empty());
}

TEST(Odometry, CreateRefusesGroundTruthModeWithoutGroundTruthAndUnknownModes) {
  OdometryConfig config;
  config.init = InitMode::kGroundTruth;
  const auto odo = Odometry::create(smallRig(), config);
  ASSERT_FALSE(odo.isOk());
  EXPECT_NE(odo.message().find("needs ground truth"), std::string::npos) << odo.message();
  const auto mode = parseInitMode("moving");
  ASSERT_FALSE(mode.isOk());
  EXPECT_EQ(mode.message(),
            "--init: unknown initialization mode 'moving' (available: static, groundtruth, "
            "dynamic, auto)");
  for (InitMode m :
       {InitMode::kStatic, InitMode::kGroundTruth, InitMode::kDynamic, InitMode::kAuto}) {
    EXPECT_EQ(*parseInitMode(toString(m)), m);
  }
  EXPECT_EQ(*parseInitMode("groundtruth"), InitMode::kGroundTruth);
  EXPECT_EQ(toString(*parseInitMode("static")), "static");
  config.tracker.patch_size_px = 10;  // even: the tracker refuses it
  EXPECT_FALSE(Odometry::create(smallRig(), config, Motion().groundTruth(kT0, true)).isOk());
}

}  // namespace
}  // namespace dsvio::pipeline
