// The tracker on sequences rendered by the simulator (dsvio sim's code path: spline trajectory,
// textured room, EuRoC rig with radtan distortion, sensor noise), scored against the exact ground
// truth.
#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "frontend/stereo_tracker.hpp"
#include "frontend/track_scoring.hpp"
#include "frontend/track_statistics.hpp"
#include "io/euroc_dataset.hpp"
#include "sim/simulate.hpp"

namespace dsvio::frontend {
namespace {

std::filesystem::path simulateSequence(const std::string& name, const std::string& profile,
                                       double duration_s, const std::string& photometric = "") {
  sim::SimConfig config;
  config.profile = profile;
  config.duration_s = duration_s;
  config.seed = 3;
  config.clean = true;  // exact calibration: the scores measure the tracker, not the rig's errors
  config.photometric = *sim::parsePhotometric(photometric);
  const auto out = test::scratchDir("frontend_sim_" + name) / "seq";
  const auto summary = sim::simulate(config, out);
  EXPECT_TRUE(summary.isOk()) << summary.message();
  return out;
}

struct TrackedRun {
  std::vector<FeatureMeasurements> measurements;
  std::vector<std::optional<Pose>> poses;
  TrackStatistics stats;
  double temporal_survival = 0.0;  // mean fraction of features kept by temporal KLT
  StereoRigCalibration rig;
};

TrackedRun track(const std::filesystem::path& dir, const TrackerConfig& config) {
  TrackedRun run;
  const auto ds = io::EurocDataset::open(dir);
  EXPECT_TRUE(ds.isOk()) << ds.message();
  if (!ds) return run;
  run.rig = ds->calibration();
  auto tracker = StereoTracker::create(run.rig, config);
  TrackStatisticsAccumulator acc;
  size_t next = 0;
  double survival = 0.0;
  int n = 0;
  for (size_t i = 0; i < ds->size(); ++i) {
    const auto images = ds->loadStereo(i);
    EXPECT_TRUE(images.isOk()) << images.message();
    std::vector<ImuSample> batch;
    while (next < ds->imu().size()) {
      batch.push_back(ds->imu()[next]);
      if (ds->imu()[next++].t_ns >= images->t_ns) break;
    }
    const auto m = tracker->track(*images, batch);
    EXPECT_TRUE(m.isOk()) << m.message();
    const FrameStats& st = tracker->lastStats();
    acc.add(*m, st, 0.0);
    if (st.previous > 0) {
      survival += static_cast<double>(st.temporal_tracked) / st.previous;
      ++n;
    }
    run.poses.push_back(interpolateGroundTruth(ds->groundTruth(), m->t_ns));
    run.measurements.push_back(*m);
  }
  run.stats = acc.summary();
  run.temporal_survival = n > 0 ? survival / n : 0.0;
  return run;
}

TEST(FrontendSim, RenderedMavFlightMeetsTheAccuracyTargets) {
  const auto dir = simulateSequence("mav", "mav", 3.0);
  const TrackedRun run = track(dir, TrackerConfig{});
  ASSERT_EQ(run.measurements.size(), 60u);
  EXPECT_GE(run.stats.features_median, 120.0);
  EXPECT_GE(run.stats.features_min, 50);
  const TrackScore score = scoreTracks(run.measurements, run.poses, run.rig);
  EXPECT_GT(score.tracks_scored, 200u);
  EXPECT_LE(score.reprojection_median_px, 0.2);
  EXPECT_GE(score.epipolar_within_1px_pct, 98.0);
}

TEST(FrontendSim, GyroPredictionKeepsTracksInTheAggressiveProfile) {
  const auto dir = simulateSequence("aggressive", "aggressive", 3.0);
  TrackerConfig no_gyro;
  no_gyro.use_gyro_prediction = false;
  const TrackedRun with = track(dir, TrackerConfig{});
  const TrackedRun without = track(dir, no_gyro);
  EXPECT_GT(with.temporal_survival, without.temporal_survival + 0.05);
  EXPECT_GT(with.stats.track_length_mean, without.stats.track_length_mean);
  const TrackScore score = scoreTracks(with.measurements, with.poses, with.rig);
  EXPECT_LE(score.reprojection_median_px, 0.3);
}

TEST(FrontendSim, RightCameraGainKeepsStereoMatchRate) {
  const auto plain = track(simulateSequence("gain1", "mav", 2.0), TrackerConfig{});
  const auto bright = track(simulateSequence("gain16", "mav", 2.0, "gain1=1.6"), TrackerConfig{});
  EXPECT_GE(bright.stats.stereo_match_rate, 0.8 * plain.stats.stereo_match_rate);
  const TrackScore score = scoreTracks(bright.measurements, bright.poses, bright.rig);
  EXPECT_LE(score.reprojection_median_px, 0.2);
}

// The epipolar split on real tracks: with the exact rig the field is near zero; scored with a rig
// whose stereo rotation is off by 1 mrad about C1's x axis, the epipolar lines move by about
// f · 1 mrad everywhere, which the field takes up while the per-match part stays as it was.
TEST(FrontendSim, EpipolarSplitPutsAStereoRotationErrorIntoTheField) {
  const TrackedRun run = track(simulateSequence("split", "mav", 2.0), TrackerConfig{});
  TrackScore exact, rotated;
  scoreEpipolar(run.measurements, run.rig, exact);
  ASSERT_TRUE(exact.epipolar_field.fitted);
  EXPECT_LT(exact.epipolar_field.field_rms_px, 0.05);

  StereoRigCalibration off = run.rig;
  const double angle = 1e-3;
  const Eigen::Isometry3d T_C0toC1 =
      Eigen::Isometry3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX())) * run.rig.T_C0toC1();
  off.T_C1toI = run.rig.T_C0toI * T_C0toC1.inverse();
  scoreEpipolar(run.measurements, off, rotated);
  ASSERT_TRUE(rotated.epipolar_field.fitted);
  const double expected_px = angle * 0.5 * (run.rig.cam1.fx + run.rig.cam1.fy);
  EXPECT_NEAR(rotated.epipolar_field.field_rms_px, expected_px, 0.15 * expected_px);
  EXPECT_NEAR(rotated.epipolar_field.per_match_median_px, exact.epipolar_field.per_match_median_px,
              0.2 * exact.epipolar_field.per_match_median_px + 0.01);
}

}  // namespace
}  // namespace dsvio::frontend
