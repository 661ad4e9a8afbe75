#include "server/render/prepared_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "absl/strings/str_format.h"
#include "common/status/status_macros.h"
#include "server/render/glyph_geometry.h"
#include "server/render/mesh_order.h"
#include "server/render/subpixel_cull.h"

namespace clearflow::render {
namespace {

std::string Label(const char* kind, size_t i, const std::string& name) {
  return name.empty() ? absl::StrFormat("%s %d", kind, i) : absl::StrFormat("%s %d '%s'", kind, i, name);
}

bool Finite(const Vec3f& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

absl::Status CheckRange(const std::string& label, float lo, float hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: colour range [%g, %g] must be finite", label, lo, hi));
  }
  return absl::OkStatus();
}

struct Bounds {
  Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::max());
  Vec3f hi = Vec3f::Constant(std::numeric_limits<float>::lowest());
  void Add(const Vec3f& p, float pad = 0) {
    lo = lo.cwiseMin(p - Vec3f::Constant(pad));
    hi = hi.cwiseMax(p + Vec3f::Constant(pad));
  }
  bool Valid() const { return lo.x() <= hi.x(); }
};

// Interleaved pos, normal, scalar, alpha (1 unless `alphas` gives one per vertex); large meshes
// in cache-friendly order (mesh_order.h).
constexpr int kMeshFloats = 8;
MeshDraw UploadMesh(const std::vector<Vec3f>& pos, const std::vector<Vec3f>& nrm, const std::vector<float>& scalars,
                    const std::vector<std::array<unsigned, 3>>& triangles, const Paint& paint,
                    const std::vector<float>& alphas = {}) {
  LocalityOrder order;
  if (triangles.size() >= kReorderMinTriangles) order = OrderForLocality(pos, triangles);
  const bool reordered = !order.old_of_new.empty();
  const std::vector<std::array<unsigned, 3>>* tris = reordered ? &order.triangles : &triangles;
  std::vector<float> data(pos.size() * kMeshFloats);
  for (size_t i = 0; i < pos.size(); ++i) {
    const size_t j = reordered ? order.old_of_new[i] : i;
    float* d = &data[i * kMeshFloats];
    d[0] = pos[j].x(); d[1] = pos[j].y(); d[2] = pos[j].z();
    d[3] = nrm[j].x(); d[4] = nrm[j].y(); d[5] = nrm[j].z();
    d[6] = scalars.empty() ? 0.0f : scalars[j];
    d[7] = alphas.empty() ? 1.0f : alphas[j];
  }
  Bounds box;
  for (const Vec3f& p : pos) box.Add(p);
  double area = 0;
  for (const auto& t : triangles) area += 0.5 * static_cast<double>((pos[t[1]] - pos[t[0]]).cross(pos[t[2]] - pos[t[0]]).norm());
  MeshDraw m;
  m.paint = paint;
  m.extent = {box.lo, box.hi, triangles.empty() ? 0.0 : area / static_cast<double>(triangles.size())};
  glCreateVertexArrays(1, &m.vao);
  glCreateBuffers(1, &m.vbo);
  glCreateBuffers(1, &m.ibo);
  glNamedBufferStorage(m.vbo, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), 0);
  glNamedBufferStorage(m.ibo, static_cast<GLsizeiptr>(tris->size() * sizeof((*tris)[0])), tris->data(), 0);
  glVertexArrayVertexBuffer(m.vao, 0, m.vbo, 0, kMeshFloats * sizeof(float));
  glVertexArrayElementBuffer(m.vao, m.ibo);
  const GLuint offsets[4] = {0, 3, 6, 7}, sizes[4] = {3, 3, 1, 1};
  for (GLuint a = 0; a < 4; ++a) {
    glEnableVertexArrayAttrib(m.vao, a);
    glVertexArrayAttribFormat(m.vao, a, static_cast<GLint>(sizes[a]), GL_FLOAT, GL_FALSE, offsets[a] * sizeof(float));
    glVertexArrayAttribBinding(m.vao, a, 0);
  }
  m.index_count = static_cast<GLsizei>(tris->size() * 3);
  if (tris->size() >= kSubpixelCullMinTriangles) {
    m.cull_positions.resize(pos.size());
    for (size_t i = 0; i < pos.size(); ++i)
      m.cull_positions[i] = Vec3f(data[i * kMeshFloats], data[i * kMeshFloats + 1], data[i * kMeshFloats + 2]);
    m.cull_triangles = *tris;
    glCreateBuffers(1, &m.cull_ibo);
    glNamedBufferStorage(m.cull_ibo, static_cast<GLsizeiptr>(tris->size() * sizeof((*tris)[0])), nullptr,
                         GL_DYNAMIC_STORAGE_BIT);
  }
  return m;
}

