// The tracker on the real EuRoC MH_01 subset (skipped when ../shared/data is absent).
#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "frontend/stereo_tracker.hpp"
#include "frontend/track_scoring.hpp"
#include "io/euroc_dataset.hpp"

namespace dsvio::frontend {
namespace {

TEST(FrontendRealData, Mh01KeepsFiftyFeaturesEveryFrameAndScoresWell) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  const auto ds = io::EurocDataset::open(dir);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  auto tracker = StereoTracker::create(ds->calibration(), TrackerConfig{});
  ASSERT_TRUE(tracker.isOk()) << tracker.message();
  const auto& imu = ds->imu();
  size_t next = 0;
  std::vector<FeatureMeasurements> all;
  std::vector<std::optional<Pose>> poses;
  for (size_t i = 0; i < 50 && i < ds->size(); ++i) {
    const auto images = ds->loadStereo(i);
    ASSERT_TRUE(images.isOk()) << images.message();
    std::vector<ImuSample> batch;
    while (next < imu.size()) {
      batch.push_back(imu[next]);
      if (imu[next++].t_ns >= images->t_ns) break;
    }
    const auto m = tracker->track(*images, batch);
    ASSERT_TRUE(m.isOk()) << m.message();
    EXPECT_GE(m->features.size(), 50u) << "frame " << i;
    poses.push_back(interpolateGroundTruth(ds->groundTruth(), m->t_ns));
    all.push_back(*m);
  }
  // Against triangulation with the (imperfect) ground-truth poses; the bound is 0.6 px.
  const TrackScore score = scoreTracks(all, poses, ds->calibration());
  EXPECT_GT(score.tracks_scored, 300u);
  EXPECT_LT(score.reprojection_median_px, 0.6);
  EXPECT_LT(score.epipolar_median_px, 0.5);
}

std::vector<FeatureMeasurements> runFrames(const io::EurocDataset& ds, size_t frames) {
  auto tracker = StereoTracker::create(ds.calibration(), TrackerConfig{});
  std::vector<FeatureMeasurements> out;
  size_t next = 0;
  for (size_t i = 0; i < frames && i < ds.size(); ++i) {
    const auto images = ds.loadStereo(i);
    std::vector<ImuSample> batch;
    while (next < ds.imu().size()) {
      batch.push_back(ds.imu()[next]);
      if (ds.imu()[next++].t_ns >= images->t_ns) break;
    }
    out.push_back(*tracker->track(*images, batch));
  }
  return out;
}

TEST(FrontendRealData, Mh01TrackingIsDeterministic) {
  DSVIO_REQUIRE_EUROC(dir, "MH_01_easy_0to10s");
  const auto ds = io::EurocDataset::open(dir);
  ASSERT_TRUE(ds.isOk()) << ds.message();
  const auto a = runFrames(*ds, 25), b = runFrames(*ds, 25);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].features.size(), b[k].features.size()) << "frame " << k;
    for (size_t i = 0; i < a[k].features.size(); ++i) {
      ASSERT_EQ(a[k].features[i].id, b[k].features[i].id);
      ASSERT_EQ(a[k].features[i].ray0, b[k].features[i].ray0);
      ASSERT_EQ(a[k].features[i].ray1, b[k].features[i].ray1);
    }
  }
}

}  // namespace
}  // namespace dsvio::frontend
