// The simulated world the cameras see: a closed room (floor, ceiling, four walls) around a
// trajectory's bounding box, plus axis-aligned obstacles (pillars, crates, hanging boxes) for depth
// variation, placed by a seeded RNG so that none comes within a clearance of the path. Every
// surface carries its own procedural texture (texture.hpp). Tests may add flat disc markers at
// known positions and switch textures off to measure where points appear in the images.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/status.hpp"

namespace dsvio::sim {

// Axis-aligned box [min_inG, max_inG] in the global frame G.
struct AlignedBox {
  Eigen::Vector3d min_inG = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_inG = Eigen::Vector3d::Zero();
};

// A flat disc of uniform albedo (a test target with a known centre).
struct DiscMarker {
  Eigen::Vector3d centre_inG = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_inG = Eigen::Vector3d::UnitZ();  // unit
  double radius_m = 0.05;
  float albedo = 1.0f;
};

struct Scene {
  AlignedBox room;                  // seen from inside; the cameras must stay inside it
  std::vector<AlignedBox> boxes;    // solid obstacles seen from outside
  std::vector<DiscMarker> markers;  // drawn with the same depth test as everything else
  std::uint64_t texture_seed = 0;   // each face of room and boxes gets a texture derived from it
  bool textured = true;             // false: every face has flat_albedo (marker tests)
  float flat_albedo = 0.2f;
};

struct SceneConfig {
  double margin_m = 2.5;           // room walls this far beyond the path's bounding box
  double floor_margin_m = -1.0;    // floor this far below the path (< 0: margin_m)
  double ceiling_margin_m = -1.0;  // ceiling this far above the path (< 0: margin_m)
  double clearance_m = 1.0;        // obstacles at least this far from the path
  double obstacles_per_m2 = 0.12;  // of floor area
  int min_obstacles = 4;
  int max_obstacles = 40;
  std::uint64_t seed = 0;
};

// Builds the scene around path positions p_IinG, which must be sampled densely: the clearance test
// checks every sample and adds half the largest gap between consecutive samples. Errors on an empty
// or non-finite path.
Expected<Scene> buildScene(const std::vector<Eigen::Vector3d>& path_inG, const SceneConfig& config);

// Euclidean distance from p to the box (0 inside).
double distanceToBox(const AlignedBox& box, const Eigen::Vector3d& p_inG);

// Smallest distance from any of the points to any obstacle of the scene (infinity without boxes).
double minObstacleDistance(const Scene& scene, const std::vector<Eigen::Vector3d>& points_inG);

}  // namespace dsvio::sim
