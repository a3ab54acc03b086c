#include "sim/relief.hpp"

#include <algorithm>
#include <cmath>

#include "sim/render_simd.hpp"

namespace dsvio::sim {
namespace {

constexpr float kMinCos = 0.05f;  // grazing rays: cap the parallax shift

// floor() without a libm call (x86-64 has no SSE4.1 rounding by default); |x| < 2^31.
inline float fastFloor(float x) {
  const float i = static_cast<float>(static_cast<std::int32_t>(x));
  return x < i ? i - 1.0f : i;
}

// Top-layer length within [0, x] of the periodic slat pattern.
inline float covered(float x, float period, float inv_period, float slat) {
  const float n = fastFloor(x * inv_period);
  return n * slat + std::min(x - n * period, slat);
}

inline float coverage(float x, float w, float period, float inv_period, float slat) {
  w = std::max(w, 1e-6f);
  x -= fastFloor(x * inv_period) * period;  // within its period: no cancellation of large sums
  const float c = (covered(x + 0.5f * w, period, inv_period, slat) -
                   covered(x - 0.5f * w, period, inv_period, slat)) /
                  w;
  return std::min(std::max(c, 0.0f), 1.0f);
}

// floor() of a vector, lane by lane as fastFloor.
template <typename VF>
inline VF floorLanes(const VF& x) {
  typedef typename simd::Lanes<VF>::VI VI;
  const VF i = __builtin_convertvector(__builtin_convertvector(x, VI), VF);
  return x < i ? i - 1.0f : i;
}

// std::min / std::max lane by lane, with their operand rules.
template <typename VF>
inline VF minLanes(const VF& a, const VF& b) {
  return b < a ? b : a;
}
template <typename VF>
inline VF maxLanes(const VF& a, const VF& b) {
  return a < b ? b : a;
}

template <typename VF>
inline VF coveredLanes(const VF& x, float period, float inv_period, float slat) {
  const VF n = floorLanes(x * inv_period);
  return n * slat + minLanes(x - n * period, simd::splat<VF>(slat));
}

template <typename VF>
inline VF coverageLanes(VF x, VF w, float period, float inv_period, float slat) {
  w = maxLanes(w, simd::splat<VF>(1e-6f));
  x -= floorLanes(x * inv_period) * period;
  const VF c = (coveredLanes(x + 0.5f * w, period, inv_period, slat) -
                coveredLanes(x - 0.5f * w, period, inv_period, slat)) /
               w;
  return minLanes(maxLanes(c, simd::splat<VF>(0.0f)), simd::splat<VF>(1.0f));
}

// The per-sample part of applyRelief for lanes [lane0, lane0 + kCount): coverage() and the
// parallax shift, lane by lane with the scalar code's operations (identical bits).
template <typename VF>
__attribute__((always_inline)) inline void reliefKernel(
    const Relief& r, int axis, const float* u_in, const float* v_in, const float* const d[3],
    const float* footprint_m, const std::int32_t* inside_in, int lane0, float* du_out,
    float* dv_out, float* cover_out) {
  typedef typename simd::Lanes<VF>::VI VI;
  const int au = (axis + 1) % 3, av = (axis + 2) % 3;
  const float inv_period = 1.0f / r.period_m, slat = r.fill * r.period_m;
  const VF u = simd::load<VF>(u_in + lane0), v = simd::load<VF>(v_in + lane0);
  const VF w = simd::load<VF>(footprint_m + lane0);
  const VI inside = simd::load<VI>(inside_in + lane0) != 0;
  const VF dn = maxLanes(simd::abs(simd::load<VF>(d[axis] + lane0)), simd::splat<VF>(kMinCos));
  const VF du = u + r.depth_m * simd::load<VF>(d[au] + lane0) / dn;
  const VF dv = v + r.depth_m * simd::load<VF>(d[av] + lane0) / dn;
  const VF cu = coverageLanes(u, w, r.period_m, inv_period, slat);
  VF cover = cu;
  if (r.holes) {
    cover = 1.0f - (1.0f - cu) * (1.0f - coverageLanes(v, w, r.period_m, inv_period, slat));
  }
  simd::store(du_out + lane0, inside ? du : u);
  simd::store(dv_out + lane0, inside ? dv : v);
  simd::store(cover_out + lane0, inside ? cover : simd::splat<VF>(1.0f));
}

#if defined(__x86_64__) && defined(__GNUC__)
#define DSVIO_SIM_AVX2_DISPATCH 1
__attribute__((target("avx2"))) void reliefPacketAvx2(const Relief& r, int axis, const float* u,
                                                      const float* v, const float* const d[3],
                                                      const float* footprint_m,
                                                      const std::int32_t* inside, float* du,
                                                      float* dv, float* cover) {
  reliefKernel<simd::F8>(r, axis, u, v, d, footprint_m, inside, 0, du, dv, cover);
}
#endif

void reliefPacket(const Relief& r, int axis, const float* u, const float* v,
                  const float* const d[3], const float* footprint_m, const std::int32_t* inside,
                  float* du, float* dv, float* cover, bool allow_avx2) {
#ifdef DSVIO_SIM_AVX2_DISPATCH
  if (allow_avx2 && __builtin_cpu_supports("avx2")) {
    reliefPacketAvx2(r, axis, u, v, d, footprint_m, inside, du, dv, cover);
    return;
  }
#endif
  reliefKernel<simd::F4>(r, axis, u, v, d, footprint_m, inside, 0, du, dv, cover);
  reliefKernel<simd::F4>(r, axis, u, v, d, footprint_m, inside, 4, du, dv, cover);
}

}  // namespace

float slatCoverage(float x_m, float footprint_m, float period_m, float fill) {
  return coverage(x_m, footprint_m, period_m, 1.0f / period_m, fill * period_m);
}

float recessLight(const Relief& r) {
  if (!(r.depth_m > 0.0f)) return 1.0f;
  const float half_gap = 0.5f * (1.0f - r.fill) * r.period_m;
  const float slot = half_gap / std::sqrt(half_gap * half_gap + r.depth_m * r.depth_m);
  return r.holes ? slot * slot : slot;
}

void applyRelief(const Relief& r, int axis, const float* u, const float* v, const float* const d[3],
                 const float* footprint_m, float* albedo, bool allow_avx2) {
  float du[kTexturePacket], dv[kTexturePacket], deep[kTexturePacket], cover[kTexturePacket];
  // Region of each sample; adjacent samples mostly share one, so its hash is computed once.
  std::int32_t inside[kTexturePacket];
  bool any = false;
  if (r.region_m > 0.0f) {
    const float inv_region = 1.0f / r.region_m;
    std::int32_t ix[kTexturePacket], iy[kTexturePacket];
    for (int k = 0; k < kTexturePacket; k += 4) {  // floor as fastFloor, 4 lanes at a time
      typedef simd::Lanes<simd::F4>::VI VI;
      const simd::F4 fu = floorLanes(simd::load<simd::F4>(u + k) * inv_region);
      const simd::F4 fv = floorLanes(simd::load<simd::F4>(v + k) * inv_region);
      simd::store(ix + k, __builtin_convertvector(fu, VI));
      simd::store(iy + k, __builtin_convertvector(fv, VI));
    }
    std::int32_t last_ix = 0, last_iy = 0;
    bool last_inside = true, have_last = false;
    for (int i = 0; i < kTexturePacket; ++i) {
      if (!have_last || ix[i] != last_ix || iy[i] != last_iy) {
        last_inside = hashUnit(hashCell(r.region_key, ix[i], iy[i], 0x5E1F), 0) < r.region_prob;
        last_ix = ix[i];
        last_iy = iy[i];
        have_last = true;
      }
      inside[i] = last_inside ? 1 : 0;
      any = any || last_inside;
    }
  } else {
    for (int i = 0; i < kTexturePacket; ++i) inside[i] = 1;
    any = true;
  }
  if (!any) return;  // flat here: the top layer only
  // The face's surface axes are the other two world axes in cyclic order (renderer.cpp).
  reliefPacket(r, axis, u, v, d, footprint_m, inside, du, dv, cover, allow_avx2);
  bool all_top = true;
  for (int i = 0; i < kTexturePacket; ++i) all_top = all_top && cover[i] >= 1.0f;
  if (all_top) return;  // on a slat: the recess is hidden
  textureAlbedoPacket(r.deep, du, dv, footprint_m, deep, allow_avx2);
  for (int i = 0; i < kTexturePacket; ++i) {
    albedo[i] = cover[i] * albedo[i] + (1.0f - cover[i]) * r.deep_light * deep[i];
  }
}

}  // namespace dsvio::sim
