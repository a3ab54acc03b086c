// Relief of a surface: slats or a perforated plate standing a little above a recessed floor, as
// pallets, gratings, floor plates and shelving are in a machine hall. The renderer traces the
// surface as a plane; where the top layer has a gap, the ray is continued down to the recessed
// layer, whose texture therefore shifts against the gap's edges with the viewpoint (parallax). So
// the corners where a gap's edge crosses the recessed texture are not fixed points in 3D: they
// slide as the camera moves and differ between the left and right view, as the occlusion corners of
// real depth structure do, at the cost of one more texture lookup instead of many more boxes.
// The gaps' side walls are not drawn (gaps are shallow against their width at these depths).
#pragma once

#include <cstdint>

#include "sim/texture.hpp"

namespace dsvio::sim {

struct Relief {
  float depth_m = 0.0f;     // recess below the top layer (0: a flat surface)
  float period_m = 0.1f;    // of the slats / holes
  float fill = 0.7f;        // top-layer fraction of a period, per patterned axis
  bool holes = false;       // gaps along both surface axes (a perforated plate); else slats
  float deep_light = 0.3f;  // light on the recessed layer relative to the top (recessLight)
  SurfaceTexture deep;      // texture of the recessed layer
  // The relief covers square regions of this side, each with probability region_prob (pallets and
  // plates lying about, not a whole floor); 0: the whole face.
  float region_m = 0.0f;
  float region_prob = 1.0f;
  std::uint32_t region_key = 0;
};

// Light reaching the recessed layer relative to the top layer: the fraction of the upper
// hemisphere seen from the middle of a gap's floor through its opening (the view factor of a
// slot, sin of the half-angle (g/2) / sqrt((g/2)^2 + depth^2) for gap width g; for holes, the
// product over both axes). Narrow, deep gaps are nearly black, as under a pallet's boards.
float recessLight(const Relief& relief);

// Fraction of the footprint [x - w/2, x + w/2] covered by the top layer of one axis: the box
// filter of the periodic indicator (slat on [0, fill · period) of every period), in closed form.
float slatCoverage(float x_m, float footprint_m, float period_m, float fill);

// Composites kTexturePacket samples of a face with relief whose normal is world axis `axis`:
// albedo[i] (the top layer's, in) becomes cover · top + (1 - cover) · deep_light · deep, the deep
// texture looked up where ray i (direction d[·][i] in G) meets the recessed layer.
void applyRelief(const Relief& relief, int axis, const float* u, const float* v,
                 const float* const d[3], const float* footprint_m, float* albedo, bool allow_avx2);

}  // namespace dsvio::sim
