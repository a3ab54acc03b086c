#include "sim/texture.hpp"

#include <cmath>
#include <cstring>

#include "sim/render_simd.hpp"

namespace dsvio::sim {
namespace {

constexpr float kCell_m[kTextureGrids] = {1.0f, 0.33f, 0.11f, 0.037f};
// A rectangle stays this far (cell units) inside its cell, so a footprint smaller than the margin
// never needs the neighbour cells.
constexpr float kMargin = 0.08f;
constexpr float kRectProb = 0.85f;  // a cell holds a rectangle
// Mean painted area fraction of one cell (E[width] = 0.55 - margin on each axis; the 8-bit
// probability field is below 0.85 in 218 of 256 cases), used to fade a grid too fine for the
// footprint to its expected value instead of dropping it.
constexpr float kMeanCover = (218.0f / 256.0f) * (0.55f - kMargin) * (0.55f - kMargin);
constexpr float kGreyAmplitude = 0.47f;  // greys in 0.5 ± 0.47, more often near the ends

// 32-bit integer finalizer (lowbias32 by C. Wellons), lane-wise.
template <typename VU>
inline VU mix32(VU x) {
  x ^= x >> 16;
  x *= 0x7FEB352Du;
  x ^= x >> 15;
  x *= 0x846CA68Bu;
  x ^= x >> 16;
  return x;
}

// Field of `bits` bits at `shift` as a float in [0, 1).
template <typename VF, typename VU>
inline VF unitField(VU h, int shift, int bits) {
  typedef typename simd::Lanes<VF>::VI VI;
  const VU f = (h >> shift) & ((1u << bits) - 1u);
  return __builtin_convertvector(simd::asSigned<VI>(f), VF) *
         (1.0f / static_cast<float>(1u << bits));
}

// The texture of simd::Lanes<VF>::kCount samples; see textureAlbedoPacket.
template <typename VF>
__attribute__((always_inline)) inline void albedoKernel(const SurfaceTexture& tex,
                                                        const float* u_in, const float* v_in,
                                                        const float* footprint_in, float* out) {
  typedef typename simd::Lanes<VF>::VI VI;
  typedef typename simd::Lanes<VF>::VU VU;
  const VF u = simd::load<VF>(u_in), v = simd::load<VF>(v_in);
  const VF w_m = simd::max(simd::load<VF>(footprint_in), simd::splat<VF>(1e-5f));
  const VF inv_w_m = 1.0f / w_m;
  const VF zero = simd::splat<VF>(0.0f), one = simd::splat<VF>(1.0f);
  // All grids are evaluated independently (so their hash chains overlap in the pipeline), then
  // painted coarse to fine: grid k maps the value so far to mean + fade (sharp - mean), with
  // mean = (1 - m) value + m/2 and sharp = (1 - cover) value + cover grey.
  VF fade[kTextureGrids], cover[kTextureGrids], grey[kTextureGrids];
  VF contrast = one;  // of grids 1.. (quiet cells of grid 0 paint them faintly)
#pragma GCC unroll 4
  for (int k = 0; k < kTextureGrids; ++k) {
    // Fade: 0 when a cell is under 3 footprints wide, 1 from 6 footprints on.
    fade[k] = simd::min(simd::max((kCell_m[k] * inv_w_m - 3.0f) * (1.0f / 3.0f), zero), one);
    if (k > 0 && !simd::any(fade[k] > zero)) {
      // Too fine for every footprint: painting it gives mean + 0 · (sharp - mean) = mean exactly
      // (sharp is finite), so its hashes are not needed, nor those of the finer grids.
      for (int j = k; j < kTextureGrids; ++j) {
        fade[j] = zero;
        cover[j] = zero;
        grey[j] = zero;
      }
      break;
    }
    const VF gx = tex.gx_u[k] * u + tex.gx_v[k] * v + tex.gx_0[k];
    const VF gy = tex.gy_u[k] * u + tex.gy_v[k] * v + tex.gy_0[k];
    const VI ix = simd::floorToInt(gx), iy = simd::floorToInt(gy);
    const VU h1 =
        mix32<VU>(tex.key[k] ^ ((simd::asUnsigned<VU>(ix) & tex.cell_mask[k]) * 0x9E3779B1u) ^
                  ((simd::asUnsigned<VU>(iy) & tex.cell_mask[k]) * 0x85EBCA77u));
    const VU h2 = mix32<VU>(h1 ^ 0x68E31DA4u);
    // Rectangle corners in [margin, 0.45] and [0.55, 1 - margin] of the cell on each axis.
    const float span = 0.45f - kMargin;
    const VF x0 = kMargin + span * unitField<VF>(h2, 0, 8);
    const VF x1 = 0.55f + span * unitField<VF>(h2, 8, 8);
    const VF y0 = kMargin + span * unitField<VF>(h2, 16, 8);
    const VF y1 = 0.55f + span * unitField<VF>(h2, 24, 8);
    const VF present = unitField<VF>(h1, 0, 8) < kRectProb ? one : zero;
    const VF s = 2.0f * unitField<VF>(h1, 8, 10) - 1.0f;          // uniform in [-1, 1)
    grey[k] = 0.5f + kGreyAmplitude * s * (2.0f - simd::abs(s));  // concave: high contrast
    const VF half_w = (0.5f / kCell_m[k]) * w_m, inv_w = kCell_m[k] * inv_w_m;  // [cells]
    const VF lx = gx - __builtin_convertvector(ix, VF);
    const VF ly = gy - __builtin_convertvector(iy, VF);
    const VF over_x = simd::max(simd::min(lx + half_w, x1) - simd::max(lx - half_w, x0), zero);
    const VF over_y = simd::max(simd::min(ly + half_w, y1) - simd::max(ly - half_w, y0), zero);
    cover[k] = present * (over_x * inv_w) * (over_y * inv_w);
    if (k == 0) {
      const VF quiet = unitField<VF>(h1, 20, 8) < tex.quiet_prob ? one : zero;
      // A quiet cell's contrast is spread over [0, 2 quiet_contrast): corners of every strength
      // around a detector's threshold, as on real surfaces.
      const VF level = (2.0f * tex.quiet_contrast) * unitField<VF>(h1, 28, 4);
      contrast = one + quiet * (level - one);
    } else {
      cover[k] = contrast * cover[k];
    }
  }
  VF value = simd::splat<VF>(tex.base_grey);
  for (int k = 0; k < kTextureGrids; ++k) {
    const VF mean = value + (k == 0 ? one : contrast) * kMeanCover * (0.5f - value);
    const VF sharp = value + cover[k] * (grey[k] - value);
    value = mean + fade[k] * (sharp - mean);
  }
  simd::store(out, value);  // a convex combination of greys in [0, 1]
}

#if defined(__x86_64__) && defined(__GNUC__)
#define DSVIO_SIM_AVX2_DISPATCH 1
// The same kernel in 8-lane AVX2 code (AVX2 only, no FMA: results equal the 4-lane code's).
__attribute__((target("avx2"))) void albedoPacketAvx2(const SurfaceTexture& tex, const float* u,
                                                      const float* v, const float* w, float* out) {
  albedoKernel<simd::F8>(tex, u, v, w, out);
}
#endif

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
  const std::uint64_t k = hashMix(seed ^ (tag * 0xD6E8FEB86659FD93ull) ^
                                  (static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ull));
  return hashMix(k ^ (static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4Full));
}

SurfaceTexture makeSurfaceTexture(std::uint64_t seed) {
  SurfaceTexture t;
  t.base_grey = 0.3f + 0.4f * hashUnit(hashCell(seed, 0, 0, 5), 8);
  for (int k = 0; k < kTextureGrids; ++k) {
    const std::uint64_t h = hashCell(seed, k, 0, 7);
    const double angle = 6.283185307179586 * hashUnit(h, 0);
    const double inv_cell = 1.0 / kCell_m[k];
    t.key[k] = static_cast<std::uint32_t>(hashCell(seed, k, 1, 9) >> 32);
    t.gx_u[k] = static_cast<float>(std::cos(angle) * inv_cell);
    t.gx_v[k] = static_cast<float>(-std::sin(angle) * inv_cell);
    t.gy_u[k] = static_cast<float>(std::sin(angle) * inv_cell);
    t.gy_v[k] = static_cast<float>(std::cos(angle) * inv_cell);
    t.gx_0[k] = 64.0f * hashUnit(h, 24);
    t.gy_0[k] = 64.0f * hashUnit(h, 40);
  }
  return t;
}

void textureAlbedoPacket(const SurfaceTexture& tex, const float* u, const float* v,
                         const float* footprint_m, float* out, bool allow_avx2) {
#ifdef DSVIO_SIM_AVX2_DISPATCH
  if (allow_avx2 && __builtin_cpu_supports("avx2")) {
    albedoPacketAvx2(tex, u, v, footprint_m, out);
    return;
  }
#endif
  albedoKernel<simd::F4>(tex, u, v, footprint_m, out);
  albedoKernel<simd::F4>(tex, u + 4, v + 4, footprint_m + 4, out + 4);
}

float textureAlbedo(const SurfaceTexture& tex, float u, float v, float footprint_m) {
  float us[kTexturePacket], vs[kTexturePacket], ws[kTexturePacket], out[kTexturePacket];
  for (int i = 0; i < kTexturePacket; ++i) {
    us[i] = u;
    vs[i] = v;
    ws[i] = footprint_m;
  }
  textureAlbedoPacket(tex, us, vs, ws, out);
  return out[0];
}

}  // namespace dsvio::sim
