// KeyframeClonePolicy on clone sequences with known parallax: the parallax and tracking criteria,
// rotation compensation, a bounded window that loses non-keyframes first (the oldest clones when
// all are keyframes), and the estimator running with it on the synthetic world.
#include "estimator/clones/keyframe_clone_policy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "estimator/msckf/msckf_config.hpp"
#include "sim_runner.hpp"

namespace dsvio::estimator {
namespace {

// The tests' image is VINS-Mono's: the default 10 px parallax at focal 460.
constexpr double kFocal_px = 460.0;

// A window driven like MsckfEstimator::processFrame does: add clone + observations, tell the
// policy, ask it what to remove, remove it.
struct Harness {
  explicit Harness(const KeyframePolicyConfig& c, int max_clones = 10)
      : policy(c, kFocal_px), max(max_clones) {}

  // The camera sits at rotation R_GtoC0 (identity by default); feature i (ids first_id .. +n)
  // is seen at base_i + shift, or at the rotated base when rotate is set.
  std::vector<CloneId> addFrame(const Eigen::Vector2d& shift, int n, std::uint64_t first_id = 0,
                                const Eigen::Matrix3d& R_GtoC0 = Eigen::Matrix3d::Identity()) {
    CloneState c;
    c.id = next_id++;
    c.q_GtoC0 = rotToJpl(R_GtoC0);
    clones.push_back(c);
    FeatureMeasurements m;
    for (int i = 0; i < n; ++i) {
      const std::uint64_t id = first_id + i;
      const Eigen::Vector2d base(-0.3 + 0.6 * (id % 10) / 9.0, -0.2 + 0.4 * ((id / 10) % 10) / 9.0);
      // Bearing fixed in G: seen through R_GtoC0 (pure rotation) plus an image shift.
      const Eigen::Vector3d b = R_GtoC0 * base.homogeneous();
      const Eigen::Vector3d ray = (b.hnormalized() + shift).homogeneous();
      m.features.push_back({id, ray, ray});
    }
    const FrameAddResult added = features.addFrame(c.id, m);
    const CloneWindowView view{clones, features, added.tracking_rate, max};
    policy.onFrameAdded(view);
    keyframe_now = policy.isKeyframe(c.id);
    before_removal.clear();
    for (const CloneState& s : clones) before_removal.push_back(policy.isKeyframe(s.id));
    std::vector<CloneId> rm;
    if (static_cast<int>(clones.size()) > max) rm = policy.selectClonesToRemove(view);
    for (CloneId id : rm) {
      features.eraseClone(id);
      for (size_t i = 0; i < clones.size(); ++i) {
        if (clones[i].id == id) {
          clones.erase(clones.begin() + static_cast<long>(i));
          break;
        }
      }
    }
    return rm;
  }

