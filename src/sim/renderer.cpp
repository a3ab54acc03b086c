#include "sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "sim/render_simd.hpp"

namespace dsvio::sim {
namespace {

constexpr int kPacket = kTexturePacket;  // rays per packet
constexpr float kNearZ = 0.02f;          // near plane for culling obstacles [m]
constexpr float kWideBearingZ = 0.1f;    // rays this far off-axis disable culling of their tile
constexpr float kTinyDir = 1e-12f;
constexpr float kMinCosIncidence = 0.05f;
constexpr float kSubOffset[4][2] = {
    {-0.25f, -0.25f}, {0.25f, -0.25f}, {-0.25f, 0.25f}, {0.25f, 0.25f}};

// Camera pose of one frame, in float.
struct Frame {
  float R_CtoG[3][3];
  float o[3];  // camera centre in G
};

// What a packet of rays hit: distance, face (texture index, or -1 - disc index), surface
// coordinates on the face and |cos| of the incidence angle.
struct PacketHits {
  float t[kPacket], u[kPacket], v[kPacket], cos_incidence[kPacket];
  float d[3][kPacket];  // ray direction in G
  std::int32_t face[kPacket];
};

// Traces Lanes<VF>::kCount rays (unit bearings bx, by, bz in C) against the room, the candidate
// boxes and the discs, writing lanes [0, kCount) of out at offset `lane0`.
template <typename VF>
__attribute__((always_inline)) inline void traceKernel(const RenderScene& s, const Frame& f,
                                                       const float* bx_in, const float* by_in,
                                                       const float* bz_in, const int* cand,
                                                       int n_cand, PacketHits* out, int lane0) {
  typedef typename simd::Lanes<VF>::VI VI;
  const VF bx = simd::load<VF>(bx_in), by = simd::load<VF>(by_in), bz = simd::load<VF>(bz_in);
  VF d[3], inv[3];
  for (int a = 0; a < 3; ++a) {
    const VF da = f.R_CtoG[a][0] * bx + f.R_CtoG[a][1] * by + f.R_CtoG[a][2] * bz;
    d[a] = simd::abs(da) < kTinyDir ? simd::splat<VF>(kTinyDir) : da;  // finite 1/d, real sign
    inv[a] = 1.0f / d[a];
  }
  // Room seen from inside: the ray leaves through the wall it heads towards on each axis.
  VF t = simd::splat<VF>(std::numeric_limits<float>::infinity());
  VI face = simd::splat<VI>(0), axis = simd::splat<VI>(0);
  for (int a = 0; a < 3; ++a) {
    const VI up = d[a] > 0.0f;
    const VF wall = up ? simd::splat<VF>(s.room.max[a]) : simd::splat<VF>(s.room.min[a]);
    const VF ta = (wall - f.o[a]) * inv[a];
    const VI closer = ta < t;
    t = closer ? ta : t;
    face = closer ? (2 * a) - up : face;  // up is -1 when true: max side is 2a + 1
    axis = closer ? simd::splat<VI>(a) : axis;
  }
  for (int k = 0; k < n_cand; ++k) {
    const RenderScene::Box& b = s.boxes[static_cast<size_t>(cand[k])];
    VF t_near = simd::splat<VF>(-std::numeric_limits<float>::infinity()), t_far = t;
    VI ax = simd::splat<VI>(0);
    for (int a = 0; a < 3; ++a) {
      const VF t1 = (b.min[a] - f.o[a]) * inv[a], t2 = (b.max[a] - f.o[a]) * inv[a];
      const VF lo = simd::min(t1, t2), hi = simd::max(t1, t2);
      const VI later = lo > t_near;
      t_near = later ? lo : t_near;
      ax = later ? simd::splat<VI>(a) : ax;
      t_far = simd::min(t_far, hi);
    }
    const VI hit = (t_near <= t_far) & (t_near > 0.0f) & (t_near < t);
    if (!simd::any(hit)) continue;
    // Entering through the min face when moving up the axis.
    const VF d_ax = ax == 0 ? d[0] : (ax == 1 ? d[1] : d[2]);
    const VI box_face =
        (6 + 6 * cand[k]) + 2 * ax + (d_ax > 0.0f ? simd::splat<VI>(0) : simd::splat<VI>(1));
    t = hit ? t_near : t;
    face = hit ? box_face : face;
    axis = hit ? ax : axis;
  }
  for (size_t k = 0; k < s.discs.size(); ++k) {
    const RenderScene::Disc& c = s.discs[k];
    const VF denom = d[0] * c.normal[0] + d[1] * c.normal[1] + d[2] * c.normal[2];
    const float num = (c.centre[0] - f.o[0]) * c.normal[0] + (c.centre[1] - f.o[1]) * c.normal[1] +
                      (c.centre[2] - f.o[2]) * c.normal[2];
    const VF tt = num / denom;
    VF d2 = simd::splat<VF>(0.0f);
    for (int a = 0; a < 3; ++a) {
      const VF e = (f.o[a] - c.centre[a]) + tt * d[a];
      d2 += e * e;
    }
    const VI hit = (simd::abs(denom) > 1e-9f) & (tt > 0.0f) & (tt < t) & (d2 <= c.radius2);
    t = hit ? tt : t;
    face = hit ? simd::splat<VI>(-1 - static_cast<int>(k)) : face;
  }
  // Surface coordinates: the two world axes other than the face normal's, in cyclic order.
  const VF px = f.o[0] + t * d[0], py = f.o[1] + t * d[1], pz = f.o[2] + t * d[2];
  const VF u = axis == 0 ? py : (axis == 1 ? pz : px);
  const VF v = axis == 0 ? pz : (axis == 1 ? px : py);
  const VF cos_inc = simd::abs(axis == 0 ? d[0] : (axis == 1 ? d[1] : d[2]));
  simd::store(out->t + lane0, t);
  simd::store(out->u + lane0, u);
  simd::store(out->v + lane0, v);
  simd::store(out->cos_incidence + lane0, cos_inc);
  simd::store(out->face + lane0, face);
  for (int a = 0; a < 3; ++a) simd::store(out->d[a] + lane0, d[a]);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define DSVIO_SIM_AVX2_DISPATCH 1
__attribute__((target("avx2"))) void tracePacketAvx2(const RenderScene& s, const Frame& f,
                                                     const float* bx, const float* by,
                                                     const float* bz, const int* cand, int n_cand,
                                                     PacketHits* out) {
  traceKernel<simd::F8>(s, f, bx, by, bz, cand, n_cand, out, 0);
}
#endif

void tracePacket(const RenderScene& s, const Frame& f, const float* bx, const float* by,
                 const float* bz, const int* cand, int n_cand, PacketHits* out, bool allow_avx2) {
#ifdef DSVIO_SIM_AVX2_DISPATCH
  if (allow_avx2 && __builtin_cpu_supports("avx2")) {
    tracePacketAvx2(s, f, bx, by, bz, cand, n_cand, out);
    return;
  }
#endif
  traceKernel<simd::F4>(s, f, bx, by, bz, cand, n_cand, out, 0);
  traceKernel<simd::F4>(s, f, bx + 4, by + 4, bz + 4, cand, n_cand, out, 4);
}

// The sheen lobe (n·h)^64 of Lanes<VF>::kCount hits from lane `lane0` (the realistic look's
// view-dependent part); sign[i] · e_axis[i] is the lane's surface normal. Lane by lane the same
// IEEE operations in the same order as a scalar loop would run.
template <typename VF>
__attribute__((always_inline)) inline void sheenKernel(const RenderScene& s, const Frame& fr,
                                                       const PacketHits& h, const float* sign,
                                                       const std::int32_t* axis, int lane0,
                                                       float* out) {
  typedef typename simd::Lanes<VF>::VI VI;
  constexpr int kN = simd::Lanes<VF>::kCount;
  const VF t = simd::load<VF>(h.t + lane0);
  VF d[3], l[3];
  VF l2 = simd::splat<VF>(0.0f);
  for (int a = 0; a < 3; ++a) {
    d[a] = simd::load<VF>(h.d[a] + lane0);
    l[a] = s.key_light[a] - (fr.o[a] + t * d[a]);
    l2 += l[a] * l[a];
  }
  const VF inv_l = 1.0f / simd::sqrtLanes(simd::max(l2, simd::splat<VF>(1e-12f)));
  VF hv[3];
  VF h2 = simd::splat<VF>(0.0f);
  for (int a = 0; a < 3; ++a) {
    hv[a] = l[a] * inv_l - d[a];
    h2 += hv[a] * hv[a];
  }
  const VI ax = simd::load<VI>(axis + lane0);
  const VF hn = ax == 0 ? hv[0] : (ax == 1 ? hv[1] : hv[2]);
  const VF x =
      simd::load<VF>(sign + lane0) * hn / simd::sqrtLanes(simd::max(h2, simd::splat<VF>(1e-12f)));
  const VF zero = simd::splat<VF>(0.0f);
  VF c = zero < x ? x : zero;  // std::max(0, x), NaN to 0 as it does
  for (int k = 0; k < 6; ++k) c *= c;
  static_assert(kN <= kPacket, "lanes fit the packet");
  simd::store(out + lane0, c);
}

#ifdef DSVIO_SIM_AVX2_DISPATCH
__attribute__((target("avx2"))) void sheenPacketAvx2(const RenderScene& s, const Frame& fr,
                                                     const PacketHits& h, const float* sign,
                                                     const std::int32_t* axis, float* out) {
  sheenKernel<simd::F8>(s, fr, h, sign, axis, 0, out);
}
#endif

// The sheen lobe of every hit of the packet (lanes of discs: any value, unused).
void sheenPacket(const RenderScene& s, const Frame& fr, const PacketHits& h, bool allow_avx2,
                 float* out) {
  float sign[kPacket];
  std::int32_t axis[kPacket];
  for (int i = 0; i < kPacket; ++i) {
    const std::int32_t f = std::max(h.face[i], 0);
    axis[i] = (f % 6) / 2;
    const bool max_side = (f % 2) == 1, room = f < 6;
    sign[i] = (max_side != room) ? 1.0f : -1.0f;  // outward box / inward room normal
  }
#ifdef DSVIO_SIM_AVX2_DISPATCH
  if (allow_avx2 && __builtin_cpu_supports("avx2")) {
    sheenPacketAvx2(s, fr, h, sign, axis, out);
    return;
  }
#endif
  sheenKernel<simd::F4>(s, fr, h, sign, axis, 0, out);
  sheenKernel<simd::F4>(s, fr, h, sign, axis, 4, out);
}

// Radiance of a packet of hits; pixel_angle is the angular size of one sample [rad].
void shadePacket(const RenderScene& s, const Frame& fr, const PacketHits& h, float pixel_angle,
                 bool allow_avx2, float* radiance) {
  float footprint[kPacket], albedo[kPacket], tex[kPacket];
  for (int i = 0; i < kPacket; ++i) {
    // Isotropic footprint: geometric mean of the two axes of the projected pixel.
    footprint[i] = h.t[i] * pixel_angle / std::sqrt(std::max(h.cos_incidence[i], kMinCosIncidence));
    albedo[i] = s.flat_albedo;
  }
  if (s.textured) {
    // One texture evaluation per distinct face in the packet (almost always one).
    std::uint32_t done = 0;
    for (int i = 0; i < kPacket; ++i) {
      if ((done >> i) & 1u || h.face[i] < 0) continue;
      const std::int32_t f = h.face[i];
      textureAlbedoPacket(s.textures[static_cast<size_t>(f)], h.u, h.v, footprint, tex, allow_avx2);
      if (!s.relief.empty() && s.relief[static_cast<size_t>(f)].depth_m > 0.0f) {
        const float* const d[3] = {h.d[0], h.d[1], h.d[2]};
        applyRelief(s.relief[static_cast<size_t>(f)], (f % 6) / 2, h.u, h.v, d, footprint, tex,
                    allow_avx2);
      }
      for (int j = i; j < kPacket; ++j) {
        if (h.face[j] == f) {
          albedo[j] = tex[j];
          done |= 1u << j;
        }
      }
    }
  }
  for (int i = 0; i < kPacket; ++i) {
    const std::int32_t f = h.face[i];
    radiance[i] = f < 0 ? s.discs[static_cast<size_t>(-1 - f)].albedo
                        : s.light[static_cast<size_t>(f)] * albedo[i];
  }
  if (s.specular.empty()) return;
  float spec[kPacket], lobe[kPacket];
  bool any = false;
  for (int i = 0; i < kPacket; ++i) {
    const std::int32_t f = h.face[i];
    spec[i] = f < 0 ? 0.0f : s.specular[static_cast<size_t>(f)];
    any = any || spec[i] > 0.0f;
  }
  if (!any) return;
  sheenPacket(s, fr, h, allow_avx2, lobe);
  for (int i = 0; i < kPacket; ++i) {
    if (spec[i] > 0.0f) radiance[i] += spec[i] * albedo[i] * lobe[i];
  }
}

}  // namespace

RenderScene compileScene(const Scene& scene) {
  RenderScene rs;
  auto toBox = [](const AlignedBox& b) {
    RenderScene::Box out{};
    for (int a = 0; a < 3; ++a) {
      out.min[a] = static_cast<float>(b.min_inG[a]);
      out.max[a] = static_cast<float>(b.max_inG[a]);
    }
    return out;
  };
  rs.room = toBox(scene.room);
  for (const auto& b : scene.boxes) rs.boxes.push_back(toBox(b));
  for (const auto& m : scene.markers) {
    RenderScene::Disc d{};
    const Eigen::Vector3d n = m.normal_inG.normalized();
    for (int a = 0; a < 3; ++a) {
      d.centre[a] = static_cast<float>(m.centre_inG[a]);
      d.normal[a] = static_cast<float>(n[a]);
    }
    d.radius2 = static_cast<float>(m.radius_m * m.radius_m);
    d.albedo = m.albedo;
    rs.discs.push_back(d);
  }
  // Light from above and a little to the side; faces of the room look inwards.
  const Eigen::Vector3d to_light = Eigen::Vector3d(0.3, 0.5, 1.0).normalized();
  const size_t faces = 6 * (1 + scene.boxes.size());
  for (size_t f = 0; f < faces; ++f) {
    const int axis = static_cast<int>(f % 6) / 2;
    const bool max_side = (f % 2) == 1;
    const bool room = f < 6;
    const double sign = (max_side != room) ? 1.0 : -1.0;  // outward box normal, inward room normal
    rs.light.push_back(static_cast<float>(0.6 + 0.4 * std::max(0.0, sign * to_light[axis])));
    rs.textures.push_back(
        makeSurfaceTexture(hashCell(scene.texture_seed, static_cast<int>(f), 0, 3)));
  }
  rs.textured = scene.textured;
  rs.flat_albedo = scene.flat_albedo;
  return rs;
}

Expected<CameraRenderer> CameraRenderer::create(const CameraIntrinsics& K,
                                                const Eigen::Isometry3d& T_CtoI) {
  DSVIO_RETURN_IF_ERROR(validate(K, "renderer camera"));
  const CameraModel cam(K);
  CameraRenderer r;
  r.width_ = K.width;
  r.height_ = K.height;
  r.T_CtoI_ = T_CtoI;
  r.tiles_x_ = (K.width + kTile - 1) / kTile;
  r.tiles_y_ = (K.height + kTile - 1) / kTile;
  const size_t n_tiles = static_cast<size_t>(r.tiles_x_) * r.tiles_y_;
  // Padding lanes of partial tiles look along the optical axis (traced, never written).
  r.bearings_.assign(n_tiles * kTile * kTile * 3, 0.0f);
  for (size_t i = 2 * kTile; i < r.bearings_.size(); i += 3 * kTile) {
    std::fill(r.bearings_.begin() + static_cast<long>(i),
              r.bearings_.begin() + static_cast<long>(i) + kTile, 1.0f);
  }
  r.sub_bearings_.resize(static_cast<size_t>(K.width) * K.height * 12);
  const float inf = std::numeric_limits<float>::infinity();
  r.tiles_.assign(n_tiles, TileInfo{inf, -inf, inf, -inf, false, 0.0f});
  auto bearing = [&](double u, double v, float* x, float* y, float* z, TileInfo* tile) -> bool {
    const auto b = cam.unproject(Eigen::Vector2d(u, v));
    if (!b) return false;
    *x = static_cast<float>(b->x());
    *y = static_cast<float>(b->y());
    *z = static_cast<float>(b->z());
    if (b->z() < kWideBearingZ) {
      tile->wide = true;
      return true;
    }
    const float nx = static_cast<float>(b->x() / b->z()), ny = static_cast<float>(b->y() / b->z());
    tile->x_min = std::min(tile->x_min, nx);
    tile->x_max = std::max(tile->x_max, nx);
    tile->y_min = std::min(tile->y_min, ny);
    tile->y_max = std::max(tile->y_max, ny);
    return true;
  };
  for (int y = 0; y < K.height; ++y) {
    for (int x = 0; x < K.width; ++x) {
      TileInfo& tile = r.tiles_[r.tileOf(x, y)];
      float* c = &r.bearings_[r.lutIndex(x, y)];
      bool ok = bearing(x, y, c, c + kTile, c + 2 * kTile, &tile);
      float* sub = &r.sub_bearings_[(static_cast<size_t>(y) * K.width + x) * 12];
      for (int s = 0; s < 4; ++s) {
        ok = ok && bearing(x + kSubOffset[s][0], y + kSubOffset[s][1], sub + 3 * s, sub + 3 * s + 1,
                           sub + 3 * s + 2, &tile);
      }
      if (!ok) {
        return makeError("renderer camera", "pixel (" + std::to_string(x) + ", " +
                                                std::to_string(y) + ") cannot be unprojected");
      }
    }
  }
  // Angular pixel size per tile from its centre pixel and the right neighbour.
  for (int ty = 0; ty < r.tiles_y_; ++ty) {
    for (int tx = 0; tx < r.tiles_x_; ++tx) {
      const int x = std::min(tx * kTile + kTile / 2, K.width - 2);
      const int y = std::min(ty * kTile + kTile / 2, K.height - 1);
      const float* a = &r.bearings_[r.lutIndex(x, y)];
      const float* b = &r.bearings_[r.lutIndex(x + 1, y)];
      const float dot = a[0] * b[0] + a[kTile] * b[kTile] + a[2 * kTile] * b[2 * kTile];
      r.tiles_[static_cast<size_t>(ty) * r.tiles_x_ + tx].pixel_angle =
          std::acos(std::min(1.0f, dot));
    }
  }
  return r;
}

std::vector<float> CameraRenderer::render(const RenderScene& scene, const Pose& pose) const {
  std::vector<float> out;
  accumulate(scene, pose, 1.0f, &out);
  return out;
}

void CameraRenderer::accumulate(const RenderScene& scene, const Pose& pose, float weight,
                                std::vector<float>* accum) const {
  const size_t n = static_cast<size_t>(width_) * height_;
  if (accum->size() != n) accum->assign(n, 0.0f);
  const Eigen::Matrix3d R_ItoG = pose.q_ItoG.normalized().toRotationMatrix();
  const Eigen::Matrix3d R_CtoG = R_ItoG * T_CtoI_.linear();
  const Eigen::Vector3d p_CinG = pose.p_IinG + R_ItoG * T_CtoI_.translation();
  Frame frame{};
  for (int a = 0; a < 3; ++a) {
    frame.o[a] = static_cast<float>(p_CinG[a]);
    for (int b = 0; b < 3; ++b) frame.R_CtoG[a][b] = static_cast<float>(R_CtoG(a, b));
  }

  // Cull obstacles per tile by their normalized-plane bounding rectangle (clipped at the near
  // plane): the candidate lists are tile-major in scratch_items_, delimited by begin.
  const size_t n_tiles = tiles_.size();
  std::vector<std::vector<int>> per_tile(n_tiles);
  for (size_t k = 0; k < scene.boxes.size(); ++k) {
    const RenderScene::Box& b = scene.boxes[k];
    Eigen::Vector3d c[8];
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d p_G((i & 1) ? b.max[0] : b.min[0], (i & 2) ? b.max[1] : b.min[1],
                                (i & 4) ? b.max[2] : b.min[2]);
      c[i] = R_CtoG.transpose() * (p_G - p_CinG);
    }
    double x_min = 1e30, x_max = -1e30, y_min = 1e30, y_max = -1e30;
    auto add = [&](const Eigen::Vector3d& p) {
      x_min = std::min(x_min, p.x() / p.z());
      x_max = std::max(x_max, p.x() / p.z());
      y_min = std::min(y_min, p.y() / p.z());
      y_max = std::max(y_max, p.y() / p.z());
    };
    for (int i = 0; i < 8; ++i) {
      if (c[i].z() >= kNearZ) add(c[i]);
      for (int bit = 1; bit < 8; bit <<= 1) {  // edges i -> i|bit crossing the near plane
        if ((i & bit) != 0) continue;
        const Eigen::Vector3d& p = c[i];
        const Eigen::Vector3d& q = c[i | bit];
        if ((p.z() >= kNearZ) != (q.z() >= kNearZ)) {
          add(p + (q - p) * ((kNearZ - p.z()) / (q.z() - p.z())));
        }
      }
    }
    if (x_min > x_max) continue;  // entirely behind the camera
    for (size_t t = 0; t < n_tiles; ++t) {
      const TileInfo& ti = tiles_[t];
      if (ti.wide ||
          (ti.x_min <= x_max && ti.x_max >= x_min && ti.y_min <= y_max && ti.y_max >= y_min)) {
        per_tile[t].push_back(static_cast<int>(k));
      }
    }
  }
  std::vector<int> begin(n_tiles + 1, 0);
  std::vector<int>& items = scratch_items_;
  items.clear();
  for (size_t t = 0; t < n_tiles; ++t) {
    begin[t + 1] = begin[t] + static_cast<int>(per_tile[t].size());
    items.insert(items.end(), per_tile[t].begin(), per_tile[t].end());
  }

