// Procedural texture: a pure function of surface coordinates whose analytic box filter agrees with
// the average of dense point samples over the footprint.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "sim/texture.hpp"

namespace dsvio::sim {
namespace {

TEST(Texture, IsAPureFunctionOfSeedAndCoordinates) {
  const SurfaceTexture a = makeSurfaceTexture(42), b = makeSurfaceTexture(42);
  const SurfaceTexture c = makeSurfaceTexture(43);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const float u = -7.0f + 0.0137f * i, v = 3.0f - 0.0091f * i;
    const float va = textureAlbedo(a, u, v, 0.004f);
    EXPECT_EQ(va, textureAlbedo(b, u, v, 0.004f));
    EXPECT_GE(va, 0.0f);
    EXPECT_LE(va, 1.0f);
    if (std::abs(va - textureAlbedo(c, u, v, 0.004f)) > 0.05f) ++differ;
  }
  EXPECT_GT(differ, 500) << "different seeds must give different textures";
}

TEST(Texture, AnalyticBoxFilterMatchesDenseSupersampling) {
  // Footprint small enough that every grid is fully sharp (cell >= 6 footprints) and under the
  // rectangles' margin, so the filtered value must equal the mean of point samples over the
  // footprint square, up to where edges of two grids cross inside one footprint (coverage of a
  // painted stack is filtered per grid, a product approximation).
  const SurfaceTexture tex = makeSurfaceTexture(7);
  const float w = 0.004f;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> pos(-5.0f, 5.0f);
  double sum_err = 0.0, max_err = 0.0;
  const int kLocations = 400, kGrid = 48;
  for (int k = 0; k < kLocations; ++k) {
    const float u0 = pos(rng), v0 = pos(rng);
    double mean = 0.0;
    for (int i = 0; i < kGrid; ++i) {
      for (int j = 0; j < kGrid; ++j) {
        const float u = u0 + w * ((i + 0.5f) / kGrid - 0.5f);
        const float v = v0 + w * ((j + 0.5f) / kGrid - 0.5f);
        mean += textureAlbedo(tex, u, v, 1e-6f);
      }
    }
    mean /= kGrid * kGrid;
    const double err = std::abs(mean - textureAlbedo(tex, u0, v0, w));
    sum_err += err;
    max_err = std::max(max_err, err);
  }
  std::printf("box filter error mean %.5f max %.5f\n", sum_err / kLocations, max_err);
  EXPECT_LT(sum_err / kLocations, 0.005);
  EXPECT_LT(max_err, 0.05);
}

TEST(Texture, HasHighContrastAtEveryScale) {
  // Sample a 4 m line finely: the albedo must span most of [0, 1] and jump often (sharp edges).
  const SurfaceTexture tex = makeSurfaceTexture(3);
  float lo = 1.0f, hi = 0.0f;
  int jumps = 0;
  float prev = textureAlbedo(tex, 0.0f, 0.3f, 1e-4f);
  for (int i = 1; i < 40000; ++i) {
    const float val = textureAlbedo(tex, 1e-4f * i, 0.3f, 1e-4f);
    lo = std::min(lo, val);
    hi = std::max(hi, val);
    if (std::abs(val - prev) > 0.1f) ++jumps;
    prev = val;
  }
  EXPECT_LT(lo, 0.15f);
  EXPECT_GT(hi, 0.85f);
  EXPECT_GT(jumps, 40) << "expected many sharp edges along 4 m";
}

}  // namespace
}  // namespace dsvio::sim