Paint MakePaint(const Coloring& c, bool has_scalars, float opacity) {
  Paint p;
  p.use_map = has_scalars;
  p.map = {c.color_map, c.reverse_map};
  p.color = c.flat_color;
  if (has_scalars) p.color[3] = 1;
  p.lo = c.range_min;
  p.hi = c.range_max;
  p.opacity = std::clamp(opacity, 0.0f, 1.0f);
  return p;
}

absl::Status AddMesh(size_t index, const TriangleMesh& mesh, PreparedSceneImpl& out, Bounds& bounds,
                     size_t& triangles) {
  const std::string label = Label("mesh", index, mesh.name);
  if (mesh.positions.size() > kMaxVertices || mesh.triangles.size() > kMaxTriangles) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: %d vertices / %d triangles exceed the limit of %d each",
                                                      label, mesh.positions.size(), mesh.triangles.size(), kMaxVertices));
  }
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: %d normals for %d vertices (must be 0 or equal)", label,
                                                      mesh.normals.size(), mesh.positions.size()));
  }
  const auto& scalars = mesh.coloring.scalars;
  if (!scalars.empty() && scalars.size() != mesh.positions.size()) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: %d scalars for %d vertices (must be 0 or equal)", label,
                                                      scalars.size(), mesh.positions.size()));
  }
  RETURN_IF_ERROR(CheckRange(label, mesh.coloring.range_min, mesh.coloring.range_max));
  if (!mesh.alphas.empty() && mesh.alphas.size() != mesh.positions.size()) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: %d alphas for %d vertices (must be 0 or equal)", label,
                                                      mesh.alphas.size(), mesh.positions.size()));
  }
  for (size_t i = 0; i < mesh.alphas.size(); ++i) {
    if (!(mesh.alphas[i] >= 0.0f && mesh.alphas[i] <= 1.0f)) {
      return absl::InvalidArgumentError(absl::StrFormat("%s: vertex %d alpha %g is not in [0, 1]", label, i,
                                                        double(mesh.alphas[i])));
    }
  }
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    if (!Finite(mesh.positions[i])) {
      return absl::InvalidArgumentError(absl::StrFormat("%s: vertex %d position is not finite (NaN or Inf)", label, i));
    }
    if (!mesh.normals.empty() && !Finite(mesh.normals[i])) {
      return absl::InvalidArgumentError(absl::StrFormat("%s: vertex %d normal is not finite (NaN or Inf)", label, i));
    }
    if (!scalars.empty() && std::isnan(scalars[i])) {
      return absl::InvalidArgumentError(absl::StrFormat("%s: vertex %d scalar is NaN", label, i));
    }
  }
  const unsigned n = static_cast<unsigned>(mesh.positions.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (unsigned v : mesh.triangles[t]) {
      if (v >= n) {
        return absl::InvalidArgumentError(
            absl::StrFormat("%s: triangle %d references vertex %d, but there are %d vertices", label, t, v, n));
      }
    }
  }
  if (mesh.triangles.empty()) return absl::OkStatus();
  for (const Vec3f& p : mesh.positions) bounds.Add(p);
  std::vector<Vec3f> computed;
  const std::vector<Vec3f>* normals = &mesh.normals;
  if (mesh.normals.empty()) {
    computed = SmoothNormals(mesh.positions, mesh.triangles);
    normals = &computed;
  }
  Paint paint = MakePaint(mesh.coloring, !scalars.empty(), mesh.opacity);
  paint.vertex_alpha = std::any_of(mesh.alphas.begin(), mesh.alphas.end(), [](float a) { return a < 0.999f; });
  out.meshes.push_back(UploadMesh(mesh.positions, *normals, scalars, mesh.triangles, paint,
                                  paint.vertex_alpha ? mesh.alphas : std::vector<float>{}));
  triangles += mesh.triangles.size();
  return absl::OkStatus();
}

