// Multi-aspect glyph layout (thesis ch. 4 sec. 1, Paper B): velocity as arrows, vorticity as
// vorticity glyphs, the strain rate as ellipsoids, each shown only where its relevance transfer
// function over a feature detector is > 0, and thinned by coherency-based pruning into
// spherical regions, one glyph each. One pass per attribute: relevance decides first, and the
// pruning only ever sees the relevant samples.
#pragma once

#include <array>
#include <cstdint>
#include "absl/strings/string_view.h"
#include <vector>

#include "absl/status/statusor.h"
#include "common/derived/derived_fields.h"
#include "common/glyphs/coherent_regions.h"
#include "common/glyphs/detector.h"
#include "common/glyphs/transfer_function.h"

namespace clearflow::glyphs {

// The `attribute` point array of a glyph set: 0 velocity, 1 vorticity, 2 strain.
enum class GlyphAttribute { kVelocity = 0, kVorticity = 1, kStrain = 2 };
inline constexpr int kNumGlyphAttributes = 3;
absl::string_view GlyphAttributeName(GlyphAttribute attribute);  // "velocity", "vorticity", "strain"
absl::StatusOr<GlyphAttribute> GlyphAttributeFromName(absl::string_view name, absl::string_view field);
inline bool IsTensor(GlyphAttribute a) { return a == GlyphAttribute::kStrain; }

struct AttributeLayout {
  GlyphAttribute attribute = GlyphAttribute::kVelocity;
  Detector detector;
  TransferFunction relevance;
  CoherencyMeasure measure = CoherencyMeasure::kBoth;
};

// The sampling a glyph view gets unless asked otherwise: every stride-th point so that the
// longest axis has at most 32 samples (32^3 glyphs is already the cluttered regular grid of
// the thesis' Fig. 4.4a; more would be slower and no clearer).
int DefaultStride(const math::Index3& dims);

struct GlyphLayoutParams {
  std::vector<AttributeLayout> attributes;  // at most one per GlyphAttribute
  double threshold = 0.9;                   // tau in [0, 1]
  int stride = 1;                           // sample every stride-th grid point per axis, >= 1
  int max_radius = 8;                       // largest region radius, in sample steps, >= 1
};

struct Glyph {
  GlyphAttribute attribute = GlyphAttribute::kVelocity;
  math::Vec3 position = math::Vec3::Zero();  // the centroid of the region's samples
  std::array<float, 9> value{};              // the region's mean: 3 components, or 9 (strain)
  double magnitude = 0;   // |mean| (L2), Frobenius norm for the strain rate
  double radius = 0;      // world: farthest sample from the centroid, plus half a sample step
  double opacity = 0;     // the transfer function at the region's mean detector value
  double relevance = 0;   // mean relevance of the region's samples
  double coherency = 1;   // of the region's samples, by the attribute's measure
  int64_t samples = 1;    // relevant samples the glyph stands for
};

struct AttributeSummary {
  GlyphAttribute attribute = GlyphAttribute::kVelocity;
  int64_t samples = 0;          // lattice samples inspected (valid grid points)
  int64_t relevant = 0;         // with relevance > 0
  int64_t glyphs = 0;
  int64_t covered_samples = 0;  // relevant samples some glyph stands for (= relevant)
  double seconds = 0;           // relevance + pruning for this attribute
};

struct GlyphLayout {
  std::vector<Glyph> glyphs;  // grouped by attribute, in params order
  std::vector<AttributeSummary> attributes;
};

// InvalidArgument naming the field for tau outside [0, 1], stride or max_radius < 1, a repeated
// attribute, or a detector that does not bind (see DetectorField::Bind).
absl::Status ValidateGlyphLayoutParams(const GlyphLayoutParams& params);
absl::StatusOr<GlyphLayout> ComputeGlyphLayout(const derived::DerivedFields& fields,
                                               const GlyphLayoutParams& params);

}  // namespace clearflow::glyphs
