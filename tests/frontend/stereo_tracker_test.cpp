// StereoTracker on exact renders of a textured plane: tracked points against the true projections,
// stereo matches against the true right projections, ids, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "core/feature_ray.hpp"
#include "frontend/stereo_tracker.hpp"
#include "synthetic_views.hpp"

namespace dsvio::frontend {
namespace {

using test::PlaneSequence;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

// Per-observation errors [px] against the truth: the plane point first seen by each track,
// projected into the later left images (temporal) and into the right image of the same frame.
struct TrackErrors {
  std::vector<double> one_step_px;  // left, the frame after the track started
  std::vector<double> left_px;      // left, every later frame
  std::vector<double> right_px;     // right, every frame
  size_t first_frame_features = 0;
};

TrackErrors runAndCompare(const PlaneSequence& s, const TrackerConfig& config = {}) {
  TrackErrors e;
  auto tracker = StereoTracker::create(s.rig, config);
  EXPECT_TRUE(tracker.isOk()) << tracker.message();
  if (!tracker) return e;
  std::map<std::uint64_t, std::pair<size_t, Eigen::Vector2d>> first;
  for (size_t k = 0; k < s.frames.size(); ++k) {
    const auto m = tracker->track(s.frames[k], s.imuFor(k));
    EXPECT_TRUE(m.isOk()) << m.message();
    if (!m) return e;
    if (k == 0) e.first_frame_features = m->features.size();
    for (const auto& f : m->features) {
      const auto it = first.emplace(f.id, std::make_pair(k, *planeCoordinates(f.ray0))).first;
      const auto T_ref = s.T_C0toW(it->second.first);
      const auto xy0 = test::transferThroughPlane(s.plane, T_ref, it->second.second, s.T_C0toW(k));
      const auto xy1 = test::transferThroughPlane(s.plane, T_ref, it->second.second, s.T_C1toW(k));
      EXPECT_TRUE(xy0 && xy1);
      if (!xy0 || !xy1) continue;
      e.right_px.push_back((*xy1 - *planeCoordinates(f.ray1)).norm() * s.rig.cam1.fx);
      if (it->second.first == k) continue;
      const double left = (*xy0 - *planeCoordinates(f.ray0)).norm() * s.rig.cam0.fx;
      e.left_px.push_back(left);
      if (it->second.first + 1 == k) e.one_step_px.push_back(left);
    }
  }
  return e;
}

TEST(StereoTracker, TracksTranslatingRotatingPlaneToTrueProjections) {
  const PlaneSequence s =
      test::makePlaneSequence(6, Eigen::Vector3d(0.3, 0.2, 0.1), Eigen::Vector3d(0.05, -0.1, 0.2));
  const TrackErrors e = runAndCompare(s);
  EXPECT_GE(e.first_frame_features, 150u);
  ASSERT_GT(e.one_step_px.size(), 100u);
  // One KLT step on a band-limited render: a few hundredths of a pixel; 0.2 px for 95 %.
  EXPECT_LT(median(e.one_step_px), 0.1);
  EXPECT_LT(quantile(e.one_step_px, 0.95), 0.2);
  // Over five frames (errors add up as a random walk) and for the stereo matches.
  EXPECT_LT(median(e.left_px), 0.15);
  EXPECT_LT(median(e.right_px), 0.15);
  EXPECT_LT(quantile(e.right_px, 0.95), 0.5);
}

TEST(StereoTracker, TracksThroughRadtanDistortion) {
  const PlaneSequence s = test::makePlaneSequence(4, Eigen::Vector3d(0.2, -0.2, 0.1),
                                                  Eigen::Vector3d(0.1, 0.2, -0.1), true);
  const TrackErrors e = runAndCompare(s);
  EXPECT_GE(e.first_frame_features, 120u);
  ASSERT_GT(e.one_step_px.size(), 80u);
  EXPECT_LT(median(e.one_step_px), 0.1);
  EXPECT_LT(median(e.left_px), 0.15);
  EXPECT_LT(median(e.right_px), 0.15);
}

TEST(StereoTracker, IdsAreUniqueSortedAndIncreasing) {
  const PlaneSequence s =
      test::makePlaneSequence(5, Eigen::Vector3d(0.8, 0.3, 0.0), Eigen::Vector3d(0.0, 0.0, 0.6));
  auto tracker = StereoTracker::create(s.rig, TrackerConfig{});
  ASSERT_TRUE(tracker.isOk());
  std::uint64_t max_seen = 0;
  bool any = false;
  std::map<std::uint64_t, size_t> last_frame;
  for (size_t k = 0; k < s.frames.size(); ++k) {
    const auto m = tracker->track(s.frames[k], s.imuFor(k));
    ASSERT_TRUE(m.isOk()) << m.message();
    EXPECT_EQ(m->t_ns, s.frames[k].t_ns + s.rig.timeshift_cam_imu_ns);
    std::uint64_t frame_max = 0;
    for (size_t i = 0; i < m->features.size(); ++i) {
      const auto id = m->features[i].id;
      if (i > 0) {
        EXPECT_LT(m->features[i - 1].id, id);
      }
      const auto it = last_frame.find(id);
      if (it == last_frame.end()) {
        if (any) {
          EXPECT_GT(id, max_seen) << "a new track reused an old id";
        }
      } else {
        EXPECT_EQ(it->second + 1, k) << "a lost id came back";
      }
      last_frame[id] = k;
      frame_max = std::max(frame_max, id);
    }
    if (!m->features.empty()) {
      max_seen = std::max(max_seen, frame_max);
      any = true;
    }
  }
}

TEST(StereoTracker, SameInputGivesBitIdenticalOutput) {
  const PlaneSequence s =
      test::makePlaneSequence(5, Eigen::Vector3d(0.5, 0.2, 0.1), Eigen::Vector3d(0.1, 0.3, 0.2));
  auto run = [&] {
    std::vector<FeatureMeasurements> out;
    auto tracker = StereoTracker::create(s.rig, TrackerConfig{});
    for (size_t k = 0; k < s.frames.size(); ++k)
      out.push_back(*tracker->track(s.frames[k], s.imuFor(k)));
    return out;
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].features.size(), b[k].features.size());
    EXPECT_EQ(a[k].t_ns, b[k].t_ns);
    for (size_t i = 0; i < a[k].features.size(); ++i) {
      EXPECT_EQ(a[k].features[i].id, b[k].features[i].id);
      EXPECT_EQ(a[k].features[i].ray0, b[k].features[i].ray0);  // exact, not near
      EXPECT_EQ(a[k].features[i].ray1, b[k].features[i].ray1);
    }
  }
}

}  // namespace
}  // namespace dsvio::frontend
