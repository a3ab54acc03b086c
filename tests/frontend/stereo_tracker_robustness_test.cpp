// StereoTracker under fast rotation (gyro prediction), a left/right gain difference, and bad
// frames (black, white, wrong size, a camera missing, time going backwards).
#include <gtest/gtest.h>

#include "core/feature_ray.hpp"
#include "frontend/stereo_tracker.hpp"
#include "synthetic_views.hpp"

namespace dsvio::frontend {
namespace {

// Fraction of the previous frame's features that temporal KLT kept, averaged over the sequence.
double temporalSurvival(const test::PlaneSequence& s, const TrackerConfig& config) {
  auto tracker = StereoTracker::create(s.rig, config);
  EXPECT_TRUE(tracker.isOk());
  double sum = 0.0;
  int n = 0;
  for (size_t k = 0; k < s.frames.size(); ++k) {
    EXPECT_TRUE(tracker->track(s.frames[k], s.imuFor(k)).isOk());
    const FrameStats& st = tracker->lastStats();
    if (k == 0) continue;
    EXPECT_GT(st.previous, 100);
    // Every lost track has one cause (the loss breakdown of `dsvio track`).
    EXPECT_EQ(st.klt_lost + st.fb_rejected, st.previous - st.temporal_tracked);
    EXPECT_LE(st.outside_lost, st.klt_lost);
    sum += static_cast<double>(st.temporal_tracked) / std::max(1, st.previous);
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

TEST(StereoTrackerRobustness, GyroPredictionKeepsTracksThroughFastRotation) {
  // 2 rad/s about the body z axis (the cameras' vertical): ~46 px of image motion per frame,
  // beyond what a 3-level pyramid captures from a zero-motion guess.
  const test::PlaneSequence s =
      test::makePlaneSequence(4, Eigen::Vector3d(0.1, 0.0, 0.0), Eigen::Vector3d(0.0, 0.3, 2.0));
  TrackerConfig with_gyro;
  TrackerConfig without_gyro;
  without_gyro.use_gyro_prediction = false;
  const double with = temporalSurvival(s, with_gyro);
  const double without = temporalSurvival(s, without_gyro);
  EXPECT_GT(with, 0.85);
  EXPECT_LT(without, 0.5 * with);
}

// Stereo match rate (matched / attempted over the sequence) and the stereo error against truth.
struct StereoResult {
  double match_rate = 0.0;
  double median_error_px = 0.0;
};

StereoResult stereoRun(const test::PlaneSequence& s, const TrackerConfig& config) {
  auto tracker = StereoTracker::create(s.rig, config);
  long attempted = 0, matched = 0;
  std::vector<double> err;
  for (size_t k = 0; k < s.frames.size(); ++k) {
    const auto m = tracker->track(s.frames[k], s.imuFor(k));
    EXPECT_TRUE(m.isOk());
    attempted += tracker->lastStats().stereo_attempted;
    matched += tracker->lastStats().stereo_matched;
    for (const auto& f : m->features) {
      const auto xy1 =
          test::transferThroughPlane(s.plane, s.T_C0toW(k), *planeCoordinates(f.ray0), s.T_C1toW(k));
      if (xy1) err.push_back((*xy1 - *planeCoordinates(f.ray1)).norm() * s.rig.cam1.fx);
    }
  }
  StereoResult r;
  r.match_rate = attempted > 0 ? static_cast<double>(matched) / static_cast<double>(attempted) : 0;
  if (!err.empty()) {
    std::nth_element(err.begin(), err.begin() + static_cast<long>(err.size() / 2), err.end());
    r.median_error_px = err[err.size() / 2];
  }
  return r;
}

TEST(StereoTrackerRobustness, StereoMatchingSurvivesRightCameraGain) {
  const Eigen::Vector3d v(0.3, 0.1, 0.0), w(0.0, 0.1, 0.2);
  const auto plain = stereoRun(test::makePlaneSequence(3, v, w, false, 1.0), TrackerConfig{});
  const auto bright = test::makePlaneSequence(3, v, w, false, 1.6);
  const auto compensated = stereoRun(bright, TrackerConfig{});  // default: histogram matching
  EXPECT_GT(plain.match_rate, 0.9);
  EXPECT_GE(compensated.match_rate, 0.8 * plain.match_rate);
  EXPECT_LT(compensated.median_error_px, 0.2);
  // Without compensation SSD-based KLT loses most stereo matches (the problem being solved).
  TrackerConfig raw;
  raw.photometric = PhotometricMode::kNone;
  EXPECT_LT(stereoRun(bright, raw).match_rate, 0.5 * plain.match_rate);
  // Global equalization works too; CLAHE keeps the matches but its tiles see different content in
  // the two views, which biases them (measured ~0.5 px here): not the default.
  TrackerConfig eq;
  eq.photometric = PhotometricMode::kEqualize;
  const auto equalized = stereoRun(bright, eq);
  EXPECT_GE(equalized.match_rate, 0.8 * plain.match_rate);
  EXPECT_LT(equalized.median_error_px, 0.2);
  TrackerConfig clahe;
  clahe.photometric = PhotometricMode::kClahe;
  EXPECT_GE(stereoRun(bright, clahe).match_rate, 0.8 * plain.match_rate);
}

StereoImages uniform(const test::PlaneSequence& s, std::uint8_t value, TimeNs t_ns) {
  StereoImages img = s.frames[0];
  img.t_ns = t_ns;
  std::fill(img.left.pixels.begin(), img.left.pixels.end(), value);
  std::fill(img.right.pixels.begin(), img.right.pixels.end(), value);
  return img;
}

TEST(StereoTrackerRobustness, BadFramesGiveEmptyMeasurementsOrClearErrors) {
  const test::PlaneSequence s =
      test::makePlaneSequence(3, Eigen::Vector3d(0.2, 0.0, 0.0), Eigen::Vector3d::Zero());
  auto tracker = StereoTracker::create(s.rig, TrackerConfig{});
  ASSERT_TRUE(tracker.isOk());
  ASSERT_GT(tracker->track(s.frames[0], {})->features.size(), 100u);

  // Textureless frames: valid, empty; the tracks are lost.
  const TimeNs dt = test::kFramePeriodNs;
  for (const std::uint8_t v : {std::uint8_t{0}, std::uint8_t{255}}) {
    const auto m = tracker->track(uniform(s, v, tracker->lastStats().t_ns + dt), {});
    ASSERT_TRUE(m.isOk()) << m.message();
    EXPECT_TRUE(m->features.empty());
  }
  TimeNs t = tracker->lastStats().t_ns;

  // Wrong size, a camera missing, an inconsistent buffer: errors naming the problem.
  StereoImages small = s.frames[1];
  small.t_ns = t + dt;
  small.left.width = 640;
  small.left.pixels.resize(640 * 480);
  auto r = tracker->track(small, {});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("640x480 but the calibration says 752x480"), std::string::npos)
      << r.message();

  StereoImages no_right = s.frames[1];
  no_right.t_ns = t + dt;
  no_right.right = ImageU8{};
  r = tracker->track(no_right, {});  // cam1 absent: a monocular frame, not an error
  ASSERT_TRUE(r.isOk()) << r.message();
  for (const FeatureObservation& f : r->features) EXPECT_FALSE(f.has_ray1);
  EXPECT_EQ(tracker->lastStats().right_image, RightImageState::kAbsent);
  t = no_right.t_ns;

  StereoImages short_buffer = s.frames[1];
  short_buffer.t_ns = t + dt;
  short_buffer.left.pixels.resize(100);
  r = tracker->track(short_buffer, {});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("buffer holds 100 bytes"), std::string::npos) << r.message();

  StereoImages past = s.frames[1];
  past.t_ns = t - 1;
  r = tracker->track(past, {});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("not after the previous frame"), std::string::npos) << r.message();

