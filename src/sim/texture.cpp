#include "sim/texture.hpp"

#include <algorithm>
#include <cmath>

namespace dsvio::sim {
namespace {

// Smooth value-noise octaves (low-frequency shading) and painted shape grids (the corners).
constexpr float kNoiseCell_m[2] = {1.6f, 0.55f};
constexpr float kNoiseAmp[2] = {0.20f, 0.12f};
constexpr int kShapeLevels = kTextureShapeLevels;
constexpr float kShapeCell_m[kShapeLevels] = {1.1f, 0.37f, 0.125f, 0.042f};
// A shape stays this far (cell units) inside its cell, so a footprint smaller than the margin never
// needs the neighbour cells.
constexpr float kMargin = 0.08f;
constexpr float kRectProb = 0.55f;
constexpr float kDiscProb = 0.20f;
// Mean painted area fraction of one cell (rectangle and disc size distributions below), used to
// fade a grid that is too fine for the footprint to its expected value instead of dropping it.
constexpr float kMeanCover = kRectProb * 0.221f + kDiscProb * 0.233f;
constexpr float kGreyMin = 0.03f, kGreyMax = 0.97f;

inline float clamp01(float x) { return std::min(1.0f, std::max(0.0f, x)); }

// Fraction of the interval [x - w/2, x + w/2] inside [a, b] (1D box filter of an edge pair).
inline float overlap(float x, float a, float b, float w) {
  const float lo = std::max(x - 0.5f * w, a);
  const float hi = std::min(x + 0.5f * w, b);
  return std::max(0.0f, hi - lo) / w;
}

// Grid fade: 0 when the cell is under 3 footprints wide, 1 from 6 footprints on.
inline float gridFade(float cell_m, float footprint_m) {
  return clamp01((cell_m / footprint_m - 3.0f) * (1.0f / 3.0f));
}

float valueNoise(std::uint64_t seed, float u, float v, float cell_m, std::uint64_t tag) {
  const float gx = u / cell_m, gy = v / cell_m;
  const float fx0 = std::floor(gx), fy0 = std::floor(gy);
  const auto ix = static_cast<std::int64_t>(fx0), iy = static_cast<std::int64_t>(fy0);
  float fx = gx - fx0, fy = gy - fy0;
  fx = fx * fx * (3.0f - 2.0f * fx);  // smoothstep: C¹ across cells
  fy = fy * fy * (3.0f - 2.0f * fy);
  const float c00 = hashUnit(hashCell(seed, ix, iy, tag), 8);
  const float c10 = hashUnit(hashCell(seed, ix + 1, iy, tag), 8);
  const float c01 = hashUnit(hashCell(seed, ix, iy + 1, tag), 8);
  const float c11 = hashUnit(hashCell(seed, ix + 1, iy + 1, tag), 8);
  const float a = c00 + fx * (c10 - c00);
  const float b = c01 + fx * (c11 - c01);
  return 2.0f * (a + fy * (b - a)) - 1.0f;  // [-1, 1]
}

// Coverage in [0, 1] of the footprint (side w in cell units) at cell-local (lx, ly) by the shape of
// the cell with hash h, and the shape's grey. Coverage 0 when the cell is empty.
float shapeCoverage(std::uint64_t h, float lx, float ly, float w, float* grey) {
  const float kind = hashUnit(h, 0);
  const std::uint64_t h2 = hashMix(h ^ 0x9E3779B97F4A7C15ull);
  *grey = kGreyMin + (kGreyMax - kGreyMin) * hashUnit(h, 24);
  if (kind < kRectProb) {
    const float span = 0.45f - kMargin;
    const float x0 = kMargin + span * hashUnit(h2, 0);
    const float x1 = 0.55f + span * hashUnit(h2, 24);
    const float y0 = kMargin + span * hashUnit(h2, 40);
    const float y1 = 0.55f + span * hashUnit(h, 40);
    return overlap(lx, x0, x1, w) * overlap(ly, y0, y1, w);
  }
  if (kind < kRectProb + kDiscProb) {
    const float r = 0.12f + 0.28f * hashUnit(h2, 0);
    const float slack = 0.5f - kMargin - r;  // keeps the disc inside the margin
    const float cx = 0.5f + slack * (2.0f * hashUnit(h2, 24) - 1.0f);
    const float cy = 0.5f + slack * (2.0f * hashUnit(h2, 40) - 1.0f);
    const float d = std::sqrt((lx - cx) * (lx - cx) + (ly - cy) * (ly - cy));
    return clamp01((r - d) / w + 0.5f);  // linear ramp across the edge: box filter to first order
  }
  return 0.0f;
}

}  // namespace

std::uint64_t hashMix(std::uint64_t key) {
  // splitmix64 finalizer
  key ^= key >> 30;
  key *= 0xBF58476D1CE4E5B9ull;
  key ^= key >> 27;
  key *= 0x94D049BB133111EBull;
  key ^= key >> 31;
  return key;
}

std::uint64_t hashCell(std::uint64_t seed, std::int64_t ix, std::int64_t iy, std::uint64_t tag) {
  std::uint64_t k = seed ^ (tag * 0xD6E8FEB86659FD93ull);
  k = hashMix(k + static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ull);
  return hashMix(k + static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4Full);
}

SurfaceTexture makeSurfaceTexture(std::uint64_t seed) {
  SurfaceTexture t;
  t.seed = seed;
  for (int level = 0; level < kShapeLevels; ++level) {
    // Each grid is rotated and shifted by its own hashed amount so that edges of different levels
    // do not line up.
    const std::uint64_t h = hashCell(seed, level, 0, 7);
    const double angle = 6.283185307179586 * hashUnit(h, 0);
    t.cos_a[level] = static_cast<float>(std::cos(angle));
    t.sin_a[level] = static_cast<float>(std::sin(angle));
    t.offset_u[level] = 64.0f * hashUnit(h, 24);
    t.offset_v[level] = 64.0f * hashUnit(h, 40);
  }
  return t;
}

float textureAlbedo(const SurfaceTexture& tex, float u, float v, float footprint_m) {
  const std::uint64_t surface_seed = tex.seed;
  const float w_m = std::max(footprint_m, 1e-5f);
  float value = 0.5f;
  for (int k = 0; k < 2; ++k) {
    const float fade = gridFade(kNoiseCell_m[k], w_m);
    if (fade > 0.0f) {
      value += fade * kNoiseAmp[k] * valueNoise(surface_seed, u, v, kNoiseCell_m[k], 100 + k);
    }
  }
  for (int level = 0; level < kShapeLevels; ++level) {
    const float cell = kShapeCell_m[level];
    const float mean = value + kMeanCover * (0.5f - value);
    const float fade = gridFade(cell, w_m);
    if (fade <= 0.0f) {
      value = mean;
      continue;
    }
    const float ca = tex.cos_a[level], sa = tex.sin_a[level];
    const float gx = (ca * u - sa * v) / cell + tex.offset_u[level];
    const float gy = (sa * u + ca * v) / cell + tex.offset_v[level];
    const float fx0 = std::floor(gx), fy0 = std::floor(gy);
    const std::uint64_t h = hashCell(surface_seed, static_cast<std::int64_t>(fx0),
                                     static_cast<std::int64_t>(fy0), 11 + level);
    float grey = 0.5f;
    const float cover = shapeCoverage(h, gx - fx0, gy - fy0, w_m / cell, &grey);
    const float sharp = value + cover * (grey - value);
    value = mean + fade * (sharp - mean);
  }
  return clamp01(value);
}

}  // namespace dsvio::sim
