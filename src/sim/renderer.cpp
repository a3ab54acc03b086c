#include "sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace dsvio::sim {
namespace {

constexpr int kTile = 16;
constexpr float kNearZ = 0.02f;        // near plane for culling obstacles [m]
constexpr float kWideBearingZ = 0.1f;  // rays this far off-axis disable culling of their tile
constexpr float kTinyDir = 1e-12f;
constexpr float kSubOffset[4][2] = {
    {-0.25f, -0.25f}, {0.25f, -0.25f}, {-0.25f, 0.25f}, {0.25f, 0.25f}};

struct Ray {
  float o[3];
  float d[3];
  float inv[3];
};

struct Hit {
  float t;
  int face;  // texture/light face index, or -1 - disc index for a disc
  int axis;  // normal axis of a box/room face
};

// The candidate lists of one frame: obstacles whose image may overlap each tile.
struct TileLists {
  std::vector<int> begin;  // tiles + 1 offsets into items
  std::vector<int> items;
};

inline Hit trace(const RenderScene& s, const Ray& r, const int* cand, int n_cand) {
  Hit hit{std::numeric_limits<float>::infinity(), 0, 0};
  // Room seen from inside: the ray leaves through the wall it heads towards on each axis.
  for (int a = 0; a < 3; ++a) {
    const bool up = r.d[a] > 0.0f;
    const float t = ((up ? s.room.max[a] : s.room.min[a]) - r.o[a]) * r.inv[a];
    if (t < hit.t) hit = Hit{t, 2 * a + (up ? 1 : 0), a};
  }
  for (int k = 0; k < n_cand; ++k) {
    const RenderScene::Box& b = s.boxes[static_cast<size_t>(cand[k])];
    float t_near = -std::numeric_limits<float>::infinity(), t_far = hit.t;
    int axis = 0;
    for (int a = 0; a < 3; ++a) {
      const float t1 = (b.min[a] - r.o[a]) * r.inv[a];
      const float t2 = (b.max[a] - r.o[a]) * r.inv[a];
      const float lo = std::min(t1, t2), hi = std::max(t1, t2);
      if (lo > t_near) {
        t_near = lo;
        axis = a;
      }
      t_far = std::min(t_far, hi);
    }
    if (t_near <= t_far && t_near > 0.0f && t_near < hit.t) {
      // Entering through the min face when moving up the axis.
      hit = Hit{t_near, 6 + 6 * cand[k] + 2 * axis + (r.d[axis] > 0.0f ? 0 : 1), axis};
    }
  }
  for (size_t k = 0; k < s.discs.size(); ++k) {
    const RenderScene::Disc& c = s.discs[k];
    const float denom = r.d[0] * c.normal[0] + r.d[1] * c.normal[1] + r.d[2] * c.normal[2];
    if (std::abs(denom) < 1e-9f) continue;
    const float t = ((c.centre[0] - r.o[0]) * c.normal[0] + (c.centre[1] - r.o[1]) * c.normal[1] +
                     (c.centre[2] - r.o[2]) * c.normal[2]) /
                    denom;
    if (!(t > 0.0f && t < hit.t)) continue;
    float d2 = 0.0f;
    for (int a = 0; a < 3; ++a) {
      const float e = r.o[a] + t * r.d[a] - c.centre[a];
      d2 += e * e;
    }
    if (d2 <= c.radius2) hit = Hit{t, -1 - static_cast<int>(k), 0};
  }
  return hit;
}

// Radiance of the hit; footprint_angle is the angular size of the sample's area [rad].
inline float shade(const RenderScene& s, const Ray& r, const Hit& hit, float footprint_angle,
                   TextureSampler* sampler) {
  if (hit.face < 0) return s.discs[static_cast<size_t>(-1 - hit.face)].albedo;
  const float light = s.light[static_cast<size_t>(hit.face)];
  if (!s.textured) return s.flat_albedo * light;
  const int a = hit.axis, ua = (a + 1) % 3, va = (a + 2) % 3;
  const float u = r.o[ua] + hit.t * r.d[ua];
  const float v = r.o[va] + hit.t * r.d[va];
  // Isotropic footprint: geometric mean of the two axes of the projected pixel.
  const float cos_incidence = std::max(std::abs(r.d[a]), 0.05f);
  const float footprint = hit.t * footprint_angle / std::sqrt(cos_incidence);
  return light * sampler->albedo(s.textures[static_cast<size_t>(hit.face)], u, v, footprint);
}

inline Ray makeRay(const Eigen::Matrix3f& R_CtoG, const Eigen::Vector3f& o, float bx, float by,
                   float bz) {
  Ray r;
  for (int a = 0; a < 3; ++a) {
    r.o[a] = o[a];
    float d = R_CtoG(a, 0) * bx + R_CtoG(a, 1) * by + R_CtoG(a, 2) * bz;
    if (std::abs(d) < kTinyDir) d = kTinyDir;  // keeps 1/d finite and its sign meaningful
    r.d[a] = d;
    r.inv[a] = 1.0f / d;
  }
  return r;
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
    const double cos_light = sign * to_light[axis];
    rs.light.push_back(static_cast<float>(0.6 + 0.4 * std::max(0.0, cos_light)));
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
  const size_t n_lut = static_cast<size_t>(r.tiles_x_) * r.tiles_y_ * kTile * kTile;
  r.bearings_.resize(n_lut);
  r.sub_bearings_.resize(4 * n_lut);
  TileInfo empty{std::numeric_limits<float>::infinity(),
                 -std::numeric_limits<float>::infinity(),
                 std::numeric_limits<float>::infinity(),
                 -std::numeric_limits<float>::infinity(),
                 false,
                 0.0f};
  r.tiles_.assign(static_cast<size_t>(r.tiles_x_) * r.tiles_y_, empty);
  auto bearing = [&](double u, double v, Vec3f* out, TileInfo* tile) -> bool {
    const auto b = cam.unproject(Eigen::Vector2d(u, v));
    if (!b) return false;
    *out =
        Vec3f{static_cast<float>(b->x()), static_cast<float>(b->y()), static_cast<float>(b->z())};
    if (b->z() < kWideBearingZ) {
      tile->wide = true;
      return true;
    }
    const float x = static_cast<float>(b->x() / b->z()), y = static_cast<float>(b->y() / b->z());
    tile->x_min = std::min(tile->x_min, x);
    tile->x_max = std::max(tile->x_max, x);
    tile->y_min = std::min(tile->y_min, y);
    tile->y_max = std::max(tile->y_max, y);
    return true;
  };
  for (int y = 0; y < K.height; ++y) {
    for (int x = 0; x < K.width; ++x) {
      const size_t i = r.lutIndex(x, y);
      TileInfo& tile = r.tiles_[static_cast<size_t>(y / kTile) * r.tiles_x_ + x / kTile];
      bool ok = bearing(x, y, &r.bearings_[i], &tile);
      for (int s = 0; s < 4; ++s) {
        ok = ok && bearing(x + kSubOffset[s][0], y + kSubOffset[s][1], &r.sub_bearings_[4 * i + s],
                           &tile);
      }
      if (!ok) {
        return makeError("renderer camera", "pixel (" + std::to_string(x) + ", " +
                                                std::to_string(y) + ") cannot be unprojected");
      }
    }
  }
  // Angular pixel size per tile from the centre pixel and its right neighbour.
  for (int ty = 0; ty < r.tiles_y_; ++ty) {
    for (int tx = 0; tx < r.tiles_x_; ++tx) {
      const int x = std::min(tx * kTile + kTile / 2, K.width - 2);
      const int y = std::min(ty * kTile + kTile / 2, K.height - 1);
      const Vec3f& a = r.bearings_[r.lutIndex(x, y)];
      const Vec3f& b = r.bearings_[r.lutIndex(x + 1, y)];
      const float dot = a.x * b.x + a.y * b.y + a.z * b.z;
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
  const Eigen::Matrix3d R_CtoG_d = R_ItoG * T_CtoI_.linear();
  const Eigen::Vector3d p_CinG_d = pose.p_IinG + R_ItoG * T_CtoI_.translation();
  const Eigen::Matrix3f R_CtoG = R_CtoG_d.cast<float>();
  const Eigen::Vector3f p_CinG = p_CinG_d.cast<float>();

  // Cull obstacles per tile by their normalized-plane bounding rectangle (clipped at the near
  // plane).
  TileLists lists;
  const size_t n_tiles = tiles_.size();
  std::vector<std::vector<int>> per_tile(n_tiles);
  for (size_t k = 0; k < scene.boxes.size(); ++k) {
    const RenderScene::Box& b = scene.boxes[k];
    Eigen::Vector3d c[8];
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d p_G((i & 1) ? b.max[0] : b.min[0], (i & 2) ? b.max[1] : b.min[1],
                                (i & 4) ? b.max[2] : b.min[2]);
      c[i] = R_CtoG_d.transpose() * (p_G - p_CinG_d);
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
  lists.begin.assign(n_tiles + 1, 0);
  for (size_t t = 0; t < n_tiles; ++t) {
    lists.begin[t + 1] = lists.begin[t] + static_cast<int>(per_tile[t].size());
    lists.items.insert(lists.items.end(), per_tile[t].begin(), per_tile[t].end());
  }

  // Main pass: one ray per pixel centre; remember which face each pixel sees.
  TextureSampler sampler;
  // Per-frame buffers live in the renderer so that frames do not page-fault fresh memory.
  std::vector<int>& face = scratch_face_;
  std::vector<float>& radiance = scratch_radiance_;
  std::vector<std::uint8_t>& edge = scratch_edge_;
  face.resize(n);
  radiance.resize(n);
  edge.assign(n, 0);
  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      const size_t t = static_cast<size_t>(ty) * tiles_x_ + tx;
      const int* cand = lists.items.data() + lists.begin[t];
      const int n_cand = lists.begin[t + 1] - lists.begin[t];
      const float angle = tiles_[t].pixel_angle;
      for (int y = ty * kTile; y < std::min(height_, (ty + 1) * kTile); ++y) {
        size_t lut = lutIndex(tx * kTile, y);
        for (int x = tx * kTile; x < std::min(width_, (tx + 1) * kTile); ++x) {
          const size_t i = static_cast<size_t>(y) * width_ + x;
          const Vec3f& b = bearings_[lut++];
          const Ray ray = makeRay(R_CtoG, p_CinG, b.x, b.y, b.z);
          const Hit hit = trace(scene, ray, cand, n_cand);
          face[i] = hit.face;
          radiance[i] = shade(scene, ray, hit, angle, &sampler);
        }
      }
    }
  }

  // Edge pass: pixels whose face differs from a 4-neighbour's get 2×2 supersampling.
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const size_t i = static_cast<size_t>(y) * width_ + x;
      if (x + 1 < width_ && face[i] != face[i + 1]) edge[i] = edge[i + 1] = 1;
      if (y + 1 < height_ && face[i] != face[i + width_]) edge[i] = edge[i + width_] = 1;
    }
  }
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const size_t i = static_cast<size_t>(y) * width_ + x;
      if (!edge[i]) continue;
      const size_t t = static_cast<size_t>(y / kTile) * tiles_x_ + x / kTile;
      const int* cand = lists.items.data() + lists.begin[t];
      const int n_cand = lists.begin[t + 1] - lists.begin[t];
      const float angle = 0.5f * tiles_[t].pixel_angle;
      float sum = 0.0f;
      for (int s = 0; s < 4; ++s) {
        const Vec3f& b = sub_bearings_[4 * lutIndex(x, y) + s];
        const Ray ray = makeRay(R_CtoG, p_CinG, b.x, b.y, b.z);
        sum += shade(scene, ray, trace(scene, ray, cand, n_cand), angle, &sampler);
      }
      radiance[i] = 0.25f * sum;
    }
  }
  float* out = accum->data();
  for (size_t i = 0; i < n; ++i) out[i] += weight * radiance[i];
}

}  // namespace dsvio::sim
