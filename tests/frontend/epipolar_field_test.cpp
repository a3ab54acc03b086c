// The epipolar split against fields and noise of known size: a planted smooth field is recovered
// at its RMS, Gaussian noise at its median |n| = 0.6745 σ, gross mismatches do not bend the field,
// pure noise leaves almost no field, and too few samples are not fitted.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "frontend/epipolar_field.hpp"
#include "frontend/stereo_geometry.hpp"
#include "synthetic_views.hpp"

namespace dsvio::frontend {
namespace {

// A calibration-like field [px]: a constant shift, a tilt and some distortion-like cubic terms.
double plantedField(const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y();
  return 0.12 + 0.2 * x - 0.3 * x * y + 0.25 * y * y * y;
}

struct Planted {
  std::vector<EpipolarSample> samples;
  double field_rms_px = 0.0;
};

// n samples over the normalized image, noise σ [px], a fraction of outliers uniform in 1.5-3 px
// (one-sided, so that a plain least-squares fit would be shifted by them).
Planted makeSamples(int n, double sigma_px, double outlier_fraction, bool with_field,
                    std::uint64_t seed = 7) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(-0.7, 0.7), unit(0.0, 1.0), gross(1.5, 3.0);
  std::normal_distribution<double> noise(0.0, sigma_px);
  Planted p;
  double sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d xy(pos(rng), pos(rng));
    const double f = with_field ? plantedField(xy) : 0.0;
    sum_sq += f * f;
    const double e = unit(rng) < outlier_fraction ? gross(rng) : noise(rng);
    p.samples.push_back({xy, f + e});
  }
  p.field_rms_px = std::sqrt(sum_sq / n);
  return p;
}

TEST(EpipolarField, RecoversAPlantedFieldAndTheNoiseLevel) {
  const double sigma = 0.25;
  const Planted p = makeSamples(5000, sigma, 0.0, true);
  const EpipolarField f = fitEpipolarField(p.samples);
  ASSERT_TRUE(f.fitted);
  EXPECT_EQ(f.samples, 5000u);
  EXPECT_NEAR(f.field_rms_px, p.field_rms_px, 0.03 * p.field_rms_px);
  EXPECT_NEAR(f.per_match_median_px, 0.6745 * sigma, 0.05 * 0.6745 * sigma);
}

TEST(EpipolarField, GrossMismatchesDoNotBendTheField) {
  const double sigma = 0.25;
  const Planted p = makeSamples(5000, sigma, 0.05, true);
  const EpipolarField f = fitEpipolarField(p.samples);
  ASSERT_TRUE(f.fitted);
  EXPECT_NEAR(f.field_rms_px, p.field_rms_px, 0.03 * p.field_rms_px);
  // 5 % of the samples are outliers, so the median |residual| sits a little above 0.6745 σ.
  EXPECT_GT(f.per_match_median_px, 0.6745 * sigma);
  EXPECT_LT(f.per_match_median_px, 1.15 * 0.6745 * sigma);
}

TEST(EpipolarField, PureNoiseLeavesAlmostNoField) {
  const Planted p = makeSamples(5000, 0.3, 0.0, false);
  const EpipolarField f = fitEpipolarField(p.samples);
  ASSERT_TRUE(f.fitted);
  // Ten coefficients estimated from 5000 samples: about σ √(10 / 5000) = 0.013 px.
  EXPECT_LT(f.field_rms_px, 0.03);
  EXPECT_NEAR(f.per_match_median_px, 0.6745 * 0.3, 0.05 * 0.6745 * 0.3);
}

TEST(EpipolarField, TooFewOrNonFiniteSamplesAreNotFitted) {
  EXPECT_FALSE(fitEpipolarField(makeSamples(99, 0.2, 0.0, true).samples).fitted);
  Planted p = makeSamples(500, 0.2, 0.0, true);
  p.samples[3].signed_px = std::nan("");
  const EpipolarField f = fitEpipolarField(p.samples);
  EXPECT_FALSE(f.fitted);
  EXPECT_EQ(f.field_rms_px, 0.0);
}

TEST(EpipolarField, SignedErrorIsTheDistanceAlongTheLineNormal) {
  const StereoRigCalibration rig = test::syntheticRig(true);
  const StereoGeometry stereo(rig);
  const Eigen::Vector3d xy0(0.1, -0.2, 1.0);
  const Eigen::Vector3d xy1 = stereo.rightPoint(xy0, 4.0).hnormalized().homogeneous();
  EXPECT_NEAR(stereo.signedEpipolarErrorPx(xy0, xy1), 0.0, 1e-9);
  const Eigen::Vector3d line = stereo.essential() * xy0;
  const Eigen::Vector3d normal(line.head<2>().normalized().x(), line.head<2>().normalized().y(), 0);
  const double f1 = 0.5 * (rig.cam1.fx + rig.cam1.fy);
  const Eigen::Vector3d moved = xy1 + (0.7 / f1) * normal;  // 0.7 px along the normal
  EXPECT_NEAR(stereo.signedEpipolarErrorPx(xy0, moved), 0.7, 1e-9);
  EXPECT_NEAR(stereo.signedEpipolarErrorPx(xy0, xy1 - (0.7 / f1) * normal), -0.7, 1e-9);
  EXPECT_NEAR(stereo.epipolarErrorPx(xy0, moved), 0.7, 1e-9);
}

}  // namespace
}  // namespace dsvio::frontend
