#include "estimator/filter/feature_map.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace dsvio::estimator {
namespace {

FeatureMeasurements frame(std::initializer_list<std::uint64_t> ids) {
  FeatureMeasurements m;
  for (std::uint64_t id : ids) {
    FeatureObservation o;
    o.id = id;
    o.ray0 = Eigen::Vector3d(0.01 * id, 0.0, 1.0);
    o.ray1 = Eigen::Vector3d(0.01 * id - 0.02, 0.0, 1.0);
    m.features.push_back(o);
  }
  return m;
}

TEST(FeatureMap, TracksObservationsAndTrackingRate) {
  FeatureMap map;
  FrameAddResult r = map.addFrame(1, frame({1, 2, 3}));
  EXPECT_EQ(r.added, 3);
  EXPECT_EQ(r.continued, 0);
  EXPECT_DOUBLE_EQ(r.tracking_rate, 0.0);
  r = map.addFrame(2, frame({2, 3, 4, 5}));
  EXPECT_EQ(r.continued, 2);
  EXPECT_DOUBLE_EQ(r.tracking_rate, 0.5);
  EXPECT_EQ(map.tracksNotSeenIn(2), (std::vector<FeatureId>{1}));
  EXPECT_EQ(map.find(3)->observations.size(), 2u);
  EXPECT_EQ(map.find(9), nullptr);
}

TEST(FeatureMap, SkipsBadObservations) {
  FeatureMap map;
  FeatureMeasurements m = frame({1, 2, 2});
  m.features[0].ray0.x() = std::nan("");
  const FrameAddResult r = map.addFrame(1, m);
  EXPECT_EQ(r.added, 1);
  EXPECT_EQ(r.rejected, 2);
  EXPECT_EQ(map.size(), 1u);
}

TEST(FeatureMap, EraseCloneDropsOnlyTracksItEmpties) {
  FeatureMap map;
  (void)map.addFrame(1, frame({1, 2}));
  (void)map.addFrame(2, frame({2, 3}));
  map.find(3)->observations.clear();  // consumed by an update, still tracked
  map.eraseClone(1);
  EXPECT_EQ(map.find(1), nullptr);
  ASSERT_NE(map.find(2), nullptr);
  EXPECT_EQ(map.find(2)->observations.size(), 1u);
  ASSERT_NE(map.find(3), nullptr);
  // The consumed track continues when seen again.
  const FrameAddResult r = map.addFrame(3, frame({3}));
  EXPECT_EQ(r.continued, 1);
}

}  // namespace
}  // namespace dsvio::estimator
