// Internal: GPU buffers of an uploaded scene, and the validation + upload step (Prepare).
#pragma once

#include <array>
#include <map>
#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "server/render/gl_program.h"
#include "server/render/glyph_geometry.h"
#include "server/render/renderer.h"

namespace clearflow::render {

struct MapKey {
  ColorMapId id;
  bool reverse;
  bool operator<(const MapKey& o) const { return id != o.id ? id < o.id : reverse < o.reverse; }
};

// What a draw call needs to colour a mesh or line set.
struct Paint {
  bool use_map = false;
  MapKey map{ColorMapId::kYlGnBu, false};
  Rgba color = Rgba(0.8f, 0.8f, 0.8f, 1);
  float lo = 0, hi = 1;
  float opacity = 1;
  bool vertex_alpha = false;  // per-vertex opacities below 1 (TriangleMesh::alphas)
  bool Transparent() const { return vertex_alpha || opacity * color[3] < 0.999f; }
};

// Where an object lies and how large its triangles are, for the per-frame shading-rate choice
// (shading_rate.h).
struct Extent {
  Vec3f lo = Vec3f::Zero(), hi = Vec3f::Zero();
  double mean_triangle_area = 0;  // world units^2
  bool vertex_lighting_ok = true;  // false for coarse-in-angle shapes (tubes)
};

struct MeshDraw {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei index_count = 0;
  Paint paint;
  Extent extent;
  // Large meshes (subpixel_cull.h): the uploaded positions and triangles, and an index buffer that
  // each frame refills with the triangles that can cover a pixel centre.
  std::vector<Vec3f> cull_positions;
  std::vector<std::array<unsigned, 3>> cull_triangles;
  GLuint cull_ibo = 0;
};

struct LineDraw {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei index_count = 0;
  float width_px = 2;
  Paint paint;
};

// Floats per glyph instance record: position 3, rotation columns 9, scale 3, colour 4, params 4.
inline constexpr int kGlyphInstanceFloats = 23;

struct GlyphDraw {
  GlyphKind kind = GlyphKind::kArrow;
  int unit = 0;  // index into the renderer's unit shapes (2 * kind + low_detail)
  // [0] opaque instances, [1] transparent ones.
  std::array<GLuint, 2> vao{}, instance_vbo{};
  // Arrow sets: the same instances on the impostor quad (kImpostorUnit), the mean arrow length and
  // the box of the positions, for the per-frame choice (RenderSettings::glyph_impostors).
  std::array<GLuint, 2> impostor_vao{};
  float mean_length = 0;
  Vec3f lo = Vec3f::Zero(), hi = Vec3f::Zero();
  std::array<GLsizei, 2> count{};
  float opacity = 1;
  bool cull = true;  // false when an instance mirrors the shape (negative scale / q3 < q1)
  // Dense opaque sets: instances grouped by a coarse spatial grid, so each frame can draw the cells
  // front to back (early depth rejection skips the shading of hidden glyphs), see SortIntoCells.
  struct Cell {
    Vec3f center;
    GLuint first = 0;
    GLsizei count = 0;
  };
  std::vector<Cell> cells;
};

// Unit glyph geometry per kind, shared by all scenes of one renderer.
struct GlyphUnit {
  GLuint vbo = 0, ibo = 0;
  GLsizei index_count = 0;
};

class PreparedSceneImpl : public PreparedScene {
 public:
  ~PreparedSceneImpl() override;
  std::vector<MeshDraw> meshes;  // tubes included
  std::vector<LineDraw> lines;
  std::vector<GlyphDraw> glyphs;
  std::vector<Legend> legends;
  bool has_transparent = false;
  void SetBounds(const Vec3f& lo, const Vec3f& hi, size_t triangles) {
    lo_ = lo;
    hi_ = hi;
    triangles_ = triangles;
  }
};

// Validates and uploads; `units` are the renderer's unit glyph buffers indexed by 2 * GlyphKind + low_detail.
absl::StatusOr<std::unique_ptr<PreparedSceneImpl>> UploadScene(const Scene& scene,
                                                                const std::array<GlyphUnit, kNumGlyphUnits>& units);

}  // namespace clearflow::render