absl::Status AddPolylines(size_t index, const Polylines& pl, PreparedSceneImpl& out, Bounds& bounds,
                          size_t& triangles) {
  const std::string label = Label("polylines", index, pl.name);
  if (!pl.scalars.empty() && pl.scalars.size() != pl.lines.size()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: %d scalar arrays for %d lines (must be 0 or equal)", label, pl.scalars.size(), pl.lines.size()));
  }
  if (!std::isfinite(pl.width) || pl.width <= 0) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: width must be finite and > 0, got %g", label, pl.width));
  }
  RETURN_IF_ERROR(CheckRange(label, pl.coloring.range_min, pl.coloring.range_max));
  const bool ribbon = pl.style == LineStyle::kRibbon;
  if (ribbon && !pl.normals.empty() && pl.normals.size() != pl.lines.size()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: %d normal arrays for %d lines (must be 0 or equal)", label, pl.normals.size(), pl.lines.size()));
  }
  size_t total = 0;
  for (size_t l = 0; l < pl.lines.size(); ++l) {
    const auto& line = pl.lines[l];
    total += line.size();
    if (!pl.scalars.empty() && pl.scalars[l].size() != line.size()) {
      return absl::InvalidArgumentError(absl::StrFormat("%s: line %d has %d vertices but %d scalars", label, l,
                                                        line.size(), pl.scalars[l].size()));
    }
    if (ribbon && !pl.normals.empty()) {
      if (pl.normals[l].size() != line.size()) {
        return absl::InvalidArgumentError(absl::StrFormat("%s: line %d has %d vertices but %d normals", label, l,
                                                          line.size(), pl.normals[l].size()));
      }
      for (size_t i = 0; i < line.size(); ++i) {
        if (!Finite(pl.normals[l][i])) {
          return absl::InvalidArgumentError(
              absl::StrFormat("%s: line %d vertex %d normal is not finite (NaN or Inf)", label, l, i));
        }
      }
    }
    for (size_t i = 0; i < line.size(); ++i) {
      if (!Finite(line[i])) {
        return absl::InvalidArgumentError(absl::StrFormat("%s: line %d vertex %d is not finite (NaN or Inf)", label, l, i));
      }
      if (!pl.scalars.empty() && std::isnan(pl.scalars[l][i])) {
        return absl::InvalidArgumentError(absl::StrFormat("%s: line %d vertex %d scalar is NaN", label, l, i));
      }
    }
  }
  const int sides = std::clamp(pl.tube_sides, 3, 64);
  const size_t limit = pl.style == LineStyle::kTube ? kMaxVertices / static_cast<size_t>(sides)
                       : ribbon                     ? kMaxVertices / 2
                                                    : kMaxVertices;
  if (total > limit) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: %d vertices exceed the limit of %d", label, total, limit));
  }
  const bool has_scalars = !pl.scalars.empty();
  const Paint paint = MakePaint(pl.coloring, has_scalars, pl.opacity);
  if (pl.style == LineStyle::kTube) {
    std::vector<Vec3f> pos, nrm;
    std::vector<float> sc;
    std::vector<std::array<unsigned, 3>> tris;
    for (size_t l = 0; l < pl.lines.size(); ++l) {
      AppendTube(pl.lines[l], has_scalars ? pl.scalars[l] : std::vector<float>{}, 0.5f * pl.width, sides, pos, nrm, sc,
                 tris);
    }
    if (tris.empty()) return absl::OkStatus();
    for (const Vec3f& p : pos) bounds.Add(p);
    out.meshes.push_back(UploadMesh(pos, nrm, sc, tris, paint));
    // The tube's normal turns by 360 / sides degrees across one triangle: per-vertex lighting
    // would show however thin the tube is (as for glyphs), so tubes stay lit per pixel.
    out.meshes.back().extent.vertex_lighting_ok = false;
    triangles += tris.size();
    return absl::OkStatus();
  }
  if (ribbon) {  // a two-sided band: the mesh shading, lit per pixel or per vertex as any mesh
    std::vector<Vec3f> pos, nrm;
    std::vector<float> sc;
    std::vector<std::array<unsigned, 3>> tris;
    for (size_t l = 0; l < pl.lines.size(); ++l) {
      AppendRibbon(pl.lines[l], pl.normals.empty() ? std::vector<Vec3f>{} : pl.normals[l],
                   has_scalars ? pl.scalars[l] : std::vector<float>{}, pl.width, pos, nrm, sc, tris);
    }
    if (tris.empty()) return absl::OkStatus();
    for (const Vec3f& p : pos) bounds.Add(p);
    out.meshes.push_back(UploadMesh(pos, nrm, sc, tris, paint));
    triangles += tris.size();
    return absl::OkStatus();
  }
  // Lit lines: pos, tangent, scalar + segment indices.
  std::vector<float> data;
  std::vector<unsigned> idx;
  data.reserve(total * 7);
  for (size_t l = 0; l < pl.lines.size(); ++l) {
    const auto& line = pl.lines[l];
    if (line.size() < 2) continue;
    const unsigned base = static_cast<unsigned>(data.size() / 7);
    for (size_t i = 0; i < line.size(); ++i) {
      Vec3f t = line[std::min(i + 1, line.size() - 1)] - line[i == 0 ? 0 : i - 1];
      t = t.squaredNorm() > 0 ? Vec3f(t.normalized()) : Vec3f(Vec3f::UnitZ());
      bounds.Add(line[i]);
      data.insert(data.end(), {line[i].x(), line[i].y(), line[i].z(), t.x(), t.y(), t.z(),
                               has_scalars ? pl.scalars[l][i] : 0.0f});
      if (i + 1 < line.size()) idx.insert(idx.end(), {base + static_cast<unsigned>(i), base + static_cast<unsigned>(i + 1)});
    }
  }
  if (idx.empty()) return absl::OkStatus();
  LineDraw d;
  d.paint = paint;
  d.width_px = pl.width;
  glCreateVertexArrays(1, &d.vao);
  glCreateBuffers(1, &d.vbo);
  glCreateBuffers(1, &d.ibo);
  glNamedBufferStorage(d.vbo, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), 0);
  glNamedBufferStorage(d.ibo, static_cast<GLsizeiptr>(idx.size() * sizeof(unsigned)), idx.data(), 0);
  glVertexArrayVertexBuffer(d.vao, 0, d.vbo, 0, 7 * sizeof(float));
  glVertexArrayElementBuffer(d.vao, d.ibo);
  const GLuint offsets[3] = {0, 3, 6}, sizes[3] = {3, 3, 1};
  for (GLuint a = 0; a < 3; ++a) {
    glEnableVertexArrayAttrib(d.vao, a);
    glVertexArrayAttribFormat(d.vao, a, static_cast<GLint>(sizes[a]), GL_FLOAT, GL_FALSE, offsets[a] * sizeof(float));
    glVertexArrayAttribBinding(d.vao, a, 0);
  }
  d.index_count = static_cast<GLsizei>(idx.size());
  out.lines.push_back(d);
  return absl::OkStatus();
}

