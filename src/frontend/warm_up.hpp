// Start-up warm-up of the tracker's image pipeline, against the latency tail of the first frames.
// Without it the first two frames cost several mean frames, and little of it is their work: it is
// the process's first use of OpenCV's code (pages mapped on first touch) and of pyramid-sized
// buffers (fresh pages from the kernel, page faults by the hundred). Running the same calls once on
// a synthetic image of the camera's size at tracker creation moves those one-time costs to
// start-up, where no frame waits for them. Nothing of it is kept: results never depend on it
// (bit-identical tracks).
#pragma once

#include "frontend/tracker_config.hpp"

namespace dsvio::frontend {

// Preprocessing, pyramids, KLT at full and at few levels, and corner detection, on a textured
// synthetic stereo pair of width × height, once per process (nothing when either is not positive).
void warmUpImagePipeline(int width, int height, const TrackerConfig& config);

}  // namespace dsvio::frontend
