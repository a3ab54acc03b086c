// Procedural surface textures for the rendered scene: a pure function of surface coordinates (u, v
// in metres), so every camera, every frame and every run sees the same pattern at the same place.
//
// The pattern has corners at several scales and never repeats (every cell is hashed): smooth value
// noise for low-frequency shading, painted over by sharp-edged random rectangles and discs of
// random grey on four nested, rotated grids. Anti-aliasing is analytic: the caller passes the pixel
// footprint on the surface and each shape's coverage of that square footprint is computed exactly
// (per axis); grids much finer than the footprint fade to their mean, as a real lens would blur
// them.
#pragma once

#include <cstdint>

namespace dsvio::sim {

// Mixes a 64-bit key into a well-distributed 64-bit hash (stateless, bit-exact on every platform).
std::uint64_t hashMix(std::uint64_t key);
// Hash of a seed with two signed cell indices and a level tag.
std::uint64_t hashCell(std::uint64_t seed, std::int64_t ix, std::int64_t iy, std::uint64_t tag);
// Uniform in [0, 1) from 24 bits of a hash starting at bit `shift`.
inline float hashUnit(std::uint64_t h, int shift) {
  return static_cast<float>((h >> shift) & 0xFFFFFFu) * (1.0f / 16777216.0f);
}

constexpr int kTextureShapeLevels = 4;

// The per-surface constants of a texture (derived from its seed once, not per pixel).
struct SurfaceTexture {
  std::uint64_t seed = 0;
  float cos_a[kTextureShapeLevels] = {};  // rotation of each shape grid
  float sin_a[kTextureShapeLevels] = {};
  float offset_u[kTextureShapeLevels] = {};  // shift of each shape grid [cells]
  float offset_v[kTextureShapeLevels] = {};
};
SurfaceTexture makeSurfaceTexture(std::uint64_t seed);

// Albedo in [0, 1] of the surface at (u, v) [m], box-filtered over a square of side footprint_m [m]
// centred there.
float textureAlbedo(const SurfaceTexture& texture, float u, float v, float footprint_m);

}  // namespace dsvio::sim