constexpr int kInstanceFloats = kGlyphInstanceFloats;

// Reorders the instance records (kInstanceFloats each, position first) by the cell of a
// kCells^3 grid over their positions (counting sort, stable) and returns the non-empty cells.
// Why: llvmpipe tests depth before running the fragment shader, so drawing a dense field front to
// back skips the shading of most hidden glyphs; drawing whole cells in view order gets most of a
// per-frame sort's benefit (measured on the 100k-arrow bench: exact front-to-back 4.55 fps, random
// order 3.9-4.2, back to front 3.4-3.7) without re-sorting or re-uploading anything per frame.
// Grid size, same bench, 2026-12-16 (impostors, 2 runs each): 4^3 0.102 s per frame, 8^3 0.094-0.096,
// 12^3 0.085-0.088, 16^3 0.087-0.092, 24^3 0.093, 32^3 0.100-0.104 (more draws; and one per-frame
// index buffer in view order instead of a draw per cell was no faster at 16^3 and slower finer:
// nearby arrows drawn together keep the rasterizer's tiles in cache).
std::vector<GlyphDraw::Cell> SortIntoCells(std::vector<float>& data) {
  constexpr int kCells = 16;
  const size_t n = data.size() / kInstanceFloats;
  Bounds box;
  for (size_t i = 0; i < n; ++i) box.Add(Vec3f(data[i * kInstanceFloats], data[i * kInstanceFloats + 1], data[i * kInstanceFloats + 2]));
  const Vec3f extent = (box.hi - box.lo).cwiseMax(Vec3f::Constant(1e-30f));
  std::vector<int> cell_of(n);
  std::vector<GLuint> start(kCells * kCells * kCells + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    int c = 0;
    for (int a = 2; a >= 0; --a) {
      const float u = (data[i * kInstanceFloats + static_cast<size_t>(a)] - box.lo[a]) / extent[a];
      c = c * kCells + std::clamp(static_cast<int>(u * kCells), 0, kCells - 1);
    }
    cell_of[i] = c;
    ++start[static_cast<size_t>(c) + 1];
  }
  for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<float> sorted(data.size());
  std::vector<GLuint> next(start.begin(), start.end() - 1);
  for (size_t i = 0; i < n; ++i) {
    const size_t to = next[static_cast<size_t>(cell_of[i])]++;
    std::copy_n(&data[i * kInstanceFloats], kInstanceFloats, &sorted[to * kInstanceFloats]);
  }
  data.swap(sorted);
  std::vector<GlyphDraw::Cell> cells;
  for (int c = 0; c < kCells * kCells * kCells; ++c) {
    const GLuint first = start[static_cast<size_t>(c)], end = start[static_cast<size_t>(c) + 1];
    if (first == end) continue;
    const Vec3f index(static_cast<float>(c % kCells), static_cast<float>(c / kCells % kCells),
                      static_cast<float>(c / (kCells * kCells)));
    const Vec3f center = box.lo + (index + Vec3f::Constant(0.5f)).cwiseProduct(extent) / kCells;
    cells.push_back({center, first, static_cast<GLsizei>(end - first)});
  }
  return cells;
}

