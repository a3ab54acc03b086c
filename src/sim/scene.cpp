#include "sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace dsvio::sim {
namespace {

constexpr double kMinRoomHalfExtent_m = 1.5;  // a hovering path still gets a room to look at
constexpr double kWallInset_m = 0.2;          // obstacles keep off the walls
constexpr int kAttemptsPerObstacle = 60;

double uniform(std::mt19937_64& rng, double lo, double hi) {
  // Explicit arithmetic (not std::uniform_real_distribution) so the scene is identical with every
  // standard library.
  const double u = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return lo + (hi - lo) * u;
}

// One random obstacle standing in the room's footprint.
AlignedBox randomObstacle(std::mt19937_64& rng, const AlignedBox& room) {
  const double floor_z = room.min_inG.z(), ceil_z = room.max_inG.z();
  const double kind = uniform(rng, 0.0, 1.0);
  double sx, sy, z0, z1;
  if (kind < 0.4) {  // pillar, floor to ceiling
    sx = uniform(rng, 0.3, 0.8);
    sy = uniform(rng, 0.3, 0.8);
    z0 = floor_z;
    z1 = ceil_z;
  } else if (kind < 0.85) {  // crate on the floor
    sx = uniform(rng, 0.5, 2.0);
    sy = uniform(rng, 0.5, 2.0);
    z0 = floor_z;
    z1 = floor_z + uniform(rng, 0.4, 2.5);
  } else {  // box hanging from the ceiling
    sx = uniform(rng, 0.5, 2.5);
    sy = uniform(rng, 0.5, 2.5);
    z1 = ceil_z;
    z0 = ceil_z - uniform(rng, 0.3, 1.2);
  }
  const double x = uniform(rng, room.min_inG.x() + kWallInset_m + 0.5 * sx,
                           room.max_inG.x() - kWallInset_m - 0.5 * sx);
  const double y = uniform(rng, room.min_inG.y() + kWallInset_m + 0.5 * sy,
                           room.max_inG.y() - kWallInset_m - 0.5 * sy);
  AlignedBox b;
  b.min_inG = Eigen::Vector3d(x - 0.5 * sx, y - 0.5 * sy, std::max(z0, floor_z));
  b.max_inG = Eigen::Vector3d(x + 0.5 * sx, y + 0.5 * sy, std::min(z1, ceil_z));
  return b;
}

}  // namespace

double distanceToBox(const AlignedBox& box, const Eigen::Vector3d& p) {
  const Eigen::Vector3d outside =
      (box.min_inG - p).cwiseMax(p - box.max_inG).cwiseMax(Eigen::Vector3d::Zero());
  return outside.norm();
}

double minObstacleDistance(const Scene& scene, const std::vector<Eigen::Vector3d>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& b : scene.boxes) {
    for (const auto& p : points) best = std::min(best, distanceToBox(b, p));
  }
  return best;
}

Expected<Scene> buildScene(const std::vector<Eigen::Vector3d>& path, const SceneConfig& config) {
  if (path.empty()) return makeError("scene", "the path has no positions");
  Eigen::Vector3d lo = path.front(), hi = path.front();
  double max_gap = 0.0;
  for (size_t i = 0; i < path.size(); ++i) {
    if (!path[i].allFinite()) {
      return makeError("scene", "path position " + std::to_string(i) + " is not finite");
    }
    lo = lo.cwiseMin(path[i]);
    hi = hi.cwiseMax(path[i]);
    if (i > 0) max_gap = std::max(max_gap, (path[i] - path[i - 1]).norm());
  }
  if (!(config.margin_m > config.clearance_m) || !(config.clearance_m >= 0.0)) {
    return makeError("scene", "the wall margin must exceed the obstacle clearance");
  }

  Scene scene;
  scene.texture_seed = config.seed;
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const Eigen::Vector3d half =
      (0.5 * (hi - lo)).array().max(kMinRoomHalfExtent_m - config.margin_m).matrix() +
      Eigen::Vector3d::Constant(config.margin_m);
  scene.room.min_inG = centre - half;
  scene.room.max_inG = centre + half;
  if (config.floor_margin_m >= 0.0) scene.room.min_inG.z() = lo.z() - config.floor_margin_m;
  if (config.ceiling_margin_m >= 0.0) scene.room.max_inG.z() = hi.z() + config.ceiling_margin_m;

  // Obstacles: seeded rejection sampling against every path sample.
  const double clearance = config.clearance_m + 0.5 * max_gap;
  const double floor_area = 4.0 * half.x() * half.y();
  const int wanted = std::clamp(static_cast<int>(std::lround(floor_area * config.obstacles_per_m2)),
                                config.min_obstacles, config.max_obstacles);
  std::mt19937_64 rng(config.seed ^ 0x5CE4E5B9C0FFEEull);
  for (int attempt = 0;
       attempt < wanted * kAttemptsPerObstacle && static_cast<int>(scene.boxes.size()) < wanted;
       ++attempt) {
    const AlignedBox box = randomObstacle(rng, scene.room);
    bool clear = true;
    for (const auto& p : path) {
      if (distanceToBox(box, p) < clearance) {
        clear = false;
        break;
      }
    }
    if (clear) scene.boxes.push_back(box);
  }
  return scene;
}

}  // namespace dsvio::sim