  KeyframeClonePolicy policy;
  int max;
  std::vector<CloneState> clones;
  FeatureMap features;
  CloneId next_id = 1;
  bool keyframe_now = false;
  std::vector<bool> before_removal;  // keyframe flags of `clones` before the last removal
};

TEST(KeyframeClonePolicy, ParallaxCriterion) {
  Harness h({}, 100);
  const double step = 0.004;  // per frame; threshold 10/460 = 0.0217 → every 6th frame
  std::vector<int> keyframes;
  for (int k = 0; k < 20; ++k) {
    h.addFrame(Eigen::Vector2d(step * k, 0.0), 100);
    if (h.keyframe_now) keyframes.push_back(k);
    if (k > 0 && k < 6) {
      EXPECT_NEAR(h.policy.lastParallax(), step * k, 1e-12);
    }
  }
  EXPECT_EQ(keyframes, (std::vector<int>{0, 6, 12, 18}));
}

TEST(KeyframeClonePolicy, TrackingCriterion) {
  Harness h({}, 100);
  h.addFrame(Eigen::Vector2d::Zero(), 100);
  h.addFrame(Eigen::Vector2d::Zero(), 100);
  EXPECT_FALSE(h.keyframe_now);
  // Only 40 features continue (ids 60..99) and 60 new ones appear: below 50 tracked.
  h.addFrame(Eigen::Vector2d::Zero(), 100, 60);
  EXPECT_TRUE(h.keyframe_now);
  EXPECT_NEAR(h.policy.lastParallax(), 0.0, 1e-12);
}

TEST(KeyframeClonePolicy, RotationCompensation) {
  const Eigen::Matrix3d R1 = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).matrix();
  for (bool compensate : {true, false}) {
    KeyframePolicyConfig c;
    c.compensate_rotation = compensate;
    Harness h(c, 100);
    h.addFrame(Eigen::Vector2d::Zero(), 100);
    h.addFrame(Eigen::Vector2d::Zero(), 100, 0, R1);  // pure rotation: 0.05 rad ≈ 23 px at 460
    EXPECT_EQ(h.keyframe_now, !compensate);
    if (compensate) {
      EXPECT_NEAR(h.policy.lastParallax(), 0.0, 1e-9);
    } else {
      EXPECT_GT(h.policy.lastParallax(), 0.04);
    }
  }
}

TEST(KeyframeClonePolicy, BoundedWindowRemovesNonKeyframesFirst) {
  Harness h({}, 10);
  int removed_keyframes = 0, removed_others = 0;
  for (int k = 0; k < 200; ++k) {
    const std::vector<CloneState> before_ids = h.clones;  // before this frame's clone
    const std::vector<CloneId> rm = h.addFrame(Eigen::Vector2d(0.004 * k, 0.0), 100);
    ASSERT_LE(static_cast<int>(h.clones.size()), h.max);
    if (k >= h.max) {
      ASSERT_GE(static_cast<int>(h.clones.size()), h.max - 1);
    }
    if (rm.empty()) continue;
    ASSERT_EQ(rm.size(), 2u);
    // The window before removal: before_ids + the new clone, flags in h.before_removal.
    std::vector<CloneId> nonkey, key;
    for (size_t i = 0; i < before_ids.size(); ++i) {
      (h.before_removal[i] ? key : nonkey).push_back(before_ids[i].id);
    }
    // Expected: the oldest non-keyframes (never the newest), topped up by the oldest keyframes.
    std::vector<CloneId> expected(nonkey.begin(),
                                  nonkey.begin() + std::min<size_t>(2, nonkey.size()));
    for (size_t i = 0; expected.size() < 2; ++i) expected.push_back(key[i]);
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(rm, expected) << "frame " << k;
    for (CloneId id : rm) {
      const bool was_key = (id - 1) % 6 == 0;  // the parallax criterion marks every 6th frame
      removed_keyframes += was_key;
      removed_others += !was_key;
    }
  }
  std::cout << "removed " << removed_others << " non-keyframes, " << removed_keyframes
            << " keyframes\n";
  EXPECT_GT(removed_others, removed_keyframes);
  EXPECT_GT(removed_keyframes, 0);  // the window fills with keyframes; then the oldest goes
}

TEST(KeyframeClonePolicy, OldestGoesWhenAllAreKeyframes) {
  Harness h({}, 10);
  int removals = 0;
  for (int k = 0; k < 30; ++k) {
    const std::vector<CloneId> rm = h.addFrame(Eigen::Vector2d(0.03 * k, 0.0), 100);
    EXPECT_TRUE(h.keyframe_now);
    if (rm.empty()) continue;
    ++removals;
    ASSERT_EQ(rm.size(), 2u);
    EXPECT_EQ(rm[0], h.clones.front().id - 2);
    EXPECT_EQ(rm[1], h.clones.front().id - 1);
  }
  EXPECT_EQ(removals, 10);  // from frame 10 on, every other frame (window 11 → 9)
}

TEST(KeyframeClonePolicy, FactoryAndConfig) {
  auto p = makeClonePolicy(ClonePolicyKind::kKeyframe, {}, {}, kFocal_px);
  EXPECT_STREQ(p->name(), "keyframe");
  MsckfConfig cfg;
  cfg.keyframe.min_parallax_px = 0;
  EXPECT_FALSE(cfg.validate().isOk());
  cfg = MsckfConfig{};
  cfg.keyframe.clones_per_removal = cfg.max_clones;
  EXPECT_FALSE(cfg.validate().isOk());
  EXPECT_TRUE(MsckfConfig{}.validate().isOk());
}

TEST(KeyframeClonePolicy, EstimatorRunsWithItOnTheSyntheticWorld) {
  test::SimConfig sc;
  sc.duration_s = 15.0;
  sc.seed = 11;
  const test::SimData sim = test::simulate(sc);
  MsckfConfig cfg = test::configFor(sim);
  cfg.clone_policy = ClonePolicyKind::kKeyframe;
  const test::RunResult r = test::runOnSim(sim, cfg, test::smallInitialCovariance(), 0);
  MsckfConfig base = test::configFor(sim);
  const test::RunResult b = test::runOnSim(sim, base, test::smallInitialCovariance(), 0);
  std::cout << "ATE keyframe " << r.ate_rmse_m << " m, smsckf " << b.ate_rmse_m
            << " m; clones removed " << r.stats.clones_removed << "\n";
  EXPECT_EQ(r.failed_frames, 0);
  EXPECT_LE(r.stats.clones, cfg.max_clones);
  EXPECT_GT(r.stats.clones_removed, 0u);
  EXPECT_LT(r.ate_rmse_m, 0.05);
}

}  // namespace
}  // namespace dsvio::estimator
