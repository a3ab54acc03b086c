// Track scoring against closed forms: exact synthetic tracks score zero, pixel noise scores at its
// level, a planted drift shows up (also in the long tracks' length bucket), epipolar errors are
// measured per match.
#include <gtest/gtest.h>

#include <random>

#include "common/numeric_jacobian.hpp"
#include "core/rotation.hpp"
#include "frontend/track_scoring.hpp"
#include "frontend/track_statistics.hpp"
#include "synthetic_views.hpp"

namespace dsvio::frontend {
namespace {

struct SyntheticRun {
  StereoRigCalibration rig;
  std::vector<FeatureMeasurements> measurements;
  std::vector<std::optional<Pose>> poses;
};

// 40 points seen from 8 poses moving sideways; optional noise [px] on every observation.
SyntheticRun makeRun(double noise_px, std::uint64_t seed = 1) {
  SyntheticRun run;
  run.rig = test::syntheticRig(true);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.5, 1.5), d(3.0, 8.0);
  std::normal_distribution<double> n(0.0, noise_px / 458.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 40; ++i) points.emplace_back(d(rng), u(rng), u(rng));  // ahead along +x
  for (int k = 0; k < 8; ++k) {
    Pose pose;
    pose.p_IinG = Eigen::Vector3d(0.0, 0.05 * k, 0.01 * k);
    pose.q_ItoG = Eigen::Quaterniond(expSO3(Eigen::Vector3d(0.0, 0.0, 0.02 * k)));
    run.poses.push_back(pose);
    FeatureMeasurements m;
    m.t_ns = k * test::kFramePeriodNs;
    const auto T0 = test::cameraToWorld(pose, run.rig.T_C0toI).inverse();
    const auto T1 = test::cameraToWorld(pose, run.rig.T_C1toI).inverse();
    for (size_t i = 0; i < points.size(); ++i) {
      FeatureObservation f;
      f.id = i;
      f.ray0 = ((T0 * points[i]).hnormalized() + Eigen::Vector2d(n(rng), n(rng))).homogeneous();
      f.ray1 = ((T1 * points[i]).hnormalized() + Eigen::Vector2d(n(rng), n(rng))).homogeneous();
      m.features.push_back(f);
    }
    run.measurements.push_back(m);
  }
  return run;
}

TEST(TrackScoring, ObservationResidualJacobian) {
  CameraObservation o;
  o.R_GtoC = expSO3(Eigen::Vector3d(0.1, -0.3, 0.2));
  o.p_CinG = Eigen::Vector3d(0.3, 0.1, -0.2);
  o.xy = Eigen::Vector2d(0.05, 0.1);
  const Eigen::Vector3d X = o.p_CinG + o.R_GtoC.transpose() * Eigen::Vector3d(0.4, -0.2, 3.0);
  Eigen::Matrix<double, 2, 3> J;
  ASSERT_TRUE(observationResidual(X, o, &J));
  const std::function<Eigen::Vector2d(const Eigen::Vector3d&)> f = [&](const Eigen::Vector3d& x) {
    return *observationResidual(x, o);
  };
  const Eigen::Matrix<double, 2, 3> J_num = test::numericJacobian<2, 3>(f, X);
  EXPECT_MATRIX_NEAR(J, J_num, 1e-8);
}

TEST(TrackScoring, ExactTracksScoreZero) {
  const auto run = makeRun(0.0);
  const TrackScore s = scoreTracks(run.measurements, run.poses, run.rig);
  EXPECT_EQ(s.tracks_total, 40u);
  EXPECT_EQ(s.tracks_scored, 40u);
  EXPECT_EQ(s.reprojection_px.size(), 40u * 8u * 2u);
  EXPECT_LT(s.reprojection_median_px, 1e-6);
  EXPECT_LT(s.epipolar_median_px, 1e-6);
  EXPECT_DOUBLE_EQ(s.epipolar_within_1px_pct, 100.0);
}

TEST(TrackScoring, NoiseScoresAtItsLevel) {
  // Isotropic Gaussian noise σ per axis: the residual after fitting 3 of 32 dof has a norm with a
  // median of about σ·sqrt(2 ln 2)·sqrt(29/32) ≈ 1.12 σ.
  const double sigma = 0.5;
  const auto run = makeRun(sigma);
  const TrackScore s = scoreTracks(run.measurements, run.poses, run.rig);
  EXPECT_NEAR(s.reprojection_median_px, 1.12 * sigma, 0.15 * sigma);
  EXPECT_GT(s.epipolar_median_px, 0.2 * sigma);
  EXPECT_LT(s.epipolar_median_px, 1.5 * sigma);
}

TEST(TrackScoring, DriftAndMissingPosesAndShortTracks) {
  auto run = makeRun(0.0);
  // Track 3 drifts by 1 px per frame in the left image, across the (roughly horizontal) epipolar
  // lines.
  for (size_t k = 0; k < run.measurements.size(); ++k) {
    run.measurements[k].features[3].ray0.y() += static_cast<double>(k) / 458.0;
  }
  // Track 5 only appears in frame 0: a single stereo pair is not scored.
  for (size_t k = 1; k < run.measurements.size(); ++k) {
    auto& f = run.measurements[k].features;
    f.erase(f.begin() + 5);
  }
  run.poses[7].reset();  // no ground truth for the last frame
  const TrackScore s = scoreTracks(run.measurements, run.poses, run.rig);
  EXPECT_EQ(s.tracks_scored, 39u);
  EXPECT_EQ(s.reprojection_px.size(), 39u * 7u * 2u);
  double max_err = 0.0;
  for (double e : s.reprojection_px) max_err = std::max(max_err, e);
  EXPECT_GT(max_err, 1.0);                    // the drifting track
  EXPECT_LT(s.reprojection_median_px, 1e-6);  // everything else
  EXPECT_LT(s.epipolar_within_1px_pct, 100.0);
}

TEST(TrackScoring, DriftShowsInTheLongTracksBucket) {
  auto run = makeRun(0.0);
  // Tracks 0-19 end after 3 frames; tracks 20-39 run all 8 frames and drift 0.3 px per frame.
  for (size_t k = 0; k < run.measurements.size(); ++k) {
    auto& f = run.measurements[k].features;
    for (auto& o : f) {
      if (o.id >= 20) o.ray0.y() += 0.3 * static_cast<double>(k) / 458.0;
    }
    if (k >= 3) f.erase(f.begin(), f.begin() + 20);
  }
  const TrackScore s = scoreTracks(run.measurements, run.poses, run.rig);
  ASSERT_EQ(s.by_length.size(), 5u);
  EXPECT_EQ(s.by_length[0].min_frames, 2);
  EXPECT_EQ(s.by_length[0].max_frames, 5);
  EXPECT_EQ(s.by_length[0].tracks, 20u);
  EXPECT_EQ(s.by_length[1].tracks, 20u);
  for (size_t b = 2; b < s.by_length.size(); ++b) EXPECT_EQ(s.by_length[b].tracks, 0u);
  EXPECT_EQ(s.by_length[4].max_frames, 0);  // open-ended
  EXPECT_LT(s.by_length[0].reprojection_median_px, 1e-6);
  // The fit spreads the 2.1 px of drift over the 8 frames: a fraction of a pixel remains.
  EXPECT_GT(s.by_length[1].reprojection_median_px, 0.1);
}

TEST(TrackScoring, InterpolatesGroundTruth) {
  std::vector<GroundTruthState> gt(2);
  gt[0].t_ns = 0;
  gt[1].t_ns = 10'000'000;
  gt[1].pose.p_IinG = Eigen::Vector3d(1.0, 2.0, 3.0);
  gt[1].pose.q_ItoG = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
  const auto p = interpolateGroundTruth(gt, 2'500'000);
  ASSERT_TRUE(p);
  EXPECT_LT((p->p_IinG - Eigen::Vector3d(0.25, 0.5, 0.75)).norm(), 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(p->q_ItoG).angle(), 0.05, 1e-12);
  EXPECT_FALSE(interpolateGroundTruth(gt, -1));
  EXPECT_FALSE(interpolateGroundTruth(gt, 10'000'001));
  EXPECT_FALSE(interpolateGroundTruth(gt, 5'000'000, 1'000'000));  // gap too long
}

TEST(TrackStatistics, CountsFeaturesLengthsRatesAndTimes) {
  TrackStatisticsAccumulator acc;
  FrameStats st;
  st.stereo_attempted = 10;
  st.stereo_matched = 8;
  st.fb_rejected = 2;
  st.ransac_rejected = 1;
  st.renewed = 3;
  // Frame 0: ids 0,1,2; frame 1: ids 0,1; frame 2: id 0 and 3.
  const std::vector<std::vector<std::uint64_t>> ids = {{0, 1, 2}, {0, 1}, {0, 3}};
  const double times[] = {1.0, 2.0, 4.0};
  for (size_t k = 0; k < ids.size(); ++k) {
    FeatureMeasurements m;
    for (auto id : ids[k])
      m.features.push_back({id, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()});
    acc.add(m, st, times[k]);
  }
  const TrackStatistics s = acc.summary();
  EXPECT_EQ(s.frames, 3u);
  EXPECT_EQ(s.features_min, 2);
  EXPECT_DOUBLE_EQ(s.features_median, 2.0);
  EXPECT_EQ(s.tracks, 4u);  // lengths 3, 2, 1, 1
  EXPECT_DOUBLE_EQ(s.track_length_median, 1.5);
  EXPECT_DOUBLE_EQ(s.track_length_mean, 7.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.stereo_match_rate, 0.8);
  EXPECT_DOUBLE_EQ(s.time_mean_ms, 7.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.time_max_ms, 4.0);
  EXPECT_DOUBLE_EQ(s.lost_fb, 2.0);  // per frame
  EXPECT_DOUBLE_EQ(s.lost_ransac, 1.0);
  EXPECT_DOUBLE_EQ(s.renewed, 3.0);
  EXPECT_DOUBLE_EQ(s.lost_klt, 0.0);
}

}  // namespace
}  // namespace dsvio::frontend
