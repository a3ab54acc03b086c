#include "sim/relief.hpp"

#include <algorithm>
#include <cmath>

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
  // The face's surface axes are the other two world axes in cyclic order (renderer.cpp).
  const int au = (axis + 1) % 3, av = (axis + 2) % 3;
  float du[kTexturePacket], dv[kTexturePacket], deep[kTexturePacket], cover[kTexturePacket];
  // Region of each sample; adjacent samples mostly share one, so its hash is computed once.
  bool inside[kTexturePacket];
  std::int64_t last_ix = 0, last_iy = 0;
  bool last_inside = true, have_last = false;
  const float inv_region = r.region_m > 0.0f ? 1.0f / r.region_m : 0.0f;
  const float inv_period = 1.0f / r.period_m, slat = r.fill * r.period_m;
  bool any = false;
  for (int i = 0; i < kTexturePacket; ++i) {
    inside[i] = true;
    if (r.region_m > 0.0f) {
      const auto ix = static_cast<std::int64_t>(fastFloor(u[i] * inv_region));
      const auto iy = static_cast<std::int64_t>(fastFloor(v[i] * inv_region));
      if (!have_last || ix != last_ix || iy != last_iy) {
        last_inside = hashUnit(hashCell(r.region_key, ix, iy, 0x5E1F), 0) < r.region_prob;
        last_ix = ix;
        last_iy = iy;
        have_last = true;
      }
      inside[i] = last_inside;
    }
    any = any || inside[i];
  }
  if (!any) return;  // flat here: the top layer only
  for (int i = 0; i < kTexturePacket; ++i) {
    if (!inside[i]) {
      cover[i] = 1.0f;
      du[i] = u[i];
      dv[i] = v[i];
      continue;
    }
    const float dn = std::max(std::abs(d[axis][i]), kMinCos);
    du[i] = u[i] + r.depth_m * d[au][i] / dn;
    dv[i] = v[i] + r.depth_m * d[av][i] / dn;
    const float cu = coverage(u[i], footprint_m[i], r.period_m, inv_period, slat);
    cover[i] = r.holes ? 1.0f - (1.0f - cu) * (1.0f - coverage(v[i], footprint_m[i], r.period_m,
                                                               inv_period, slat))
                       : cu;
  }
  bool all_top = true;
  for (int i = 0; i < kTexturePacket; ++i) all_top = all_top && cover[i] >= 1.0f;
  if (all_top) return;  // on a slat: the recess is hidden
  textureAlbedoPacket(r.deep, du, dv, footprint_m, deep, allow_avx2);
  for (int i = 0; i < kTexturePacket; ++i) {
    albedo[i] = cover[i] * albedo[i] + (1.0f - cover[i]) * r.deep_light * deep[i];
  }
}

}  // namespace dsvio::sim
