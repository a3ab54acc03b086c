#include "sim/scene_look.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "sim/texture.hpp"

namespace dsvio::sim {
namespace {

// A recorded flight starts standing on the floor or a platform: the lowest point of a replayed
// path is a take-off spot, a leg's length above a surface (the real MH_01 clip looks down at a
// pallet from there). Synthetic profiles may dip anywhere mid-flight: the floor stays lower.
constexpr double kReplayFloorMargin_m = 0.3;
constexpr double kFloorMargin_m = 1.2;
constexpr double kCeilingMargin_m = 6.0;
constexpr int kAttemptsPerLamp = 40;  // per wanted railing, pipe or lamp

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

// A railing along x or y standing on the floor: posts every 0.4-1 m and a top and a middle rail.
std::vector<AlignedBox> randomRailing(std::mt19937_64& rng, const AlignedBox& room) {
  const Eigen::Vector3d lo = room.min_inG, hi = room.max_inG;
  const int axis = uniform(rng, 0.0, 1.0) < 0.5 ? 0 : 1, other = 1 - axis;
  const double len = uniform(rng, 2.0, 6.0), height = uniform(rng, 0.9, 1.2);
  // Every third one a fence or grating: bars a hand apart, a field of occlusion corners.
  const bool fence = uniform(rng, 0.0, 1.0) < 0.35;
  const double bar = uniform(rng, 0.02, 0.05);
  const double spacing = fence ? uniform(rng, 0.1, 0.25) : uniform(rng, 0.4, 1.0);
  const double start = uniform(rng, lo[axis] + 0.3, std::max(lo[axis] + 0.3, hi[axis] - 0.3 - len));
  const double at = uniform(rng, lo[other] + 0.5, hi[other] - 0.5);
  // Some railings stand on a raised platform edge (EuRoC's machine hall has many levels).
  const double base = lo.z() + (uniform(rng, 0.0, 1.0) < 0.4 ? uniform(rng, 0.5, 2.0) : 0.0);
  std::vector<AlignedBox> parts;
  auto add = [&](double a0, double a1, double z0, double z1, double thick) {
    AlignedBox b;
    b.min_inG[axis] = a0;
    b.max_inG[axis] = a1;
    b.min_inG[other] = at - 0.5 * thick;
    b.max_inG[other] = at + 0.5 * thick;
    b.min_inG.z() = z0;
    b.max_inG.z() = z1;
    parts.push_back(b);
  };
  for (double a = start; a <= start + len + 1e-9; a += spacing)
    add(a, a + bar, base, base + height, bar);
  add(start, start + len + bar, base + height - bar, base + height, bar);
  add(start, start + len + bar, base + 0.5 * height - 0.5 * bar, base + 0.5 * height + 0.5 * bar,
      bar);
  return parts;
}

// A horizontal pipe (square section) high in the hall.
AlignedBox randomPipe(std::mt19937_64& rng, const AlignedBox& room) {
  const Eigen::Vector3d lo = room.min_inG, hi = room.max_inG;
  const int axis = uniform(rng, 0.0, 1.0) < 0.5 ? 0 : 1, other = 1 - axis;
  const double len = uniform(rng, 4.0, hi[axis] - lo[axis]), d = uniform(rng, 0.12, 0.5);
  const double start = uniform(rng, lo[axis], hi[axis] - len);
  const double at = uniform(rng, lo[other] + 0.5, hi[other] - 0.5);
  const double z = uniform(rng, lo.z() + 2.5, hi.z() - 0.5);
  AlignedBox b;
  b.min_inG[axis] = start;
  b.max_inG[axis] = start + len;
  b.min_inG[other] = at - 0.5 * d;
  b.max_inG[other] = at + 0.5 * d;
  b.min_inG.z() = z - d;
  b.max_inG.z() = z;
  return b;
}

bool clearOfPath(const std::vector<AlignedBox>& parts, const std::vector<Eigen::Vector3d>& path,
                 double clearance_m) {
  for (const auto& b : parts) {
    for (const auto& p : path) {
      if (distanceToBox(b, p) < clearance_m) return false;
    }
  }
  return true;
}

}  // namespace

SceneConfig hallSceneConfig(const SceneConfig& base, const SceneLook& look, bool replay) {
  SceneConfig c = base;
  c.margin_m = look.room_margin_m;
  c.floor_margin_m = replay ? kReplayFloorMargin_m : kFloorMargin_m;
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

HallExtras placeHallExtras(const Scene& scene, const std::vector<Eigen::Vector3d>& path,
                           double clearance_m, const SceneLook& look, std::uint64_t seed) {
  HallExtras extras;
  std::mt19937_64 rng(seed ^ 0x1A3F5C7E9B2D4F60ull);
  auto place = [&](int wanted, auto make, std::vector<AlignedBox>* out) {
    int placed = 0;
    for (int attempt = 0; attempt < wanted * kAttemptsPerLamp && placed < wanted; ++attempt) {
      const std::vector<AlignedBox> parts = make();
      if (!clearOfPath(parts, path, clearance_m)) continue;
      out->insert(out->end(), parts.begin(), parts.end());
      ++placed;
    }
  };
  place(
      look.railings, [&] { return randomRailing(rng, scene.room); }, &extras.structures);
  place(
      look.pipes, [&] { return std::vector<AlignedBox>{randomPipe(rng, scene.room)}; },
      &extras.structures);
  place(
      look.lamps, [&] { return std::vector<AlignedBox>{randomLamp(rng, scene.room)}; },
      &extras.lamps);
  return extras;
}

RenderScene compileHallScene(const Scene& scene, const HallExtras& extras, const SceneLook& look) {
  Scene all = scene;
  all.boxes.insert(all.boxes.end(), extras.structures.begin(), extras.structures.end());
  all.boxes.insert(all.boxes.end(), extras.lamps.begin(), extras.lamps.end());
  RenderScene rs = compileScene(all);
  const size_t lamp_faces_from = 6 * (1 + scene.boxes.size() + extras.structures.size());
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
  // Relief: pallets, gratings and floor plates over shadowed recesses on some of the surfaces.
  rs.relief.assign(rs.textures.size(), Relief{});
  for (size_t f = 0; f < lamp_faces_from; ++f) {
    const std::uint64_t h = hashCell(scene.texture_seed, static_cast<int>(f), 0, 31);
    if (hashUnit(h, 0) >= look.relief_face_prob) continue;
    Relief& r = rs.relief[f];
    auto in = [&](int bit, double lo, double hi) {
      return static_cast<float>(lo + (hi - lo) * hashUnit(h, bit));
    };
    r.depth_m = in(8, look.relief_depth_min_m, look.relief_depth_max_m);
    // Log-uniform period: fine gratings as often as pallet slats.
    r.period_m = static_cast<float>(
        look.relief_period_min_m *
        std::pow(look.relief_period_max_m / look.relief_period_min_m, hashUnit(h, 16)));
    r.fill = in(24, 0.55, 0.85);
    r.holes = hashUnit(h, 32) < look.relief_holes_prob;
    r.deep_light = recessLight(r);
    r.deep = makeHallTexture(hashCell(h, 1, 0, 33), look);
    r.region_m = static_cast<float>(look.relief_region_m);
    r.region_prob = static_cast<float>(look.relief_region_prob);
    r.region_key = static_cast<std::uint32_t>(hashCell(h, 2, 0, 35) >> 32);
  }
  // Metal sheen: some surfaces reflect the key light, so their look changes with the viewpoint.
  rs.specular.assign(rs.textures.size(), 0.0f);
  for (size_t f = 0; f < lamp_faces_from; ++f) {
    const std::uint64_t h = hashCell(scene.texture_seed, static_cast<int>(f), 0, 29);
    if (hashUnit(h, 0) < look.sheen_prob) {
      rs.specular[f] = static_cast<float>(look.sheen_max * (0.3 + 0.7 * hashUnit(h, 24)));
    }
  }
  const Eigen::Vector3d key =
      extras.lamps.empty() ? Eigen::Vector3d(0.5 * (scene.room.min_inG + scene.room.max_inG).x(),
                                             0.5 * (scene.room.min_inG + scene.room.max_inG).y(),
                                             scene.room.max_inG.z() - 0.5)
                           : 0.5 * (extras.lamps.front().min_inG + extras.lamps.front().max_inG);
  for (int a = 0; a < 3; ++a) rs.key_light[a] = static_cast<float>(key[a]);
  return rs;
}

}  // namespace dsvio::sim
