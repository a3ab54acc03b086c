// Procedural surface textures for the rendered scene: a pure function of surface coordinates (u, v
// in metres), so every camera, every frame and every run sees the same pattern at the same place.
//
// The pattern has corners at several scales and never repeats (every cell is hashed): sharp-edged
// random rectangles of random grey painted coarse to fine on four nested grids (1 m, 33 cm, 11 cm,
// 3.7 cm cells), each rotated and shifted by its own hashed amount so no edges line up.
// Anti-aliasing is analytic: the caller passes the pixel footprint on the surface and each
// rectangle's coverage of that square footprint is computed exactly (per axis); grids much finer
// than the footprint fade to their mean, as a real lens would blur them.
//
// Samples are evaluated in packets of kTexturePacket (the renderer's pixel packets), with 32-bit
// integer hashes so that the whole computation runs in SIMD lanes.
#pragma once

#include <cstdint>

namespace dsvio::sim {

constexpr int kTextureGrids = 4;
constexpr int kTexturePacket = 8;

// Mixes a 64-bit key into a well-distributed 64-bit hash (stateless, bit-exact on every platform).
std::uint64_t hashMix(std::uint64_t key);
// Hash of a seed with two signed indices and a tag (seeding surfaces and grids, not per pixel).
std::uint64_t hashCell(std::uint64_t seed, std::int64_t ix, std::int64_t iy, std::uint64_t tag);
// Uniform in [0, 1) from 24 bits of a hash starting at bit `shift`.
inline float hashUnit(std::uint64_t h, int shift) {
  return static_cast<float>(static_cast<std::int32_t>((h >> shift) & 0xFFFFFFu)) *
         (1.0f / 16777216.0f);
}

// The per-surface constants of a texture (derived from its seed once, not per pixel): for each
// grid, surface (u, v) [m] -> grid coordinates [cells] = rotation / cell size plus a shift, and
// the grid's hash key.
struct SurfaceTexture {
  float base_grey = 0.5f;  // under all rectangles: surfaces differ in overall brightness
  // Realistic look (texture_look.hpp); the defaults are the clean look, where every cell is busy.
  // A 1 m cell of grid 0 is "quiet" with probability quiet_prob: its finer grids paint with only
  // a fraction of their contrast (uniform in [0, 2 quiet_contrast), per cell), giving large
  // low-texture areas with weak corners between busy ones.
  float quiet_prob = 0.0f;
  float quiet_contrast = 1.0f;
  // Per grid: the cell index bits that enter the hash (~0: every cell its own pattern; 0: every
  // cell the same, a repeated pattern like gratings and shelving).
  std::uint32_t cell_mask[kTextureGrids] = {~0u, ~0u, ~0u, ~0u};
  std::uint32_t key[kTextureGrids] = {};
  float gx_u[kTextureGrids] = {}, gx_v[kTextureGrids] = {}, gx_0[kTextureGrids] = {};
  float gy_u[kTextureGrids] = {}, gy_v[kTextureGrids] = {}, gy_0[kTextureGrids] = {};
};
SurfaceTexture makeSurfaceTexture(std::uint64_t seed);

// Albedo in [0, 1] of kTexturePacket samples of one surface at (u[i], v[i]) [m], each box-filtered
// over a square of side footprint_m[i] [m] centred there. Runs 8-lane AVX2 code when the CPU has
// it (allow_avx2 = false forces the portable 4-lane code; both give identical bits).
void textureAlbedoPacket(const SurfaceTexture& texture, const float* u, const float* v,
                         const float* footprint_m, float* albedo, bool allow_avx2 = true);

// One sample (the same arithmetic as a packet's lane).
float textureAlbedo(const SurfaceTexture& texture, float u, float v, float footprint_m);

}  // namespace dsvio::sim
