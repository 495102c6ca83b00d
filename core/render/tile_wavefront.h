// The renderer's full passes as a wavefront per tile:
// instead of one pixel's sample to the end after another, each step's rays
// of the whole tile go to the structure in one batch, so a grid can trace
// them as coherent packets (wrapped_grid_packets.cpp) and Embree as a
// coherent stream: the camera rays (in 8x8 blocks, a packet each), then the
// shadow rays of every hit grouped by light point, then the shading; and
// so on for every mirror bounce, the mirror rays of the paths still
// bouncing in one batch, in tile order, and their hits' shadow rays.
//
// The image is the per-pixel path's exactly: each pixel draws the same
// random numbers in the same order from its own generator (sampleRng of
// seed, pixel, sample index), the batch calls answer as the single-ray calls
// do (accelerator.h), and the direct light is summed in the same order
// (Tracer's wavefront steps share their code with Tracer::radiance).
#pragma once

#include <cstdint>

#include "render/film.h"
#include "render/pinhole_camera.h"
#include "render/tracer.h"

namespace hgrid {

struct TileBounds {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels [x0, x1) x [y0, y1)
};

// One full-resolution sample of every pixel of the tile, added to the film:
// normals mode when `normals`, else shaded.
void traceTileWavefront(const Tracer& tracer, const PinholeCamera& camera, bool normals, std::uint64_t seed,
                        Film& film, const TileBounds& tile);

}  // namespace hgrid
