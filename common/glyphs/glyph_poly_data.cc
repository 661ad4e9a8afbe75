#include "common/glyphs/glyph_poly_data.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "absl/strings/str_cat.h"

namespace clearflow::glyphs {
namespace {

math::Vec3 Direction(const Glyph& g) {
  if (!IsTensor(g.attribute)) {
    const math::Vec3 v(g.value[0], g.value[1], g.value[2]);
    const double n = v.norm();
    return n > 0 ? math::Vec3(v / n) : math::Vec3::UnitX();
  }
  math::Mat3 t;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t(i, j) = 0.5 * (double(g.value[3 * i + j]) + g.value[3 * j + i]);
  Eigen::SelfAdjointEigenSolver<math::Mat3> solver;
  solver.computeDirect(t);
  return solver.eigenvectors().col(2);
}

}  // namespace

mesh::PolyData GlyphPolyData(const std::vector<Glyph>& glyphs) {
  mesh::PolyData poly;
  const size_t n = glyphs.size();
  bool any_tensor = false;
  for (const Glyph& g : glyphs) any_tensor = any_tensor || IsTensor(g.attribute);
  const int value_components = any_tensor ? 9 : 3;
  poly.points.resize(n);
  poly.verts.resize(n);
  for (size_t i = 0; i < n; ++i) {
    poly.points[i] = glyphs[i].position.cast<float>();
    poly.verts[i] = int64_t(i);
  }
  // PointArray appends to point_data: reserve first, or a later array would move (and dangle
  // the references to) the earlier ones.
  poly.point_data.reserve(9);
  auto& attribute = poly.PointArray("attribute", 1).values;
  auto& value = poly.PointArray("value", value_components).values;
  auto& direction = poly.PointArray("direction", 3).values;
  auto& magnitude = poly.PointArray("magnitude", 1).values;
  auto& radius = poly.PointArray("radius", 1).values;
  auto& opacity = poly.PointArray("opacity", 1).values;
  auto& relevance = poly.PointArray("relevance", 1).values;
  auto& coherency = poly.PointArray("coherency", 1).values;
  auto& samples = poly.PointArray("samples", 1).values;
  for (size_t i = 0; i < n; ++i) {
    const Glyph& g = glyphs[i];
    attribute[i] = float(static_cast<int>(g.attribute));
    const int own = IsTensor(g.attribute) ? 9 : 3;
    for (int c = 0; c < own; ++c) value[i * value_components + c] = g.value[c];
    const math::Vec3 d = Direction(g);
    for (int c = 0; c < 3; ++c) direction[i * 3 + c] = float(d[c]);
    magnitude[i] = float(g.magnitude);
    radius[i] = float(g.radius);
    opacity[i] = float(g.opacity);
    relevance[i] = float(g.relevance);
    coherency[i] = float(g.coherency);
    samples[i] = float(g.samples);
  }
  return poly;
}

absl::StatusOr<std::vector<Glyph>> GlyphsFromPolyData(const mesh::PolyData& poly) {
  const size_t n = poly.points.size();
  auto array = [&](const char* name, std::vector<int> components) -> absl::StatusOr<const mesh::DataArray*> {
    const mesh::DataArray* a = poly.FindPointArray(name);
    if (a == nullptr) return absl::InvalidArgumentError(absl::StrCat("glyph set: no point array '", name, "'"));
    bool fits = false;
    for (int c : components) fits = fits || (a->components == c && a->values.size() == n * size_t(c));
    if (!fits) {
      return absl::InvalidArgumentError(
          absl::StrCat("glyph set: point array '", name, "' has ", a->components,
                       " components and ", a->NumTuples(), " tuples for ", n, " points"));
    }
    return a;
  };
  auto attribute = array("attribute", {1});
  auto value = array("value", {3, 9});
  if (!attribute.ok()) return attribute.status();
  if (!value.ok()) return value.status();
  std::vector<Glyph> glyphs(n);
  for (size_t i = 0; i < n; ++i) {
    Glyph& g = glyphs[i];
    const float a = (*attribute)->values[i];
    if (!(a == 0 || a == 1 || a == 2)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "glyph set: attribute[", i, "] is ", a, "; 0 velocity, 1 vorticity or 2 strain"));
    }
    g.attribute = static_cast<GlyphAttribute>(int(a));
    const int stored = (*value)->components;
    if (IsTensor(g.attribute) && stored != 9) {
      return absl::InvalidArgumentError("glyph set: strain glyphs need a 9-component 'value'");
    }
    g.position = poly.points[i].cast<double>();
    for (int c = 0; c < (IsTensor(g.attribute) ? 9 : 3); ++c) g.value[c] = (*value)->values[i * stored + c];
  }
  const std::pair<const char*, double Glyph::*> scalars[] = {
      {"magnitude", &Glyph::magnitude}, {"radius", &Glyph::radius},
      {"opacity", &Glyph::opacity},     {"relevance", &Glyph::relevance},
      {"coherency", &Glyph::coherency}};
  for (const auto& [name, member] : scalars) {
    auto a = array(name, {1});
    if (!a.ok()) return a.status();
    for (size_t i = 0; i < n; ++i) glyphs[i].*member = (*a)->values[i];
  }
  auto samples = array("samples", {1});
  if (!samples.ok()) return samples.status();
  for (size_t i = 0; i < n; ++i) glyphs[i].samples = int64_t((*samples)->values[i]);
  return glyphs;
}

}  // namespace clearflow::glyphs
