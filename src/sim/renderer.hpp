// Ray-cast rendering of a Scene into one camera. Each camera precomputes the unit bearing of every
// pixel centre (and of 2×2 sub-pixel positions) with CameraModel::unproject, so the rendered
// distortion is exactly the model's. A frame casts one ray per pixel, finds the nearest surface
// (room walls by their exit plane, obstacles by the slab test, after culling obstacles per 16×16
// tile), and shades it with the surface's analytically filtered texture; pixels on a geometric edge
// (the hit surface differs from a neighbour's) are re-rendered with 2×2 supersampling. Rays are
// traced in packets of 8 adjacent pixels in SIMD lanes (AVX2 when the CPU has it, identical bits
// either way).
//
// Output is linear radiance (albedo × a view-independent light factor, about [0, 1]);
// photometric.hpp turns it into 8-bit images with gain, brightness and sensor noise.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "camera/camera_model.hpp"
#include "core/status.hpp"
#include "core/types.hpp"
#include "sim/relief.hpp"
#include "sim/scene.hpp"
#include "sim/texture.hpp"

namespace dsvio::sim {

// A Scene in the flat float form the ray caster reads (built once per scene, shared by cameras).
struct RenderScene {
  struct Box {
    float min[3], max[3];
  };
  struct Disc {
    float centre[3], normal[3], radius2, albedo;
  };
  Box room{};
  std::vector<Box> boxes;
  std::vector<Disc> discs;
  // Per face: room faces 0..5, then 6 per box; face = 2 * axis + (max side ? 1 : 0).
  std::vector<SurfaceTexture> textures;
  std::vector<float> light;  // view-independent light factor of each face
  // Realistic look (scene_look.hpp): a view-dependent sheen on some faces, a Blinn-Phong lobe
  // specular[face] · albedo · (n·h)^64 of a key light at key_light (empty: none, the clean look).
  std::vector<float> specular;
  float key_light[3] = {0.0f, 0.0f, 0.0f};
  // Realistic look: slats or holes over a recessed layer on some faces (relief.hpp; empty: none).
  std::vector<Relief> relief;
  bool textured = true;
  float flat_albedo = 0.2f;
};
RenderScene compileScene(const Scene& scene);

class CameraRenderer {
 public:
  // Builds the bearing tables (slow: an unprojection per pixel and sub-pixel position). Errors on
  // invalid intrinsics or when a pixel cannot be unprojected.
  static Expected<CameraRenderer> create(const CameraIntrinsics& intrinsics,
                                         const Eigen::Isometry3d& T_CtoI);

  int width() const { return width_; }
  int height() const { return height_; }
  const Eigen::Isometry3d& T_CtoI() const { return T_CtoI_; }

  // Adds weight × radiance of the scene seen with the body at pose (q_ItoG, p_IinG) into accum
  // (width × height values, row-major; resized and zeroed when its size is wrong). The camera must
  // be inside the room. Uses scratch buffers of this renderer: one thread per renderer.
  void accumulate(const RenderScene& scene, const Pose& pose, float weight,
                  std::vector<float>* accum) const;

  // Radiance image of one instant (accumulate with weight 1 into a fresh buffer).
  std::vector<float> render(const RenderScene& scene, const Pose& pose) const;

  // Portable 4-lane code even on an AVX2 CPU (tests compare both paths).
  void setAllowAvx2(bool allow) { allow_avx2_ = allow; }

  static constexpr int kTile = 16;  // pixels per tile side

 private:
  struct TileInfo {
    float x_min, x_max, y_min, y_max;  // normalized-plane bounds of all the tile's rays
    bool wide;                         // a ray close to 90° off-axis: never cull
    float pixel_angle;                 // angular size of one pixel [rad]
  };
  CameraRenderer() = default;
  size_t tileOf(int x, int y) const {
    return static_cast<size_t>(y / kTile) * static_cast<size_t>(tiles_x_) + x / kTile;
  }
  // Bearing x of pixel (x, y); y and z follow at +kTile and +2 kTile (tile rows stored SoA, in
  // the order the main pass reads them).
  size_t lutIndex(int x, int y) const {
    return ((tileOf(x, y) * kTile + y % kTile) * 3) * kTile + x % kTile;
  }

  int width_ = 0, height_ = 0, tiles_x_ = 0, tiles_y_ = 0;
  bool allow_avx2_ = true;
  Eigen::Isometry3d T_CtoI_ = Eigen::Isometry3d::Identity();
  std::vector<float> bearings_;      // per pixel centre, unit, in C (lutIndex layout)
  std::vector<float> sub_bearings_;  // per pixel 4 × (x, y, z) at (±¼, ±¼) px, row-major pixels
  std::vector<TileInfo> tiles_;
  mutable std::vector<int> scratch_face_;
  mutable std::vector<float> scratch_radiance_;
  mutable std::vector<int> scratch_items_;
};

}  // namespace dsvio::sim
