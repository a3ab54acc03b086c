#include "sim/scene_look.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "sim/texture.hpp"

namespace dsvio::sim {
namespace {

constexpr double kFloorMargin_m = 1.2;
constexpr double kCeilingMargin_m = 6.0;
constexpr int kAttemptsPerLamp = 40;

double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return lo + (hi - lo) * u;
}

// A fluorescent tube under the ceiling or a window pane high on a wall.
AlignedBox randomLamp(std::mt19937_64& rng, const AlignedBox& room) {
  AlignedBox b;
  const Eigen::Vector3d lo = room.min_inG, hi = room.max_inG;
  if (uniform(rng, 0.0, 1.0) < 0.6) {
    const bool along_x = uniform(rng, 0.0, 1.0) < 0.5;
    const double len = uniform(rng, 0.8, 1.6), wid = 0.12;
    const double sx = along_x ? len : wid, sy = along_x ? wid : len;
    const double x = uniform(rng, lo.x() + 1.0, hi.x() - 1.0);
    const double y = uniform(rng, lo.y() + 1.0, hi.y() - 1.0);
    const double z = hi.z() - uniform(rng, 0.3, 1.5);
    b.min_inG = Eigen::Vector3d(x - 0.5 * sx, y - 0.5 * sy, z - 0.06);
    b.max_inG = Eigen::Vector3d(x + 0.5 * sx, y + 0.5 * sy, z);
  } else {
    const int wall = static_cast<int>(uniform(rng, 0.0, 4.0));  // -x, +x, -y, +y
    const int axis = wall / 2;
    const int other = 1 - axis;
    const double w = uniform(rng, 0.8, 2.0), h = uniform(rng, 0.6, 1.5), depth = 0.05;
    const double c = uniform(rng, lo[other] + 0.5 * w + 0.3, hi[other] - 0.5 * w - 0.3);
    const double z = uniform(rng, hi.z() - 3.0, hi.z() - 0.3 - h);
    const double face = wall % 2 == 0 ? lo[axis] : hi[axis] - depth;
    b.min_inG[axis] = face;
    b.max_inG[axis] = face + depth;
    b.min_inG[other] = c - 0.5 * w;
    b.max_inG[other] = c + 0.5 * w;
    b.min_inG.z() = z;
    b.max_inG.z() = z + h;
  }
  return b;
}

}  // namespace

SceneConfig hallSceneConfig(const SceneConfig& base, const SceneLook& look) {
  SceneConfig c = base;
  c.margin_m = look.room_margin_m;
  c.floor_margin_m = kFloorMargin_m;
  c.ceiling_margin_m = kCeilingMargin_m;
  c.obstacles_per_m2 = look.obstacles_per_m2;
  c.max_obstacles = look.max_obstacles;
  return c;
}

SurfaceTexture makeHallTexture(std::uint64_t seed, const SceneLook& look) {
  SurfaceTexture t = makeSurfaceTexture(seed);
  const std::uint64_t h = hashCell(seed, 0, 0, 21);
  // Dark surfaces are common in a hall (machines, shadowed floor), bright ones rarer.
  const float u = hashUnit(h, 0);
  t.base_grey = 0.06f + 0.8f * u * u;
  t.quiet_prob = static_cast<float>(look.quiet_prob);
  t.quiet_contrast = static_cast<float>(look.quiet_contrast);
  if (hashUnit(h, 24) < look.repeated_prob) t.cell_mask[hashUnit(h, 40) < 0.5f ? 2 : 3] = 0u;
  return t;
}

std::vector<AlignedBox> placeLamps(const Scene& scene, const std::vector<Eigen::Vector3d>& path,
                                   double clearance_m, const SceneLook& look, std::uint64_t seed) {
  std::vector<AlignedBox> lamps;
  std::mt19937_64 rng(seed ^ 0x1A3F5C7E9B2D4F60ull);
  for (int attempt = 0; attempt < look.lamps * kAttemptsPerLamp &&
                        static_cast<int>(lamps.size()) < look.lamps;
       ++attempt) {
    const AlignedBox lamp = randomLamp(rng, scene.room);
    bool clear = true;
    for (const auto& p : path) {
      if (distanceToBox(lamp, p) < clearance_m) {
        clear = false;
        break;
      }
    }
    if (clear) lamps.push_back(lamp);
  }
  return lamps;
}

RenderScene compileHallScene(const Scene& scene, const std::vector<AlignedBox>& lamps,
                             const SceneLook& look) {
  Scene with_lamps = scene;
  with_lamps.boxes.insert(with_lamps.boxes.end(), lamps.begin(), lamps.end());
  RenderScene rs = compileScene(with_lamps);
  const size_t lamp_faces_from = 6 * (1 + scene.boxes.size());
  for (size_t f = 0; f < rs.textures.size(); ++f) {
    const std::uint64_t seed = hashCell(scene.texture_seed, static_cast<int>(f), 0, 3);
    if (f >= lamp_faces_from) {
      rs.light[f] = static_cast<float>(look.lamp_radiance);
      continue;  // the texture under a saturating light does not matter
    }
    rs.textures[f] = makeHallTexture(seed, look);
    // Each surface its own light level (shadowed, lit), on top of the directional term.
    const float u = hashUnit(hashCell(seed, 1, 0, 23), 0);
    rs.light[f] *= static_cast<float>(look.light_min + (look.light_max - look.light_min) * u);
  }
  return rs;
}

}  // namespace dsvio::sim