  // Main pass: packets of 8 pixel centres along tile rows; remember the face each pixel sees.
  std::vector<int>& face = scratch_face_;
  std::vector<float>& radiance = scratch_radiance_;
  face.resize(n);
  radiance.resize(n);
  PacketHits hits;
  float rad[kPacket];
  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      const size_t t = static_cast<size_t>(ty) * tiles_x_ + tx;
      const int* cand = items.data() + begin[t];
      const int n_cand = begin[t + 1] - begin[t];
      for (int y = ty * kTile; y < std::min(height_, (ty + 1) * kTile); ++y) {
        const float* lut = &bearings_[lutIndex(tx * kTile, y)];
        for (int p = 0; p < kTile; p += kPacket) {
          const int x0 = tx * kTile + p;
          if (x0 >= width_) break;
          tracePacket(scene, frame, lut + p, lut + kTile + p, lut + 2 * kTile + p, cand, n_cand,
                      &hits, allow_avx2_);
          shadePacket(scene, frame, hits, tiles_[t].pixel_angle, allow_avx2_, rad);
          const int count = std::min(kPacket, width_ - x0);
          const size_t i0 = static_cast<size_t>(y) * width_ + x0;
          for (int i = 0; i < count; ++i) {
            face[i0 + i] = hits.face[i];
            radiance[i0 + i] = rad[i];
          }
        }
      }
    }
  }

  // Edge pass: pixels whose face differs from a 4-neighbour's are re-rendered from 2×2 sub-pixel
  // rays, two pixels (8 rays) per packet, tile by tile so that a packet shares candidates.
  auto isEdge = [&](int x, int y) {
    const size_t i = static_cast<size_t>(y) * width_ + x;
    return (x > 0 && face[i - 1] != face[i]) || (x + 1 < width_ && face[i + 1] != face[i]) ||
           (y > 0 && face[i - width_] != face[i]) ||
           (y + 1 < height_ && face[i + width_] != face[i]);
  };
  std::vector<size_t> edge_pixels;
  for (size_t t = 0; t < n_tiles; ++t) {
    const int tx = static_cast<int>(t % tiles_x_), ty = static_cast<int>(t / tiles_x_);
    edge_pixels.clear();
    for (int y = ty * kTile; y < std::min(height_, (ty + 1) * kTile); ++y) {
      for (int x = tx * kTile; x < std::min(width_, (tx + 1) * kTile); ++x) {
        if (isEdge(x, y)) edge_pixels.push_back(static_cast<size_t>(y) * width_ + x);
      }
    }
    for (size_t e = 0; e < edge_pixels.size(); e += 2) {
      const size_t pix[2] = {edge_pixels[e], edge_pixels[std::min(e + 1, edge_pixels.size() - 1)]};
      float bx[kPacket], by[kPacket], bz[kPacket];
      for (int lane = 0; lane < kPacket; ++lane) {
        const float* sub = &sub_bearings_[pix[lane / 4] * 12 + 3 * (lane % 4)];
        bx[lane] = sub[0];
        by[lane] = sub[1];
        bz[lane] = sub[2];
      }
      tracePacket(scene, frame, bx, by, bz, items.data() + begin[t], begin[t + 1] - begin[t], &hits,
                  allow_avx2_);
      shadePacket(scene, frame, hits, 0.5f * tiles_[t].pixel_angle, allow_avx2_, rad);
      for (int j = 0; j < 2; ++j) {
        radiance[pix[j]] =
            0.25f * ((rad[4 * j] + rad[4 * j + 1]) + (rad[4 * j + 2] + rad[4 * j + 3]));
      }
    }
  }
  float* out = accum->data();
  for (size_t i = 0; i < n; ++i) out[i] += weight * radiance[i];
}

}  // namespace dsvio::sim
