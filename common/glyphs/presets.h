// The glyph presets of the thesis' ch. 5 sec. 2, written out as transfer functions. The
// control points are set from the data, so one preset fits any dataset: with m the 99th
// percentile of |detector| over the sampled valid points (robust to a few extreme samples),
// a = 0.05 m and b = 0.25 m; below a a sample is irrelevant (no glyph: weak features would
// fill the domain), from b on fully opaque, linear between. u is the 99th percentile of the
// velocity magnitude.
//
// box (flow around a square cylinder):
//   velocity  where fast:       velocity_magnitude {(0.5 u, 0), (0.8 u, 1)}
//   vorticity where Q > 0:      q                  {(a, 0), (b, 1)}
//   strain    where Q < 0:      q                  {(-b, 1), (-a, 0)}
// manifold (flow through an exhaust manifold, main flow direction d):
//   velocity  against the main flow: velocity_along d {(-b, 1), (-a, 0)}
//   vorticity where lambda2 < 0:     lambda2         {(-b, 1), (-a, 0)}
//   strain    where Q < 0:           q               {(-b, 1), (-a, 0)}
// Every preset measures coherency by magnitude and orientation both.
#pragma once

#include "absl/strings/string_view.h"
#include <vector>

#include "absl/status/statusor.h"
#include "common/derived/derived_fields.h"
#include "common/glyphs/glyph_layout.h"

namespace clearflow::glyphs {

// "box" or "manifold"; anything else is InvalidArgument naming `preset`. `main_flow` is read by
// manifold only (InvalidArgument naming `main_flow` when zero or not finite there). `stride`
// is the sampling the percentiles are taken on.
absl::StatusOr<std::vector<AttributeLayout>> PresetLayout(absl::string_view preset,
                                                          const math::Vec3& main_flow,
                                                          const derived::DerivedFields& fields,
                                                          int stride);

}  // namespace clearflow::glyphs
