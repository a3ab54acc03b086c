// VisualStillness on synthetic feature tracks: jitter at rest passes, slow steady motion is vetoed,
// frames without enough features cannot veto, and the veto can be switched off.
#include "pipeline/visual_stillness.hpp"

#include <gtest/gtest.h>

#include <random>

namespace dsvio::pipeline {
namespace {

constexpr double kFocal = 458.0;
constexpr TimeNs kFrameDt_ns = 50'000'000;

// n features on a grid, all shifted by `drift_px` per frame plus uniform jitter of ±jitter_px.
void feed(VisualStillness* v, int frames, int n, double drift_px, double jitter_px,
          std::uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter_px, jitter_px);
  for (int k = 0; k < frames; ++k) {
    FeatureMeasurements f;
    f.t_ns = k * kFrameDt_ns;
    for (int i = 0; i < n; ++i) {
      FeatureObservation o;
      o.id = static_cast<std::uint64_t>(i);
      const Eigen::Vector2d px(10.0 * (i % 10) + k * drift_px + u(rng), 10.0 * (i / 10) + u(rng));
      o.ray0 = Eigen::Vector2d(px / kFocal).homogeneous();
      o.ray1 = o.ray0;
      f.features.push_back(o);
    }
    v->addFrame(f);
  }
}

TEST(VisualStillness, JitterAtRestPassesSteadyMotionIsVetoed) {
  const VisualStillnessConfig cfg;  // 1.5 px over 5 frames
  VisualStillness rest(cfg, kFocal);
  feed(&rest, 25, 50, 0.0, 0.4);  // |jitter difference| <= 0.8 * sqrt(2) px
  const StillnessVerdict r = rest.judge(0, 25 * kFrameDt_ns);
  EXPECT_TRUE(r.still) << r.message();
  EXPECT_EQ(r.frames_judged, 20);  // pairs (k-5, k) for k = 5..24
  EXPECT_LT(r.max_median_px, 1.2);

  VisualStillness moving(cfg, kFocal);
  feed(&moving, 25, 50, 0.4, 0.0);  // 0.4 px per frame: 2 px over the span
  const StillnessVerdict m = moving.judge(0, 25 * kFrameDt_ns);
  EXPECT_FALSE(m.still);
  EXPECT_NEAR(m.max_median_px, 2.0, 1e-9);
  // Only the window asked about counts: pairs ending before 10 frames are not in [10, 24].
  EXPECT_EQ(moving.judge(10 * kFrameDt_ns, 24 * kFrameDt_ns).frames_judged, 15);
}

TEST(VisualStillness, TooFewFeaturesCannotVetoAndZeroThresholdDisables) {
  VisualStillnessConfig cfg;
  VisualStillness few(cfg, kFocal);
  feed(&few, 25, cfg.min_features - 1, 5.0, 0.0);
  EXPECT_TRUE(few.judge(0, 25 * kFrameDt_ns).still);
  EXPECT_EQ(few.judge(0, 25 * kFrameDt_ns).frames_judged, 0);
  cfg.max_image_motion_px = 0.0;
  VisualStillness off(cfg, kFocal);
  feed(&off, 25, 50, 5.0, 0.0);
  EXPECT_TRUE(off.judge(0, 25 * kFrameDt_ns).still);
  off.clear();
  EXPECT_EQ(off.judge(0, 25 * kFrameDt_ns).frames_judged, 0);
}

}  // namespace
}  // namespace dsvio::pipeline
