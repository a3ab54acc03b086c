// Procedural surface textures for the rendered scene: a pure function of surface coordinates (u, v
// in metres), so every camera, every frame and every run sees the same pattern at the same place.
//
// The pattern has corners at several scales and never repeats (every cell is hashed): sharp-edged
// random rectangles of random grey painted coarse to fine on four nested grids (1 m, 33 cm, 11 cm,
// 3.7 cm cells), each rotated and shifted by its own hashed amount so no edges line up.
// Anti-aliasing is analytic: the caller passes the pixel footprint on the surface and each
// rectangle's coverage of that square footprint is computed exactly (per axis); grids much finer
// than the footprint fade to their mean, as a real lens would blur them.
#pragma once

#include <cstdint>

namespace dsvio::sim {

// Mixes a 64-bit key into a well-distributed 64-bit hash (stateless, bit-exact on every platform).
std::uint64_t hashMix(std::uint64_t key);
// Hash of a seed with two signed cell indices and a level tag.
std::uint64_t hashCell(std::uint64_t seed, std::int64_t ix, std::int64_t iy, std::uint64_t tag);
// Uniform in [0, 1) from 24 bits of a hash starting at bit `shift`.
inline float hashUnit(std::uint64_t h, int shift) {
  return static_cast<float>(static_cast<std::int32_t>((h >> shift) & 0xFFFFFFu)) *
         (1.0f / 16777216.0f);
}

constexpr int kTextureGrids = 4;

// The per-surface constants of a texture (derived from its seed once, not per pixel): for each
// grid, surface (u, v) [m] -> grid coordinates [cells] = rotation / cell size, plus a shift.
struct SurfaceTexture {
  std::uint64_t seed = 0;
  alignas(16) float gx_u[kTextureGrids] = {};
  alignas(16) float gx_v[kTextureGrids] = {};
  alignas(16) float gx_0[kTextureGrids] = {};
  alignas(16) float gy_u[kTextureGrids] = {};
  alignas(16) float gy_v[kTextureGrids] = {};
  alignas(16) float gy_0[kTextureGrids] = {};
};
SurfaceTexture makeSurfaceTexture(std::uint64_t seed);

// Evaluates textures, the four grids side by side in one 4-wide vector, remembering the last
// decoded cell of every grid: neighbouring pixels mostly fall into the same cells, so most hashing
// is skipped. The cache only holds what the hash would recompute, so results equal
// textureAlbedo's whatever the order of calls.
class TextureSampler {
 public:
  // Albedo in [0, 1] of the surface at (u, v) [m], box-filtered over a square of side footprint_m
  // [m] centred there.
  float albedo(const SurfaceTexture& texture, float u, float v, float footprint_m);

 private:
  void decode(const SurfaceTexture& texture, int grid, std::int32_t ix, std::int32_t iy);

  std::uint64_t seed_ = 0;
  alignas(16) std::int32_t valid_[kTextureGrids] = {};  // -1 when the lane holds a decoded cell
  alignas(16) std::int32_t ix_[kTextureGrids] = {};
  alignas(16) std::int32_t iy_[kTextureGrids] = {};
  alignas(16) float present_[kTextureGrids] = {};  // 1 when the cell has a rectangle
  alignas(16) float grey_[kTextureGrids] = {};
  alignas(16) float x0_[kTextureGrids] = {};
  alignas(16) float x1_[kTextureGrids] = {};
  alignas(16) float y0_[kTextureGrids] = {};
  alignas(16) float y1_[kTextureGrids] = {};
};

// The same as a fresh TextureSampler's albedo().
float textureAlbedo(const SurfaceTexture& texture, float u, float v, float footprint_m);

}  // namespace dsvio::sim
