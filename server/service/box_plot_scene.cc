#include "server/service/box_plot_scene.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace clearflow::server {

absl::Status AddBoxPlots(const mesh::PolyData& g, absl::string_view name, float opacity,
                         bool legend, float scene_size, render::Scene& scene) {
  const size_t n = g.points.size();
  const auto array = [&](const char* a, int components) -> const mesh::DataArray* {
    const mesh::DataArray* found = g.FindPointArray(a);
    return found && found->components == components && found->values.size() == n * size_t(components)
               ? found
               : nullptr;
  };
  const mesh::DataArray *mean = array("mean", 1), *median = array("median", 1),
                        *sigma = array("std_dev", 1), *q1 = array("q1", 1), *q3 = array("q3", 1),
                        *normals = array("normals", 3);
  if (!mean || !median || !sigma || !q1 || !q3)
    return absl::InvalidArgumentError(
        absl::StrCat("statistics object '", name,
                     "' lacks one of its point arrays mean, median, std_dev, q1, q3"));
  float lo = INFINITY, hi = -INFINITY, mean_lo = INFINITY, mean_hi = -INFINITY;
  for (size_t p = 0; p < n; ++p) {
    const float m = mean->values[p], s = sigma->values[p];
    if (!std::isfinite(m) || !std::isfinite(s)) continue;
    lo = std::min({lo, m - s, q1->values[p]});
    hi = std::max({hi, m + s, q3->values[p]});
    mean_lo = std::min(mean_lo, m);
    mean_hi = std::max(mean_hi, m);
  }
  render::GlyphSet set;
  set.name = std::string(name);
  set.kind = render::GlyphKind::kBoxPlot;
  set.opacity = std::clamp(opacity, 0.0f, 1.0f);
  if (!(lo <= hi)) return absl::OkStatus();  // no point with a value: nothing to draw
  const float span = hi > lo ? hi - lo : 1.0f;
  const float k = 0.15f * scene_size / span;  // world length per unit of the statistic
  // Lateral size from the spacing of the glyph points on the surface: about half of it.
  const float width = std::max(1e-6f, 0.5f * scene_size / std::sqrt(float(std::max<size_t>(n, 1))));
  for (size_t p = 0; p < n; ++p) {
    const float m = mean->values[p];
    if (!std::isfinite(m) || !std::isfinite(sigma->values[p])) continue;
    render::Vec3f axis = normals ? render::Vec3f(normals->values[3 * p], normals->values[3 * p + 1],
                                                 normals->values[3 * p + 2])
                                 : render::Vec3f::UnitZ();
    if (!(axis.norm() > 0) || !axis.allFinite()) axis = render::Vec3f::UnitZ();
    axis.normalize();
    render::GlyphInstance b;
    b.rotation = Eigen::Quaternionf::FromTwoVectors(render::Vec3f::UnitZ(), axis);
    b.position = g.points[p] + axis * (k * (m - lo) + 0.5f * width);
    b.scale = render::Vec3f(width, width, 1.0f);
    b.params = render::Vec4f(k * sigma->values[p], k * (median->values[p] - m),
                             k * (q1->values[p] - m), k * (q3->values[p] - m));
    set.instances.push_back(b);
    set.scalars.push_back(m);
  }
  set.range_min = mean_lo;
  set.range_max = mean_hi > mean_lo ? mean_hi : mean_lo + 1;
  set.color_map = render::DefaultColorMap(set.kind);
  if (legend)
    scene.legends.push_back({"mean", *set.color_map, false, set.range_min, set.range_max});
  if (!set.instances.empty()) scene.glyphs.push_back(std::move(set));
  return absl::OkStatus();
}

}  // namespace clearflow::server
