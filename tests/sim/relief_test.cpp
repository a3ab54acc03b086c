// Relief (relief.hpp) against closed forms: the box-filtered slat coverage, and the recessed layer
// seen where the ray really meets it (the parallax that makes its occlusion corners slide).
#include "sim/relief.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace dsvio::sim {
namespace {

TEST(Relief, SlatCoverageIsTheBoxFilteredPattern) {
  const float period = 0.1f, fill = 0.7f;
  // A small footprint samples the indicator: slat on [0, 0.07) of every period.
  EXPECT_FLOAT_EQ(slatCoverage(0.03f, 1e-4f, period, fill), 1.0f);
  EXPECT_FLOAT_EQ(slatCoverage(0.085f, 1e-4f, period, fill), 0.0f);
  EXPECT_FLOAT_EQ(slatCoverage(-0.015f, 1e-4f, period, fill), 0.0f);    // -0.015 = 0.085 - 0.1
  EXPECT_NEAR(slatCoverage(12.33f, 1e-4f, period, fill), 1.0f, 1e-3f);  // far from the origin
  // A footprint of whole periods covers exactly the fill fraction, wherever it is.
  for (float x : {0.0f, 0.013f, 0.5f, -2.71f}) {
    EXPECT_NEAR(slatCoverage(x, 3.0f * period, period, fill), fill, 1e-5f) << x;
  }
  // Straddling an edge: [0.06, 0.08] is half on the slat.
  EXPECT_NEAR(slatCoverage(0.07f, 0.02f, period, fill), 0.5f, 1e-5f);
}

// The view factor of a gap's opening from the middle of its floor, against its 2D geometry: the
// opening of width g at height h spans the angles atan2(g/2, h) either side of the normal, and the
// cosine-weighted fraction of the half circle within them is the sine of that angle.
TEST(Relief, RecessLightIsTheViewFactorOfTheOpening) {
  Relief r;
  r.period_m = 0.1f;
  r.fill = 0.8f;  // gap 2 cm
  r.depth_m = 0.05f;
  const double half_angle = std::atan2(0.01, 0.05);
  EXPECT_NEAR(recessLight(r), std::sin(half_angle), 1e-6);
  r.holes = true;  // both axes open the same way
  EXPECT_NEAR(recessLight(r), std::sin(half_angle) * std::sin(half_angle), 1e-6);
  r.holes = false;
  // Deeper is darker, a wider gap lighter; a shallow wide gap is almost fully lit.
  Relief deeper = r, wider = r, open = r;
  deeper.depth_m = 0.1f;
  wider.fill = 0.5f;
  open.fill = 0.05f;
  open.depth_m = 0.001f;
  EXPECT_LT(recessLight(deeper), recessLight(r));
  EXPECT_GT(recessLight(wider), recessLight(r));
  EXPECT_GT(recessLight(open), 0.99f);
  r.depth_m = 0.0f;  // a flat surface is not shadowed
  EXPECT_EQ(recessLight(r), 1.0f);
}

// A packet of identical samples in a gap of a floor (normal z) at (u, v) = (x, y) = (0.085, 0.3).
struct GapSample {
  float u[kTexturePacket], v[kTexturePacket], w[kTexturePacket], d[3][kTexturePacket];
  GapSample(float dx, float dy, float dz) {
    for (int i = 0; i < kTexturePacket; ++i) {
      u[i] = 0.085f;
      v[i] = 0.3f;
      w[i] = 1e-4f;
      d[0][i] = dx;
      d[1][i] = dy;
      d[2][i] = dz;
    }
  }
  float shade(const Relief& r, float top) {
    float albedo[kTexturePacket];
    for (float& a : albedo) a = top;
    const float* const dd[3] = {d[0], d[1], d[2]};
    applyRelief(r, 2, u, v, dd, w, albedo, false);
    return albedo[0];
  }
};

Relief slats() {
  Relief r;
  r.depth_m = 0.05f;
  r.period_m = 0.1f;
  r.fill = 0.7f;
  r.deep_light = 0.4f;
  r.deep = makeSurfaceTexture(17);
  return r;
}

TEST(Relief, GapsShowTheRecessWhereTheRayMeetsIt) {
  const Relief r = slats();
  // Straight down: the recess right under the gap, in its shadow.
  GapSample down(0.0f, 0.0f, -1.0f);
  EXPECT_FLOAT_EQ(down.shade(r, 0.9f), r.deep_light * textureAlbedo(r.deep, 0.085f, 0.3f, 1e-4f));
  // 30° off the normal towards +x and a little +y: the ray meets the plane z = -depth at
  // x + depth · dx/|dz|, y + depth · dy/|dz| (the parallax of the recess against the gap's edges).
  const float dx = 0.5f, dy = 0.1f, dz = -std::sqrt(1.0f - dx * dx - dy * dy);
  GapSample oblique(dx, dy, dz);
  const float x = 0.085f + r.depth_m * dx / -dz, y = 0.3f + r.depth_m * dy / -dz;
  EXPECT_NEAR(oblique.shade(r, 0.9f), r.deep_light * textureAlbedo(r.deep, x, y, 1e-4f), 1e-6f);
  EXPECT_NE(oblique.shade(r, 0.9f), down.shade(r, 0.9f));
}

TEST(Relief, SlatsAndFlatRegionsKeepTheTopLayer) {
  Relief r = slats();
  GapSample on_slat(0.0f, 0.0f, -1.0f);
  for (float& u : on_slat.u) u = 0.03f;
  EXPECT_FLOAT_EQ(on_slat.shade(r, 0.9f), 0.9f);
  r.region_m = 1.0f;
  r.region_prob = 0.0f;  // no region has relief: a flat surface
  GapSample gap(0.0f, 0.0f, -1.0f);
  EXPECT_FLOAT_EQ(gap.shade(r, 0.9f), 0.9f);
  r.region_prob = 1.0f;
  EXPECT_LT(gap.shade(r, 0.9f), 0.9f * r.deep_light + 1e-6f);
}

}  // namespace
}  // namespace dsvio::sim