  // Errors left the tracker usable: a good frame brings features back.
  StereoImages good = s.frames[2];
  good.t_ns = t + dt;
  const auto m = tracker->track(good, {});
  ASSERT_TRUE(m.isOk()) << m.message();
  EXPECT_GT(m->features.size(), 100u);
}

TEST(StereoTrackerRobustness, RejectsInvalidConfigAndCalibration) {
  TrackerConfig c;
  c.patch_size_px = 10;
  EXPECT_FALSE(StereoTracker::create(test::syntheticRig(), c).isOk());
  StereoRigCalibration rig = test::syntheticRig();
  rig.cam1.width = 640;
  EXPECT_FALSE(StereoTracker::create(rig, TrackerConfig{}).isOk());
}

}  // namespace
}  // namespace dsvio::frontend

namespace dsvio::frontend {
namespace {

// A black or frozen right image makes the frame monocular: the left tracks go on under their
// ids without a right observation, and are matched into the right image again when it is back.
TEST(StereoTrackerRobustness, UnusableRightImageGivesMonocularFramesUntilItIsBack) {
  const test::PlaneSequence s =
      test::makePlaneSequence(5, Eigen::Vector3d(0.2, 0.0, 0.0), Eigen::Vector3d::Zero());
  auto tracker = StereoTracker::create(s.rig, TrackerConfig{});
  ASSERT_TRUE(tracker.isOk()) << tracker.message();
  const auto first = tracker->track(s.frames[0], {});
  ASSERT_TRUE(first.isOk());
  ASSERT_GT(first->features.size(), 100u);
  EXPECT_EQ(tracker->lastStats().right_image, RightImageState::kUsable);

  StereoImages black = s.frames[1];
  std::fill(black.right.pixels.begin(), black.right.pixels.end(), std::uint8_t{0});
  const auto mono = tracker->track(black, {});
  ASSERT_TRUE(mono.isOk()) << mono.message();
  EXPECT_EQ(tracker->lastStats().right_image, RightImageState::kUniform);
  ASSERT_GT(mono->features.size(), 100u);
  int continued = 0;
  for (const FeatureObservation& f : mono->features) {
    EXPECT_FALSE(f.has_ray1);
    continued += f.id < first->features.back().id + 1 ? 1 : 0;
  }
  EXPECT_GT(continued, 100);

  StereoImages frozen = s.frames[2];
  frozen.right = s.frames[1].right;
  ASSERT_TRUE(tracker->track(frozen, {}).isOk());
  StereoImages frozen_again = s.frames[3];
  frozen_again.right = s.frames[1].right;
  ASSERT_TRUE(tracker->track(frozen_again, {}).isOk());
  EXPECT_EQ(tracker->lastStats().right_image, RightImageState::kFrozen);

  const auto back = tracker->track(s.frames[4], {});
  ASSERT_TRUE(back.isOk()) << back.message();
  EXPECT_EQ(tracker->lastStats().right_image, RightImageState::kUsable);
  int stereo = 0;
  for (const FeatureObservation& f : back->features) stereo += f.has_ray1 ? 1 : 0;
  EXPECT_GT(stereo, 100);
}

}  // namespace
}  // namespace dsvio::frontend
