// Triangles that cannot change the image, dropped on the CPU before the draw. GL-free.
//
// Why: a software rasterizer pays vertex fetch, primitive assembly, clipping and setup for every
// triangle on its single front-end thread, whether or not the triangle yields a visible fragment.
// Two kinds change nothing:
// * a triangle that covers no pixel centre yields no fragment (without MSAA) and writes no depth.
//   Dropped: those whose screen bounding box holds no centre, and those with a small box (at most
//   3x3 centres) that pass more than 1/32 px beside every centre of it (llvmpipe snaps vertices to
//   1/256 px; a centre on an edge counts as covered, whatever the fill rule). On the anchor's
//   1.02 M-triangle isosurface at 1024x768 (mean projected area ~0.4 px) that is 66% of the
//   triangles (36% by the box alone);
// * (opaque draws) a small triangle lying, at every centre it may cover, wholly behind a triangle
//   of the same mesh that surely covers that centre: its fragments all fail the depth test. The
//   occluder bound of a pixel is the smallest far-vertex depth of the small triangles that hold its
//   centre by 1/32 px; a triangle is dropped when its near-vertex depth is beyond the bound by more
//   than 16 steps of a 24-bit depth buffer at each centre it may cover. The nearest occluder of a
//   pixel is never dropped, so the depth buffer gets the same values and the image the same bytes.
//   On the same isosurface another 11% of the triangles go this way (77% in all).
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
  std::vector<uint16_t> may_cover;      // per small triangle: which centres of its box it may cover
  std::vector<float> near_depth;        // per small triangle: its nearest vertex depth
  std::vector<uint32_t> bound;          // per pixel: occluder depth bound (float bits), opaque only
};

// Writes to `kept` (3 indices per triangle, in their order) the triangles of `triangles` that may
// change the image of a width x height viewport under `view_proj` (world to clip): all but those
// whose window-space bounding box, widened by 1/64 px, holds no pixel centre (x + 0.5, y + 0.5)
// inside the viewport, those of a small box that pass beside its centres, and, if `drop_hidden` (an opaque draw with depth test GL_LESS or GL_LEQUAL
// and depth writes), those hidden behind the mesh's own triangles as described above. A triangle
// with a vertex on or behind the eye plane, or beyond the far plane, is kept. Runs on `threads`
// threads (0 = one per hardware thread, up to 8; run_parts.h). Returns the number kept.
size_t KeepCoveringTriangles(const Eigen::Matrix4f& view_proj, int width, int height,
                             const std::vector<Vec3f>& positions,
                             const std::vector<std::array<unsigned, 3>>& triangles, std::vector<unsigned>& kept,
                             CullScratch& scratch, bool drop_hidden = false, int threads = 0);

}  // namespace clearflow::render
