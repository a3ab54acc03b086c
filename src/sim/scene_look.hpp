// The scene half of the realistic look (look.hpp): a machine-hall-like world around the path.
// - a large room (far walls, a high ceiling, the floor close below the path) with obstacles of
//   the usual kinds (scene.hpp) at a lower density, so depths range from about 1 m to 15 m;
// - textures (texture.hpp) whose 1 m cells are mostly quiet (almost no fine texture) with a few
//   busy ones, some surfaces with a repeated pattern, and surface brightness over a wide range;
// - light that differs from surface to surface, and lamps: thin boxes under the ceiling and
//   window panes high on the walls, far brighter than any surface, that saturate.
// Everything is drawn from the seed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/look.hpp"
#include "sim/renderer.hpp"
#include "sim/scene.hpp"

namespace dsvio::sim {

// The scene configuration of the realistic look (room size, obstacle density), seed kept; a
// replay's floor is just below its path's lowest point (its take-off spot).
SceneConfig hallSceneConfig(const SceneConfig& base, const SceneLook& look, bool replay = false);

// Texture of one surface in the realistic look.
SurfaceTexture makeHallTexture(std::uint64_t seed, const SceneLook& look);

// What the hall adds to a scene: thin structures (railings with posts and rails, pipes under the
// ceiling), whose edges in front of farther surfaces make the occlusion corners real images are
// full of, and lamps.
struct HallExtras {
  std::vector<AlignedBox> structures;
  std::vector<AlignedBox> lamps;
};

// Railings, pipes and lamps for the scene: none within clearance_m of a path position.
HallExtras placeHallExtras(const Scene& scene, const std::vector<Eigen::Vector3d>& path_inG,
                           double clearance_m, const SceneLook& look, std::uint64_t seed);

// compileScene() with hall textures and lights, and the extras as extra boxes (lamps bright).
RenderScene compileHallScene(const Scene& scene, const HallExtras& extras, const SceneLook& look);

}  // namespace dsvio::sim
