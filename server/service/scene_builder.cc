// BuildScene / BuildCamera: what Render did inline, shared with Interact. The checks that need
// only the message are request_checks.h's, so the fuzz targets run them too.
#include "server/service/scene_builder.h"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "absl/strings/str_cat.h"
#include "common/math/curve_frames.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "common/view/line_widths.h"
#include "common/glyphs/glyph_poly_data.h"
#include "server/render/renderer.h"
#include "server/service/box_plot_scene.h"
#include "server/service/glyph_scene.h"

namespace clearflow::server {
namespace {

// One scalar per point: the component for scalars, the magnitude otherwise; "NAME_magnitude"
// also names the magnitude of a vector array NAME. Errors name items[item].`field`.
absl::StatusOr<std::vector<float>> PointScalars(const SessionObject& object,
                                                const std::string& array_name, int item,
                                                const char* field = "color_by") {
  const mesh::DataArray* array = object.geometry.FindPointArray(array_name);
  constexpr std::string_view kMagnitude = "_magnitude";
  if (!array && array_name.size() > kMagnitude.size() &&
      std::string_view(array_name).substr(array_name.size() - kMagnitude.size()) == kMagnitude)
    array = object.geometry.FindPointArray(
        std::string_view(array_name).substr(0, array_name.size() - kMagnitude.size()));
  if (!array) {
    std::string known;
    for (const auto& a : object.geometry.point_data)
      absl::StrAppend(&known, known.empty() ? "" : ", ", a.name);
    return status::InvalidField(
        absl::StrCat("items[", item, "].", field),
        absl::StrCat("names no point array of object '", object.name, "' ('", array_name,
                     "'); it has: ", known),
        absl::StrCat("items[", item, "].", field, ": object '", object.name,
                     "' has no point array '", array_name, "'; it has: ", known));
  }
  std::vector<float> out(size_t(object.geometry.NumPoints()));
  const int nc = array->components;
  for (size_t p = 0; p < out.size(); ++p) {
    const float* v = &array->values[p * size_t(nc)];
    if (nc == 1) {
      out[p] = v[0];
    } else {
      double s = 0;
      for (int c = 0; c < nc; ++c) s += double(v[c]) * v[c];
      out[p] = float(std::sqrt(s));
    }
  }
  return out;
}

// Per-vertex opacity: the item's piecewise-linear transfer function (checked by
// CheckRenderItem) of its opacity_by array, clamped at the end points; NaN values are hidden.
absl::StatusOr<std::vector<float>> PointAlphas(const SessionObject& object,
                                               const v1::RenderItem& item, int i, double opacity) {
  ASSIGN_OR_RETURN(std::vector<float> values, PointScalars(object, item.opacity_by(), i, "opacity_by"));
  const int n = item.opacity_points_size() / 2;
  const auto value = [&](int k) { return item.opacity_points(2 * k); };
  const auto alpha = [&](int k) { return item.opacity_points(2 * k + 1); };
  for (float& v : values) {
    double a = 0;
    if (!std::isfinite(v)) a = 0;
    else if (v <= value(0)) a = alpha(0);
    else if (v >= value(n - 1)) a = alpha(n - 1);
    else
      for (int k = 1; k < n; ++k)
        if (v <= value(k)) {
          const double w = (v - value(k - 1)) / (value(k) - value(k - 1));
          a = (1 - w) * alpha(k - 1) + w * alpha(k);
          break;
        }
    v = float(std::clamp(a * opacity, 0.0, 1.0));
  }
  return values;
}

// A 3-component point array of `g` named `name`, or null.
const mesh::DataArray* Vector3Array(const mesh::PolyData& g, std::string_view name) {
  const mesh::DataArray* a = g.FindPointArray(name);
  return a != nullptr && a->components == 3 && a->values.size() == 3 * g.points.size() ? a : nullptr;
}

Eigen::Vector3f VectorAt(const mesh::DataArray& a, int64_t point) {
  const size_t o = 3 * size_t(point);
  return Eigen::Vector3f(a.values[o], a.values[o + 1], a.values[o + 2]);
}

}  // namespace

absl::StatusOr<render::Scene> BuildScene(SessionStore& sessions, const std::string& session,
                                         const RenderItems& items) {
  if (items.empty()) return status::InvalidField("items", "must name at least one object to draw");
  std::vector<std::shared_ptr<const SessionObject>> objects;
  for (int i = 0; i < items.size(); ++i) {
    const v1::RenderItem& item = items[i];
    auto object = sessions.GetObject(item.object());
    if (!object.ok()) {
      const std::string field = absl::StrCat("items[", i, "].object");
      const std::string message = absl::StrCat(field, ": ", object.status().message());
      if (object.status().code() == absl::StatusCode::kInvalidArgument)
        return status::InvalidField(field, std::string(object.status().message()), message);
      return absl::Status(object.status().code(), message);
    }
    if (!session.empty() && item.object().rfind(session + "/", 0) != 0)
      return status::InvalidField(
          absl::StrCat("items[", i, "].object"),
          absl::StrCat("'", item.object(), "' is not in session ", session));
    objects.push_back(*object);
  }

  // Scene size sets the automatic tube width (common/view: the visibility rays use the same).
  std::vector<const mesh::PolyData*> geometries;
  for (const auto& o : objects) geometries.push_back(&o->geometry);
  const float scene_size = view::SceneDiagonal(geometries);

  render::Scene scene;
  for (int i = 0; i < items.size(); ++i) {
    const v1::RenderItem& item = items[i];
    RETURN_IF_ERROR(CheckRenderItem(item, i));
    const SessionObject& object = *objects[size_t(i)];
    const bool is_lines = object.geometry.NumLines() > 0 && object.geometry.triangles.empty();
    render::ColorMapId map = is_lines ? render::ColorMapId::kYlOrRd : render::ColorMapId::kYlGnBu;
    if (!item.color_map().empty()) {
      ASSIGN_OR_RETURN(map, ParseColorMap(item.color_map(), i));
    }
    const double opacity = item.opacity() == 0 ? 1.0 : item.opacity();
    render::Coloring coloring;
    coloring.color_map = map;
    if (item.color_size() == 3)
      coloring.flat_color =
          render::Rgba(float(item.color(0)), float(item.color(1)), float(item.color(2)), 1.0f);
    std::vector<float> scalars;
    if (!item.color_by().empty()) {
      ASSIGN_OR_RETURN(scalars, PointScalars(object, item.color_by(), i));
      float smin = INFINITY, smax = -INFINITY;
      for (float v : scalars)
        if (std::isfinite(v)) smin = std::min(smin, v), smax = std::max(smax, v);
      if (smin > smax) smin = smax = 0;
      if (item.range_size() == 2) {
        smin = float(item.range(0));
        smax = float(item.range(1));
      }
      coloring.range_min = smin;
      coloring.range_max = smax;
      // Vertices with no value (sampled outside the grid, a dead particle) take the low end
      // rather than failing the picture.
      for (float& v : scalars)
        if (!std::isfinite(v)) v = smin;
      if (item.legend()) scene.legends.push_back({item.color_by(), map, false, smin, smax});
    }
    const auto& g = object.geometry;
    if (object.kind == "glyphs") {
      // Glyphs draw with their own kinds, scales and per-attribute colour maps (glyph_scene.h).
      ASSIGN_OR_RETURN(const std::vector<glyphs::Glyph> glyph_list, glyphs::GlyphsFromPolyData(g));
      AddGlyphSets(glyph_list, object.name, {float(opacity), item.legend(), false}, scene);
      continue;
    }
    if (object.kind == "statistics") {
      // Box plots of per-point family statistics (box_plot_scene.h).
      RETURN_IF_ERROR(AddBoxPlots(g, object.name, float(opacity), item.legend(), scene_size, scene));
      continue;
    }
    if (!g.triangles.empty()) {
      render::TriangleMesh mesh;
      mesh.name = object.name;
      mesh.positions = g.points;
      if (const mesh::DataArray* n = Vector3Array(g, "normals")) {
        mesh.normals.resize(g.points.size());
        for (size_t p = 0; p < mesh.normals.size(); ++p) mesh.normals[p] = VectorAt(*n, int64_t(p));
      }
      mesh.triangles.reserve(g.triangles.size());
      for (const auto& t : g.triangles)
        mesh.triangles.push_back({unsigned(t[0]), unsigned(t[1]), unsigned(t[2])});
      coloring.scalars = scalars;
      mesh.coloring = coloring;
      mesh.opacity = float(opacity);
      if (!item.opacity_by().empty()) {
        ASSIGN_OR_RETURN(mesh.alphas, PointAlphas(object, item, i, 1.0));
      }
      scene.meshes.push_back(std::move(mesh));
    }
    if (g.NumLines() > 0) {
      render::Polylines lines;
      lines.name = object.name;
      const v1::LineStyle style = item.line_style();  // known: CheckRenderItem
      const bool ribbon = style == v1::LINE_STYLE_RIBBON, lit_line = style == v1::LINE_STYLE_LINE;
      lines.style = ribbon ? render::LineStyle::kRibbon : lit_line ? render::LineStyle::kLitLine : render::LineStyle::kTube;
      lines.width = item.line_width() > 0 ? float(item.line_width())
                    : ribbon              ? view::AutomaticRibbonWidth(scene_size)
                    : lit_line            ? view::kAutomaticLitLinePixels
                                          : view::AutomaticTubeWidth(scene_size);
      // Ribbons: twisted with the flow when the curves carry velocity and vorticity, else across
      // their normals array, else (no normals) rotation-minimizing.
      const mesh::DataArray* velocity = ribbon ? Vector3Array(g, "velocity") : nullptr;
      const mesh::DataArray* vorticity = ribbon ? Vector3Array(g, "vorticity") : nullptr;
      const mesh::DataArray* given_normals = ribbon ? Vector3Array(g, "normals") : nullptr;
      for (int64_t l = 0; l < g.NumLines(); ++l) {
        const int64_t b = g.line_offsets[size_t(l)], e = g.line_offsets[size_t(l) + 1];
        if (e - b < 2) continue;  // an empty curve (seed outside the domain) draws nothing
        std::vector<Eigen::Vector3f> line, line_velocity, line_vorticity, line_normals;
        std::vector<float> line_scalars;
        for (int64_t k = b; k < e; ++k) {
          const int64_t p = g.line_connectivity[size_t(k)];
          line.push_back(g.points[size_t(p)]);
          if (!scalars.empty()) line_scalars.push_back(scalars[size_t(p)]);
          if (velocity && vorticity) {
            line_velocity.push_back(VectorAt(*velocity, p));
            line_vorticity.push_back(VectorAt(*vorticity, p));
          } else if (given_normals) {
            line_normals.push_back(VectorAt(*given_normals, p));
          }
        }
        if (velocity && vorticity)
          lines.normals.push_back(math::StreamRibbonNormals(line, line_velocity, line_vorticity));
        else if (given_normals)
          lines.normals.push_back(std::move(line_normals));
        lines.lines.push_back(std::move(line));
        if (!scalars.empty()) lines.scalars.push_back(std::move(line_scalars));
      }
      lines.coloring = coloring;
      lines.opacity = float(opacity);
      if (!lines.lines.empty()) scene.polylines.push_back(std::move(lines));
    }
  }
  if (scene.Empty())
    return absl::InvalidArgumentError("the items hold no drawable geometry (all curves empty?)");

  return scene;
}

absl::StatusOr<render::Camera> BuildCamera(const v1::Camera& c,
                                           const std::pair<render::Vec3f, render::Vec3f>& bounds,
                                           int width, int height) {
  RETURN_IF_ERROR(CheckCamera(c));
  render::Camera camera;
  camera.azimuth_deg = float(c.azimuth_deg());
  camera.elevation_deg = float(c.elevation_deg());
  camera.projection =
      c.orthographic() ? render::Projection::kOrthographic : render::Projection::kPerspective;
  const auto& [blo, bhi] = bounds;
  camera.FitToBounds(blo, bhi, float(width) / float(height));
  const double zoom = c.zoom() == 0 ? 1.0 : c.zoom();
  camera.distance /= float(zoom);
  camera.ortho_height /= float(zoom);
  if (c.has_pivot())
    camera.pivot =
        Eigen::Vector3f(float(c.pivot().x()), float(c.pivot().y()), float(c.pivot().z()));
  return camera;
}

}  // namespace clearflow::server
