#include "server/service/glyph_scene.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace clearflow::server {
namespace {

constexpr std::array<render::GlyphKind, glyphs::kNumGlyphAttributes> kKinds = {
    render::GlyphKind::kArrow, render::GlyphKind::kVorticity, render::GlyphKind::kStrainEllipsoid};
constexpr std::array<const char*, glyphs::kNumGlyphAttributes> kLegendTitles = {
    "|u|", "|omega|", "|S|"};  // short: a legend is as wide as its title

}  // namespace

void AddGlyphSets(const std::vector<glyphs::Glyph>& glyphs, absl::string_view name,
                  const GlyphStyle& style, render::Scene& scene) {
  for (int a = 0; a < glyphs::kNumGlyphAttributes; ++a) {
    const auto attribute = static_cast<glyphs::GlyphAttribute>(a);
    render::GlyphSet set;
    set.name = absl::StrCat(name, "/", glyphs::GlyphAttributeName(attribute));
    set.kind = kKinds[a];
    float largest = 0;
    double largest_eigen = 0;
    for (const glyphs::Glyph& g : glyphs) {
      if (g.attribute != attribute) continue;
      largest = std::max(largest, float(g.magnitude));
      if (attribute == glyphs::GlyphAttribute::kStrain) {
        for (int c : {0, 4, 8}) largest_eigen = std::max(largest_eigen, double(std::abs(g.value[c])));
        // The diagonal bounds no eigenvalue; the Frobenius norm does (|lambda| <= |S|_F).
        largest_eigen = std::max(largest_eigen, g.magnitude);
      }
    }
    const float gain = largest_eigen > 0 ? float(0.7 / largest_eigen) : 0.0f;
    for (const glyphs::Glyph& g : glyphs) {
      if (g.attribute != attribute) continue;
      const float alpha = style.ignore_opacity ? 1.0f : float(std::clamp(g.opacity, 0.0, 1.0));
      const render::Rgba color(1, 1, 1, alpha);
      const render::Vec3f centre = g.position.cast<float>();
      const float radius = float(g.radius);
      switch (attribute) {
        case glyphs::GlyphAttribute::kVelocity: {
          render::Vec3f v(g.value[0], g.value[1], g.value[2]);
          if (!(v.norm() > 0)) v = render::Vec3f::UnitZ();
          const float length = 1.6f * radius;
          const render::Vec3f direction = v.normalized();
          set.instances.push_back(
              render::ArrowGlyph(centre - 0.5f * length * direction, direction, length, length, color));
          break;
        }
        case glyphs::GlyphAttribute::kVorticity:
          set.instances.push_back(render::VorticityGlyph(
              centre, render::Vec3f(g.value[0], g.value[1], g.value[2]), 1.4f * radius, color));
          break;
        case glyphs::GlyphAttribute::kStrain: {
          Eigen::Matrix3f s;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) s(i, j) = g.value[3 * i + j];
          set.instances.push_back(render::StrainEllipsoid(centre, s, 0.45f * radius, gain, color));
          break;
        }
      }
      set.scalars.push_back(float(g.magnitude));
    }
    if (set.instances.empty()) continue;
    // Colour range 0 .. the 95th percentile of the magnitudes: near-wall extremes would otherwise
    // leave every other glyph at the pale end of the scale.
    std::vector<float> sorted = set.scalars;
    const size_t at = std::min(sorted.size() - 1, size_t(0.95 * double(sorted.size())));
    std::nth_element(sorted.begin(), sorted.begin() + at, sorted.end());
    const float top = sorted[at] > 0 ? sorted[at] : largest;
    set.range_min = 0;
    set.range_max = top > 0 ? top : 1;
    set.opacity = std::clamp(style.opacity, 0.0f, 1.0f);
    set.color_map = render::DefaultColorMap(set.kind);
    if (style.legend) {
      scene.legends.push_back({kLegendTitles[a], *set.color_map, false, set.range_min, set.range_max});
    }
    scene.glyphs.push_back(std::move(set));
  }
}

}  // namespace clearflow::server