// Vertex array of instanced glyphs: the unit shape at binding 0 (position, normal, part + tint),
// the instance records at binding 1 (position, rotation columns, scale, colour, params).
GLuint GlyphVao(const GlyphUnit& unit, GLuint instance_vbo) {
  GLuint vao = 0;
  glCreateVertexArrays(1, &vao);
  glVertexArrayVertexBuffer(vao, 0, unit.vbo, 0, sizeof(GlyphVertex));
  glVertexArrayVertexBuffer(vao, 1, instance_vbo, 0, kInstanceFloats * sizeof(float));
  glVertexArrayBindingDivisor(vao, 1, 1);
  glVertexArrayElementBuffer(vao, unit.ibo);
  const GLuint voff[3] = {0, 3, 6}, vsize[3] = {3, 3, 2};
  for (GLuint a = 0; a < 3; ++a) {
    glEnableVertexArrayAttrib(vao, a);
    glVertexArrayAttribFormat(vao, a, static_cast<GLint>(vsize[a]), GL_FLOAT, GL_FALSE, voff[a] * sizeof(float));
    glVertexArrayAttribBinding(vao, a, 0);
  }
  const GLuint ioff[7] = {0, 3, 6, 9, 12, 15, 19}, isize[7] = {3, 3, 3, 3, 3, 4, 4};
  for (GLuint a = 0; a < 7; ++a) {
    glEnableVertexArrayAttrib(vao, 3 + a);
    glVertexArrayAttribFormat(vao, 3 + a, static_cast<GLint>(isize[a]), GL_FLOAT, GL_FALSE, ioff[a] * sizeof(float));
    glVertexArrayAttribBinding(vao, 3 + a, 1);
  }
  return vao;
}

