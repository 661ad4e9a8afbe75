// Unit glyph shapes (built once per kind, drawn instanced) and CPU tessellation helpers: smooth
// vertex normals and tubes around polylines.
#pragma once

#include <array>
#include <vector>

#include "Eigen/Core"
#include "common/math/tube_mesh.h"
#include "common/mesh/poly_data.h"
#include "server/render/scene.h"

namespace clearflow::render {

// Per-vertex: position, normal, part (box-plot placement code, see shaders) and tint
// (1 = instance colour, 0 = near black).
struct GlyphVertex {
  float pos[3];
  float normal[3];
  float part;
  float tint;
};

struct GlyphMesh {
  std::vector<GlyphVertex> vertices;
  std::vector<unsigned> indices;
};

// Part codes read by the glyph vertex shader.
inline constexpr float kPartRigid = 0, kPartSigmaPlus = 1, kPartSigmaMinus = 2, kPartMedian = 3, kPartIqr = 4,
                       kPartBoxRigid = 5;

// Sets of at least this many instances use the low-detail shape (fewer sides): in a dense field
// each glyph covers a few pixels and vertex work dominates a software rasterizer.
inline constexpr size_t kLowDetailInstances = 20000;
// The unit arrow along +z: a shaft of this radius from 0 to the neck, then a cone from the head
// radius at the neck to the apex at 1. The mesh arrows and the ray-cast impostors (whose shaders get
// these as ARROW_SHAFT / ARROW_HEAD / ARROW_NECK) share them.
inline constexpr float kArrowShaftRadius = 0.06f, kArrowHeadRadius = 0.16f, kArrowNeck = 0.7f;

// Units 0-7: index = 2 * kind + low_detail; unit 8: the camera-facing quad of ray-cast arrows.
inline constexpr int kImpostorUnit = 8;
inline constexpr int kNumGlyphUnits = 9;
GlyphMesh BuildGlyphMesh(GlyphKind kind, bool low_detail);

// The world-space triangles of every instance of `set`, as the renderer places the unit shape
// (rotation * diag(scale) * local + position; low detail past kLowDetailInstances, as drawn):
// what ray queries (the visibility figures) see of a glyph set.
mesh::PolyData GlyphSetTriangles(const GlyphSet& set);

// Arrow impostors (RenderSettings::glyph_impostors): per instance one quad facing the camera and,
// per pixel, an exact ray cast against the round shaft, cone and caps, depth written per pixel
// (shaders.h kImpostorVertex / kImpostorFragment). 2 triangles instead of 18 where a software
// rasterizer pays per triangle, and round instead of 4-sided shafts; but every covered pixel pays
// the ray cast with no early depth test, so only dense sets whose arrows are short on screen use
// them under kAuto.
GlyphMesh BuildImpostorQuad();
inline constexpr double kImpostorMaxPixels = 24.0;  // mean arrow length on screen, kAuto

// Area-weighted vertex normals (the cross product's length is twice the triangle area, so summing
// unnormalized face normals weights by area). Degenerate vertices get +z.
std::vector<Vec3f> SmoothNormals(const std::vector<Vec3f>& positions,
                                 const std::vector<std::array<unsigned, 3>>& triangles);

// Band `width` wide along a polyline, across the given per-vertex normals (made perpendicular to
// the tangent; rotation-minimizing ones when `normals` is empty), two vertices per polyline vertex
// whose shading normal is the band's. Appends to the outputs as AppendTube does.
void AppendRibbon(const std::vector<Vec3f>& line, const std::vector<Vec3f>& normals, const std::vector<float>& scalars,
                  float width, std::vector<Vec3f>& positions, std::vector<Vec3f>& normals_out,
                  std::vector<float>& scalars_out, std::vector<std::array<unsigned, 3>>& triangles);

// AppendTube (common/math/tube_mesh.h): the tubes' triangles, shared with the visibility rays.
using math::AppendTube;

}  // namespace clearflow::render
