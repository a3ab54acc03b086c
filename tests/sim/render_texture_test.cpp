// Procedural texture: a pure function of surface coordinates whose analytic box filter agrees with
// the average of dense point samples over the footprint.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <vector>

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
  std::vector<double> filter_err, point_err;
  const int kLocations = 1000, kGrid = 32;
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
    filter_err.push_back(std::abs(mean - textureAlbedo(tex, u0, v0, w)));
    point_err.push_back(std::abs(mean - textureAlbedo(tex, u0, v0, 1e-6f)));  // aliased sample
  }
  const double filter_mean =
      std::accumulate(filter_err.begin(), filter_err.end(), 0.0) / kLocations;
  const double point_mean = std::accumulate(point_err.begin(), point_err.end(), 0.0) / kLocations;
  std::sort(filter_err.begin(), filter_err.end());
  const double filter_p99 = filter_err[static_cast<size_t>(0.99 * kLocations)];
  std::printf("box filter error mean %.5f p99 %.5f max %.5f; point sampling mean %.5f\n",
              filter_mean, filter_p99, filter_err.back(), point_mean);
  EXPECT_LT(filter_mean, 0.005);
  EXPECT_LT(filter_p99, 0.05);
  EXPECT_LT(filter_mean, 0.2 * point_mean) << "the filter must remove most of the aliasing";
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