absl::Status AddGlyphs(size_t index, const GlyphSet& gs, const std::array<GlyphUnit, kNumGlyphUnits>& units,
                       PreparedSceneImpl& out, Bounds& bounds, size_t& triangles) {
  const std::string label = Label("glyph set", index, gs.name);
  if (gs.instances.size() > kMaxGlyphInstances) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: %d instances exceed the limit of %d", label, gs.instances.size(), kMaxGlyphInstances));
  }
  if (!gs.scalars.empty() && gs.scalars.size() != gs.instances.size()) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: %d scalars for %d instances (must be 0 or equal)", label,
                                                      gs.scalars.size(), gs.instances.size()));
  }
  RETURN_IF_ERROR(CheckRange(label, gs.range_min, gs.range_max));
  const ColorMapId map = gs.color_map.value_or(DefaultColorMap(gs.kind));
  const float set_opacity = std::clamp(gs.opacity, 0.0f, 1.0f);
  std::array<std::vector<float>, 2> data;
  bool mirrored = false;
  Bounds positions;  // of the instance positions, and their summed length: the impostor choice
  double length = 0;
  for (size_t i = 0; i < gs.instances.size(); ++i) {
    const GlyphInstance& g = gs.instances[i];
    const Eigen::Vector4f q = g.rotation.coeffs();
    if (!Finite(g.position) || !Finite(g.scale) || !q.allFinite() || !g.color.allFinite() || !g.params.allFinite() ||
        (!gs.scalars.empty() && std::isnan(gs.scalars[i]))) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s: instance %d has a non-finite position, rotation, scale, colour, params or scalar", label, i));
    }
    if (q.squaredNorm() < 1e-12f) {
      return absl::InvalidArgumentError(absl::StrFormat("%s: instance %d has a zero quaternion", label, i));
    }
    mirrored |= g.scale.prod() < 0 || (gs.kind == GlyphKind::kBoxPlot && g.params[3] < g.params[2]);
    Rgba c = g.color;
    if (!gs.scalars.empty()) {
      const Vec3f m = MapScalar(map, gs.scalars[i], gs.range_min, gs.range_max, gs.reverse_map);
      c.head<3>() = m;
    }
    c = c.cwiseMax(0.0f).cwiseMin(1.0f);
    const int bucket = c[3] * set_opacity < 0.999f ? 1 : 0;
    const Eigen::Matrix3f r = g.rotation.normalized().toRotationMatrix();
    auto& d = data[static_cast<size_t>(bucket)];
    d.insert(d.end(), {g.position.x(), g.position.y(), g.position.z()});
    d.insert(d.end(), r.data(), r.data() + 9);
    d.insert(d.end(), {g.scale.x(), g.scale.y(), g.scale.z(), c[0], c[1], c[2], c[3]});
    d.insert(d.end(), {g.params[0], g.params[1], g.params[2], g.params[3]});
    float extent = g.scale.cwiseAbs().maxCoeff();
    if (gs.kind == GlyphKind::kBoxPlot) extent = std::max({extent, std::abs(g.params[0]), std::abs(g.params[2]), std::abs(g.params[3])});
    bounds.Add(g.position, extent);
    positions.Add(g.position);
    length += std::abs(g.scale.z());
  }
  if (gs.instances.empty()) return absl::OkStatus();
  GlyphDraw d;
  d.kind = gs.kind;
  d.lo = positions.lo;
  d.hi = positions.hi;
  d.mean_length = static_cast<float>(length / static_cast<double>(gs.instances.size()));
  d.unit = 2 * static_cast<int>(gs.kind) + (gs.instances.size() >= kLowDetailInstances ? 1 : 0);
  const GlyphUnit& unit = units[static_cast<size_t>(d.unit)];
  d.opacity = set_opacity;
  d.cull = !mirrored;
  for (size_t b = 0; b < 2; ++b) {
    if (data[b].empty()) continue;
    // Transparent instances need no order (weighted blended OIT does not write depth).
    if (b == 0 && data[b].size() / kInstanceFloats >= kLowDetailInstances) d.cells = SortIntoCells(data[b]);
    glCreateBuffers(1, &d.instance_vbo[b]);
    glNamedBufferStorage(d.instance_vbo[b], static_cast<GLsizeiptr>(data[b].size() * sizeof(float)), data[b].data(), 0);
    d.vao[b] = GlyphVao(unit, d.instance_vbo[b]);
    if (gs.kind == GlyphKind::kArrow) d.impostor_vao[b] = GlyphVao(units[kImpostorUnit], d.instance_vbo[b]);
    d.count[b] = static_cast<GLsizei>(data[b].size() / kInstanceFloats);
    if (b == 1) out.has_transparent = true;
  }
  triangles += gs.instances.size() * static_cast<size_t>(unit.index_count / 3);
  out.glyphs.push_back(d);
  return absl::OkStatus();
}

}  // namespace

