// Triangle order for the caches of a software rasterizer: triangles sorted along a Morton
// (Z-order) curve of their centroids, vertices renumbered in order of first use.
//
// Why: llvmpipe shades vertices per chunk of ~1000 indices with a small direct-mapped cache of
// post-transform vertices (keyed by index), and bins triangles tile by tile. Neighbouring
// triangles in neighbouring index ranges are shaded once and binned into warm tiles. On the 1 M
// triangle bench isosurface (flying-edges output) the simulated vertex fetches per triangle drop
// from 0.86 to 0.66 and a frame costs ~20% less CPU (server/render/README.md).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "server/render/scene.h"

namespace clearflow::render {

// Smaller meshes are uploaded as they are: sorting them saves less than it costs.
inline constexpr size_t kReorderMinTriangles = 16384;

// A mesh's triangles along the Morton curve of their centroids (8 bits per axis over the box of
// the vertices), vertices renumbered by first use: triangles[i] holds new vertex numbers and new
// vertex v is old vertex old_of_new[v] (vertices no triangle uses go last, in their old order).
// Windings are kept; the set of triangles is unchanged. Every index must be < positions.size().
struct LocalityOrder {
  std::vector<std::array<unsigned, 3>> triangles;
  std::vector<unsigned> old_of_new;
};
LocalityOrder OrderForLocality(const std::vector<Vec3f>& positions,
                               const std::vector<std::array<unsigned, 3>>& triangles);

// Vertices a llvmpipe-like front end shades per triangle: the index list cut into chunks of
// `chunk` indices, each with a direct-mapped cache of `slots` entries keyed by index % slots
// (Mesa's draw/vsplit). 0.5 is the ideal for a large closed mesh; used by tests and benches.
double SimulatedVertexFetchesPerTriangle(const std::vector<std::array<unsigned, 3>>& triangles, size_t chunk = 1023,
                                         size_t slots = 256);

}  // namespace clearflow::render
