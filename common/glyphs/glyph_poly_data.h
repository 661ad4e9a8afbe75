// A glyph set as geometry that leaves the server: one point with one vertex cell per glyph
// (ParaView opens the .vtp and its Glyph filter can draw it), and the point arrays
//   attribute  0 velocity, 1 vorticity, 2 strain
//   value      the region's mean: 3 components, or 9 when the set holds strain glyphs (row-major
//              tensor; a vector glyph's value then fills the first 3, the rest 0)
//   direction  unit orientation: the vector's direction, the strain rate's major principal axis
//   magnitude, radius, opacity, relevance, coherency, samples (see glyphs::Glyph)
#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "common/glyphs/glyph_layout.h"
#include "common/mesh/poly_data.h"

namespace clearflow::glyphs {

mesh::PolyData GlyphPolyData(const std::vector<Glyph>& glyphs);
// The inverse, for a glyph set read back (e.g. an imported .vtp): InvalidArgument naming the
// array that is missing or has the wrong component count.
absl::StatusOr<std::vector<Glyph>> GlyphsFromPolyData(const mesh::PolyData& poly);

}  // namespace clearflow::glyphs