PreparedSceneImpl::~PreparedSceneImpl() {
  for (MeshDraw& m : meshes) {
    glDeleteVertexArrays(1, &m.vao);
    glDeleteBuffers(1, &m.vbo);
    glDeleteBuffers(1, &m.ibo);
    glDeleteBuffers(1, &m.cull_ibo);
  }
  for (LineDraw& l : lines) {
    glDeleteVertexArrays(1, &l.vao);
    glDeleteBuffers(1, &l.vbo);
    glDeleteBuffers(1, &l.ibo);
  }
  for (GlyphDraw& g : glyphs) {
    glDeleteVertexArrays(2, g.vao.data());
    glDeleteVertexArrays(2, g.impostor_vao.data());
    glDeleteBuffers(2, g.instance_vbo.data());
  }
}

absl::StatusOr<std::unique_ptr<PreparedSceneImpl>> UploadScene(const Scene& scene,
                                                                const std::array<GlyphUnit, kNumGlyphUnits>& units) {
  if (scene.Empty()) {
    return absl::InvalidArgumentError("scene is empty: it has no meshes, polylines or glyph sets to draw");
  }
  auto out = std::make_unique<PreparedSceneImpl>();
  Bounds bounds;
  size_t triangles = 0;
  for (size_t i = 0; i < scene.meshes.size(); ++i) RETURN_IF_ERROR(AddMesh(i, scene.meshes[i], *out, bounds, triangles));
  for (size_t i = 0; i < scene.polylines.size(); ++i) {
    RETURN_IF_ERROR(AddPolylines(i, scene.polylines[i], *out, bounds, triangles));
  }
  for (size_t i = 0; i < scene.glyphs.size(); ++i) {
    RETURN_IF_ERROR(AddGlyphs(i, scene.glyphs[i], units, *out, bounds, triangles));
  }
  if (!bounds.Valid()) {
    return absl::InvalidArgumentError(
        "scene is empty: its objects hold no triangles, line segments or glyph instances");
  }
  for (const MeshDraw& m : out->meshes) out->has_transparent |= m.paint.Transparent();
  for (const LineDraw& l : out->lines) out->has_transparent |= l.paint.Transparent();
  for (size_t i = 0; i < scene.legends.size(); ++i) {
    RETURN_IF_ERROR(CheckRange(Label("legend", i, scene.legends[i].title), scene.legends[i].range_min,
                               scene.legends[i].range_max));
  }
  out->legends = scene.legends;
  out->SetBounds(bounds.lo, bounds.hi, triangles);
  return out;
}

}  // namespace clearflow::render
