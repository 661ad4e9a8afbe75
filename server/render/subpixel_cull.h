// Triangles that cannot produce a fragment, dropped on the CPU before the draw. GL-free.
//
// Why: a triangle whose screen bounding box holds no pixel centre covers no pixel centre, so
// (without MSAA) it yields no fragment, writes no depth and changes nothing in the image. A
// software rasterizer still pays vertex fetch, primitive assembly, clipping and setup for it, on
// its single front-end thread. On the anchor's 1.02 M-triangle isosurface at 1024x768 (mean
// projected area ~0.4 px) 36% of the triangles are such, and dropping them made a frame 30% cheaper
// in CPU with the same bytes in every pixel (server/render/README.md); the test here costs ~1% of it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "Eigen/Core"
#include "server/render/scene.h"

namespace clearflow::render {

// Meshes with fewer triangles are drawn whole (their triangles are rarely that small, and the
// per-frame pass would cost more than it saves).
inline constexpr size_t kSubpixelCullMinTriangles = 65536;
// ... and so are meshes whose mean projected triangle area (shading_rate.h's estimate) is above
// this many pixels: few of their triangles miss every centre (10% of the 146k-triangle speed = 2
// contour at ~6.7 px), and the pass cost as much CPU as it saved there.
inline constexpr double kSubpixelCullMaxPixels = 2.0;

// Writes to `kept` (3 indices per triangle, in their order) the triangles of `triangles` that may
// cover the centre of a pixel of a width x height viewport under `view_proj` (world to clip): all
// but those whose window-space bounding box, widened by 1/64 px, holds no pixel centre (x + 0.5,
// y + 0.5) inside the viewport. A triangle with a vertex on or behind the eye plane is kept. Runs
// on `threads` threads (0 = OpenMP's default). Returns the number kept.
size_t KeepCoveringTriangles(const Eigen::Matrix4f& view_proj, int width, int height,
                             const std::vector<Vec3f>& positions,
                             const std::vector<std::array<unsigned, 3>>& triangles, std::vector<unsigned>& kept,
                             int threads = 0);

}  // namespace clearflow::render
