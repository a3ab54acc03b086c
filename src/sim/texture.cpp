#include "sim/texture.hpp"

#include <cmath>
#include <cstring>

namespace dsvio::sim {
namespace {

// Four lanes, one per grid (GCC/Clang vector extensions: SSE2 on x86-64, NEON on ARM, plain
// scalar code elsewhere; the same IEEE single-precision operations in every case).
typedef float V4f __attribute__((vector_size(16)));
typedef std::int32_t V4i __attribute__((vector_size(16)));

constexpr V4f kCell_m = {1.0f, 0.33f, 0.11f, 0.037f};
constexpr V4f kInvCell = {1.0f / 1.0f, 1.0f / 0.33f, 1.0f / 0.11f, 1.0f / 0.037f};
// A rectangle stays this far (cell units) inside its cell, so a footprint smaller than the margin
// never needs the neighbour cells.
constexpr float kMargin = 0.08f;
constexpr float kRectProb = 0.7f;
// Mean painted area fraction of one cell (E[width] = 0.55 - margin on each axis, see decode), used
// to fade a grid too fine for the footprint to its expected value instead of dropping it.
constexpr float kMeanCover = kRectProb * (0.55f - kMargin) * (0.55f - kMargin);
constexpr float kGreyMin = 0.03f, kGreyMax = 0.97f;

inline V4f load(const float* p) {
  V4f v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline V4i load(const std::int32_t* p) {
  V4i v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline V4f splat(float x) { return V4f{x, x, x, x}; }
// In the operand order of maxps/minps (std::max's signed-zero rules would force a branch).
inline V4f maxv(V4f a, V4f b) { return a > b ? a : b; }
inline V4f minv(V4f a, V4f b) { return a < b ? a : b; }
inline float maxf(float a, float b) { return a > b ? a : b; }

// floor() as integers, for |x| < 2^31: truncate, then step down where that rounded up.
inline V4i floorToInt(V4f x) {
  const V4i t = __builtin_convertvector(x, V4i);
  return t + (x < __builtin_convertvector(t, V4f));  // a true comparison is -1
}

// 10-bit field k of a hash as a value in [0, 1) (via int32: unsigned 64-bit to float costs a
// branch).
inline float field(std::uint64_t h, int k) {
  return static_cast<float>(static_cast<std::int32_t>((h >> (10 * k)) & 0x3FFu)) * (1.0f / 1024.0f);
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
  // One finalizer over a linear combination: enough mixing for texture cells, and a single mix
  // keeps a pixel cheap.
  return hashMix(seed ^ (tag * 0xD6E8FEB86659FD93ull) ^
                 (static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ull) ^
                 (static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4Full));
}

SurfaceTexture makeSurfaceTexture(std::uint64_t seed) {
  SurfaceTexture t;
  t.seed = seed;
  for (int k = 0; k < kTextureGrids; ++k) {
    const std::uint64_t h = hashCell(seed, k, 0, 7);
    const double angle = 6.283185307179586 * hashUnit(h, 0);
    const double inv_cell = kInvCell[k];
    t.gx_u[k] = static_cast<float>(std::cos(angle) * inv_cell);
    t.gx_v[k] = static_cast<float>(-std::sin(angle) * inv_cell);
    t.gy_u[k] = static_cast<float>(std::sin(angle) * inv_cell);
    t.gy_v[k] = static_cast<float>(std::cos(angle) * inv_cell);
    t.gx_0[k] = 64.0f * hashUnit(h, 24);
    t.gy_0[k] = 64.0f * hashUnit(h, 40);
  }
  return t;
}

void TextureSampler::decode(const SurfaceTexture& tex, int k, std::int32_t ix, std::int32_t iy) {
  // Rectangle corners in [margin, 0.45] and [0.55, 1 - margin] of the cell on each axis.
  const std::uint64_t h = hashCell(tex.seed, ix, iy, 11 + static_cast<std::uint64_t>(k));
  const float span = 0.45f - kMargin;
  valid_[k] = -1;
  ix_[k] = ix;
  iy_[k] = iy;
  present_[k] = field(h, 0) < kRectProb ? 1.0f : 0.0f;
  grey_[k] = kGreyMin + (kGreyMax - kGreyMin) * field(h, 1);
  x0_[k] = kMargin + span * field(h, 2);
  x1_[k] = 0.55f + span * field(h, 3);
  y0_[k] = kMargin + span * field(h, 4);
  y1_[k] = 0.55f + span * field(h, 5);
}

float TextureSampler::albedo(const SurfaceTexture& tex, float u, float v, float footprint_m) {
  const float w_m = maxf(footprint_m, 1e-5f);
  const float inv_w_m = 1.0f / w_m;
  if (tex.seed != seed_) {
    seed_ = tex.seed;
    std::memset(valid_, 0, sizeof valid_);
  }
  // Fade: 0 when a cell is under 3 footprints wide, 1 from 6 footprints on.
  const V4f fade = minv(maxv((kCell_m * inv_w_m - 3.0f) * (1.0f / 3.0f), splat(0.0f)), splat(1.0f));
  const V4f uu = splat(u), vv = splat(v);
  const V4f gx = load(tex.gx_u) * uu + load(tex.gx_v) * vv + load(tex.gx_0);
  const V4f gy = load(tex.gy_u) * uu + load(tex.gy_v) * vv + load(tex.gy_0);
  const V4i ix = floorToInt(gx), iy = floorToInt(gy);
  // Decode the cells that changed, in grids that are not faded out (a faded grid's rectangle is
  // multiplied by zero, so whatever the lane holds gives the same result).
  const V4i miss = ((ix != load(ix_)) | (iy != load(iy_)) | ~load(valid_)) & (fade > 0.0f);
  std::int64_t any[2];
  std::memcpy(any, &miss, sizeof any);
  if ((any[0] | any[1]) != 0) {
    for (int k = 0; k < kTextureGrids; ++k) {
      if (miss[k] != 0) decode(tex, k, ix[k], iy[k]);
    }
  }
  const V4f w = w_m * kInvCell, half_w = 0.5f * w, inv_w = kCell_m * inv_w_m;  // [cells]
  const V4f lx = gx - __builtin_convertvector(ix, V4f);
  const V4f ly = gy - __builtin_convertvector(iy, V4f);
  const V4f zero = splat(0.0f);
  const V4f over_x = maxv(minv(lx + half_w, load(x1_)) - maxv(lx - half_w, load(x0_)), zero);
  const V4f over_y = maxv(minv(ly + half_w, load(y1_)) - maxv(ly - half_w, load(y0_)), zero);
  const V4f cover = load(present_) * over_x * over_y * inv_w * inv_w;
  // Paint coarse to fine over mid-grey. Grid k maps the value so far to mean + fade (sharp - mean)
  // with mean = (1 - m) value + m/2 and sharp = (1 - cover) value + cover grey: an affine map
  // value -> a value + b whose coefficients are computed for all grids at once.
  const V4f m = splat(kMeanCover);
  const V4f a = (1.0f - m) + fade * (m - cover);
  const V4f b = 0.5f * m + fade * (cover * load(grey_) - 0.5f * m);
  float value = 0.5f;
  value = a[0] * value + b[0];
  value = a[1] * value + b[1];
  value = a[2] * value + b[2];
  value = a[3] * value + b[3];
  return value;  // a convex combination of greys in [0, 1]
}

float textureAlbedo(const SurfaceTexture& tex, float u, float v, float footprint_m) {
  TextureSampler sampler;
  return sampler.albedo(tex, u, v, footprint_m);
}

}  // namespace dsvio::sim
