// How a glyph set object (kind "glyphs", see common/glyphs/glyph_poly_data.h) is drawn: one
// render::GlyphSet per attribute with its own glyph kind and ColorBrewer scale (thesis ch. 4
// sec. 1: velocity arrows in blues, vorticity glyphs in reds, strain ellipsoids in greens),
// coloured by magnitude from 0 to the 95th percentile of the set's, each glyph as large as its region and as
// opaque as its relevance (order-independent transparency below 1), and a legend per attribute.
//   arrow       length 1.6 radius through the centre, along the mean velocity
//   vorticity   ring of diameter 1.4 radius in the plane normal to the mean vorticity
//   ellipsoid   base radius 0.45 radius, axes exp(gain * lambda_i) with gain = 0.7 / max |lambda|
//               over the set, so the most strained glyph stretches by e^0.7 = 2x (0.9 radius)
// so that every glyph stays inside its region's sphere.
#pragma once

#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "common/glyphs/glyph_layout.h"
#include "server/render/scene.h"

namespace clearflow::server {

struct GlyphStyle {
  float opacity = 1;           // multiplies every glyph's own opacity
  bool legend = false;         // one legend per attribute shown
  bool ignore_opacity = false;  // draw every glyph opaque (the regular-grid baseline)
};

// Appends one glyph set per attribute present in `glyphs` (named `name`/velocity, ...) and, with
// style.legend, its legend.
void AddGlyphSets(const std::vector<glyphs::Glyph>& glyphs, absl::string_view name,
                  const GlyphStyle& style, render::Scene& scene);

}  // namespace clearflow::server
