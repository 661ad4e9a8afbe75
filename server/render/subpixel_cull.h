// Triangles that cannot change the image, dropped on the CPU before the draw. GL-free.
//
// Why: a software rasterizer pays vertex fetch, primitive assembly, clipping and setup for every
// triangle on its single front-end thread, whether or not the triangle yields a visible fragment.
// Two kinds change nothing:
// * a triangle whose screen bounding box holds no pixel centre covers no pixel centre, so (without
//   MSAA) it yields no fragment and writes no depth. On the anchor's 1.02 M-triangle isosurface at
//   1024x768 (mean projected area ~0.4 px) 36% of the triangles are such;
// * (opaque draws) a small triangle (its box holds at most 3x3 pixel centres) lying, at every
//   centre of its box, wholly behind a triangle of the same mesh that surely covers that centre:
//   its fragments all fail the depth test. The occluder bound of a pixel is the smallest far-vertex
//   depth of the small triangles that hold its centre by a margin (1/32 px, against the
//   rasterizer's vertex snapping); a triangle is dropped when its near-vertex depth is beyond the
//   bound by more than 16 steps of a 24-bit depth buffer at each of its centres. The nearest
//   occluder of a pixel is never dropped, so the depth buffer gets the same values and the image
//   the same bytes. On the same isosurface another 21% of the triangles go this way.
// Measurements: server/render/README.md.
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

// Per-frame working memory, kept between frames so that a frame does not allocate and fault in
// ~15 MB per million triangles.
struct CullScratch {
  std::vector<Eigen::Vector3f> window;  // per vertex: x, y (pixel centres on integers), depth in [0, 1]
  std::vector<uint32_t> pixel;          // per triangle: its box of centres, or a keep / drop mark
  std::vector<uint8_t> extent;          // per small triangle: extra centres of its box, x | y << 4
  std::vector<float> near_depth;        // per small triangle: its nearest vertex depth
  std::vector<uint32_t> bound;          // per pixel: occluder depth bound (float bits), opaque only
};

// Writes to `kept` (3 indices per triangle, in their order) the triangles of `triangles` that may
// change the image of a width x height viewport under `view_proj` (world to clip): all but those
// whose window-space bounding box, widened by 1/64 px, holds no pixel centre (x + 0.5, y + 0.5)
// inside the viewport, and, if `drop_hidden` (an opaque draw with depth test GL_LESS or GL_LEQUAL
// and depth writes), those hidden behind the mesh's own triangles as described above. A triangle
// with a vertex on or behind the eye plane, or beyond the far plane, is kept. Runs on `threads`
// threads (0 = one per hardware thread, up to 8; run_parts.h). Returns the number kept.
size_t KeepCoveringTriangles(const Eigen::Matrix4f& view_proj, int width, int height,
                             const std::vector<Vec3f>& positions,
                             const std::vector<std::array<unsigned, 3>>& triangles, std::vector<unsigned>& kept,
                             CullScratch& scratch, bool drop_hidden = false, int threads = 0);

}  // namespace clearflow::render
