// Plain scene data handed to the renderer: triangle meshes, polylines and instanced glyph sets.
// No dataset or transport knowledge: the server fills these from whatever it computed.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "server/render/color_map.h"

namespace clearflow::render {

using Vec3f = Eigen::Vector3f;
using Vec4f = Eigen::Vector4f;
using Rgba = Eigen::Vector4f;  // linear 0..1 components, alpha = opacity

// How a surface or line is coloured: one flat colour, or a scalar per vertex looked up in a
// colour map over [range_min, range_max] (values outside are clamped to the end colours).
struct Coloring {
  Rgba flat_color = Rgba(0.8f, 0.8f, 0.8f, 1.0f);
  std::vector<float> scalars;  // empty -> flat colour; otherwise one per vertex
  ColorMapId color_map = ColorMapId::kYlGnBu;
  bool reverse_map = false;
  float range_min = 0.0f;
  float range_max = 1.0f;
};

// Indexed triangle mesh. Normals are optional: if empty, smooth (area-weighted) vertex normals are
// computed. Opacity < 1 sends the mesh through the order-independent transparency pass.
struct TriangleMesh {
  std::string name;  // used in error messages
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;  // empty or positions.size()
  std::vector<std::array<unsigned, 3>> triangles;
  Coloring coloring;
  float opacity = 1.0f;
  // Empty, or one opacity in [0, 1] per vertex (multiplies `opacity`; interpolated across each
  // triangle): focus+context by a transfer function of an attribute (thesis Fig. 4.10). Any
  // value below 1 sends the mesh through the order-independent transparency pass.
  std::vector<float> alphas;
};

enum class LineStyle {
  kLitLine,  // screen-space band `width` pixels wide, illuminated-lines shading (tangent based)
  kTube,     // world-space tube of radius `width / 2`, Blinn-Phong shaded
  kRibbon,   // world-space band `width` wide across `normals` (two-sided Blinn-Phong): stream ribbons
};

// One or more polylines (each a vertex list; consecutive vertices are joined).
struct Polylines {
  std::string name;
  std::vector<std::vector<Vec3f>> lines;
  // Per-vertex scalars, one vector per line (same lengths as `lines`), or empty for a flat colour.
  std::vector<std::vector<float>> scalars;
  Coloring coloring;  // coloring.scalars is ignored here: use `scalars`
  LineStyle style = LineStyle::kTube;
  float width = 0.02f;  // pixels for kLitLine, world units (diameter / band width) for kTube / kRibbon
  // kRibbon: per-vertex surface normals, one vector per line (same lengths as `lines`; each made
  // perpendicular to the curve), e.g. math::StreamRibbonNormals; empty: rotation-minimizing ones.
  std::vector<std::vector<Vec3f>> normals;
  int tube_sides = 8;
  float opacity = 1.0f;
};

// Glyph kinds (thesis Fig. 4.1 and 4.10). Each glyph is a unit shape in local coordinates, placed
// by `rotation * diag(scale) * local + position`:
//  kArrow: shaft + cone along local +z from 0 to 1 (scale.z = length, scale.x/y = thickness).
//  kVorticity: a ring of radius 0.5 in the local xy plane with two arrowheads running
//    counter-clockwise about +z (right-hand rule: local z should be along omega) and a thin axis.
//  kStrainEllipsoid: unit sphere; use StrainEllipsoid() below to get axes and radii from S.
//  kBoxPlot: statistics along local +z, with `params` = (sigma, median - mean, q1 - mean,
//    q3 - mean) in world units: a sphere for the mean at the origin, two dark circles at
//    mean +- sigma, a flat square for the median and an elongated square cylinder over the IQR.
//    scale.x / scale.y set the lateral size (sphere radius = scale.x / 2).
enum class GlyphKind { kArrow, kVorticity, kStrainEllipsoid, kBoxPlot };

struct GlyphInstance {
  Vec3f position = Vec3f::Zero();
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
  Vec3f scale = Vec3f::Ones();
  Rgba color = Rgba(1, 1, 1, 1);  // used when GlyphSet::scalars is empty
  // kBoxPlot: see GlyphKind. kStrainEllipsoid: eigenvalues (l1, l2, l3, 0) in the local axis order;
  // negative ones (compression) get hatched rings (see StrainEllipsoid()).
  Vec4f params = Vec4f::Zero();
};

struct GlyphSet {
  std::string name;
  GlyphKind kind = GlyphKind::kArrow;
  std::vector<GlyphInstance> instances;
  // Optional per-instance scalar (e.g. |u|, |omega|, ||S||_F); overrides instance colours, keeping
  // each instance's alpha. The colour map defaults to the kind's scheme (DefaultColorMap).
  std::vector<float> scalars;
  std::optional<ColorMapId> color_map;
  bool reverse_map = false;
  float range_min = 0.0f;
  float range_max = 1.0f;
  float opacity = 1.0f;  // multiplies each instance's alpha
};

// Colour legend drawn into the image: a vertical bar with the map and min / max labels.
struct Legend {
  std::string title;  // printable ASCII; drawn above the bar
  ColorMapId color_map = ColorMapId::kYlGnBu;
  bool reverse_map = false;
  float range_min = 0.0f;
  float range_max = 1.0f;
};

struct Scene {
  std::vector<TriangleMesh> meshes;
  std::vector<Polylines> polylines;
  std::vector<GlyphSet> glyphs;
  std::vector<Legend> legends;  // stacked from the right edge

  bool Empty() const { return meshes.empty() && polylines.empty() && glyphs.empty(); }
};

// Default colour scheme per glyph kind, so dense mixed glyph fields stay distinguishable
// (thesis Sec. 4: a different ColorBrewer scale per attribute).
ColorMapId DefaultColorMap(GlyphKind kind);

// Strain-rate ellipsoid from a symmetric tensor S. Axes = eigenvectors of S; radius along
// eigenvector i = base_radius * exp(gain * lambda_i). The exponential keeps every radius positive,
// so a compressive direction (lambda < 0) shrinks below base_radius instead of collapsing or
// inverting, and an incompressible flow (sum lambda = 0) keeps the volume of the base sphere. The
// eigenvalues go into `params`, and the shader hatches the surface around compressive axes with
// dark rings, so compression and expansion are told apart even at equal radii.
GlyphInstance StrainEllipsoid(const Vec3f& position, const Eigen::Matrix3f& strain,
                              float base_radius, float gain, const Rgba& color);

// Arrow from a vector: rotation maps +z onto v, length = |v| * length_scale.
GlyphInstance ArrowGlyph(const Vec3f& position, const Vec3f& v, float length_scale,
                         float thickness, const Rgba& color);

// Vorticity glyph: ring in the plane normal to omega, axis along omega.
GlyphInstance VorticityGlyph(const Vec3f& position, const Vec3f& omega, float diameter,
                             const Rgba& color);

}  // namespace clearflow::render
