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

}  // namespace
}  // namespace dsvio::frontend
