#include "common/glyphs/glyph_layout.h"

#include <chrono>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"

namespace clearflow::glyphs {
namespace {

constexpr std::array<absl::string_view, kNumGlyphAttributes> kNames = {"velocity", "vorticity",
                                                                       "strain"};

// The array each glyph kind shows.
absl::StatusOr<std::shared_ptr<const field::PointArray>> ValuesOf(
    GlyphAttribute attribute, const derived::DerivedFields& fields) {
  switch (attribute) {
    case GlyphAttribute::kVelocity: {
      auto velocity = fields.snapshot()->Velocity();
      if (!velocity.ok()) return velocity.status();
      return std::shared_ptr<const field::PointArray>(fields.snapshot(), *velocity);
    }
    case GlyphAttribute::kVorticity:
      return fields.Get(derived::Attribute::kVorticity);
    case GlyphAttribute::kStrain:
      break;
  }
  return fields.Get(derived::Attribute::kStrainRate);
}

}  // namespace

absl::string_view GlyphAttributeName(GlyphAttribute attribute) {
  return kNames[static_cast<int>(attribute)];
}

absl::StatusOr<GlyphAttribute> GlyphAttributeFromName(absl::string_view name,
                                                      absl::string_view field) {
  for (int a = 0; a < kNumGlyphAttributes; ++a) {
    if (kNames[a] == name) return static_cast<GlyphAttribute>(a);
  }
  return status::InvalidField(std::string(field), absl::StrCat("unknown glyph attribute '", name, "'; one of velocity, vorticity, strain"));
}

int DefaultStride(const math::Index3& dims) {
  const int64_t longest = dims.maxCoeff();
  return int(std::max<int64_t>(1, (longest + 31) / 32));
}

absl::Status ValidateGlyphLayoutParams(const GlyphLayoutParams& params) {
  if (!(params.threshold >= 0 && params.threshold <= 1)) {
    return status::InvalidField("threshold", absl::StrCat("the coherency threshold must lie in [0, 1], got ", params.threshold));
  }
  if (params.stride < 1) {
    return status::InvalidField("stride", absl::StrCat("must be >= 1 (every stride-th grid point), got ", params.stride));
  }
  constexpr int kMaxRadius = 64;
  if (params.max_radius < 1 || params.max_radius > kMaxRadius) {
    return status::InvalidField("max_radius", absl::StrCat("must lie in [1, ", kMaxRadius,
                                                   "] sample steps, got ", params.max_radius));
  }
  std::array<bool, kNumGlyphAttributes> seen{};
  for (size_t i = 0; i < params.attributes.size(); ++i) {
    const int a = static_cast<int>(params.attributes[i].attribute);
    if (seen[a]) {
      return status::InvalidField(absl::StrCat("attributes[", i, "].attribute"),
                                  absl::StrCat("'", kNames[a], "' is given twice"));
    }
    seen[a] = true;
  }
  return absl::OkStatus();
}

absl::StatusOr<GlyphLayout> ComputeGlyphLayout(const derived::DerivedFields& fields,
                                               const GlyphLayoutParams& params) {
  if (absl::Status valid = ValidateGlyphLayoutParams(params); !valid.ok()) return valid;
  const field::Snapshot& snapshot = *fields.snapshot();
  const field::UniformGrid& grid = snapshot.grid;
  const math::Index3 dims = grid.Dims();
  SampleLattice lattice;
  lattice.dims = (dims.array() - 1) / params.stride + 1;
  lattice.spacing = grid.spacing * double(params.stride);
  const double half_step = 0.5 * lattice.spacing.minCoeff();

  GlyphLayout layout;
  for (size_t a = 0; a < params.attributes.size(); ++a) {
    const auto begin = std::chrono::steady_clock::now();
    const AttributeLayout& spec = params.attributes[a];
    const std::string field = absl::StrCat("attributes[", a, "]");
    auto detector = DetectorField::Bind(spec.detector, fields, absl::StrCat(field, ".detector"));
    if (!detector.ok()) return detector.status();
    auto values = ValuesOf(spec.attribute, fields);
    if (!values.ok()) return values.status();
    const bool tensor = IsTensor(spec.attribute);
    const int components = tensor ? 9 : 3;

    // Relevance first: only samples with opacity > 0 go on.
    AttributeSummary summary;
    summary.attribute = spec.attribute;
    RelevantSamples relevant;
    relevant.tensor = tensor;
    std::vector<int64_t> grid_point;  // per relevant sample
    std::vector<double> detector_value;
    // The isotropy floor of strain samples needs the attribute's scale: one pass for it.
    double tensor_scale = 0;
    auto for_each_sample = [&](auto&& visit) {
      for (int64_t k = 0; k < lattice.dims.z(); ++k) {
        for (int64_t j = 0; j < lattice.dims.y(); ++j) {
          for (int64_t i = 0; i < lattice.dims.x(); ++i) {
            const int64_t p = grid.Index(i * params.stride, j * params.stride, k * params.stride);
            if (snapshot.IsValid(p)) visit(lattice.Node(i, j, k), p);
          }
        }
      }
    };
    for_each_sample([&](int64_t node, int64_t p) {
      ++summary.samples;
      const double d = detector->At(p);
      const double r = spec.relevance(d);
      if (!(r > 0)) return;
      relevant.nodes.push_back(node);
      relevant.relevance.push_back(r);
      grid_point.push_back(p);
      detector_value.push_back(d);
      if (tensor) {
        for (int c = 0; c < 9; ++c) tensor_scale = std::max(tensor_scale, double(std::abs((*values)->Tuple(p)[c])));
      }
    });
    relevant.features.reserve(grid_point.size());
    for (const int64_t p : grid_point) {
      relevant.features.push_back(tensor ? TensorFeature((*values)->Tuple(p), 1e-9 * tensor_scale)
                                         : VectorFeature((*values)->Tuple(p)));
    }
    summary.relevant = int64_t(relevant.nodes.size());

    PruningParams pruning{params.threshold, spec.measure, params.max_radius};
    const Partition partition = PruneIntoCoherentRegions(lattice, relevant, pruning);

    // One glyph per region: its mean value, mean detector and mean relevance, at the centroid
    // of its samples (a region that lost part of its sphere to earlier ones is centred on what
    // it holds, so glyphs overlap less).
    const size_t first = layout.glyphs.size();
    layout.glyphs.resize(first + partition.regions.size());
    std::vector<double> sum_value(partition.regions.size() * components, 0.0);
    std::vector<double> sum_detector(partition.regions.size(), 0.0);
    std::vector<math::Vec3> sum_position(partition.regions.size(), math::Vec3::Zero());
    auto position_of = [&](size_t s) {
      const math::Index3 ijk = lattice.IndexOf(relevant.nodes[s]) * int64_t(params.stride);
      return grid.Point(ijk.x(), ijk.y(), ijk.z());
    };
    for (size_t s = 0; s < partition.region_of.size(); ++s) {
      const int64_t r = partition.region_of[s];
      const float* v = (*values)->Tuple(grid_point[s]);
      for (int c = 0; c < components; ++c) sum_value[r * components + c] += v[c];
      sum_detector[r] += detector_value[s];
      sum_position[r] += position_of(s);
      layout.glyphs[first + r].relevance += relevant.relevance[s];
    }
    std::vector<double> extent(partition.regions.size(), 0.0);  // farthest sample from the centroid
    for (size_t s = 0; s < partition.region_of.size(); ++s) {
      const int64_t r = partition.region_of[s];
      const math::Vec3 centroid = sum_position[r] / double(partition.regions[r].samples);
      extent[r] = std::max(extent[r], (position_of(s) - centroid).norm());
    }
    for (size_t r = 0; r < partition.regions.size(); ++r) {
      const Region& region = partition.regions[r];
      Glyph& g = layout.glyphs[first + r];
      g.attribute = spec.attribute;
      const double count = double(region.samples);
      g.position = sum_position[r] / count;
      double norm2 = 0;
      for (int c = 0; c < components; ++c) {
        const double mean = sum_value[r * components + c] / count;
        g.value[c] = float(mean);
        norm2 += mean * mean;
      }
      g.magnitude = std::sqrt(norm2);
      g.radius = extent[r] + half_step;
      g.opacity = spec.relevance(sum_detector[r] / count);
      g.relevance /= count;
      g.coherency = region.coherency;
      g.samples = region.samples;
      summary.covered_samples += region.samples;
    }
    summary.glyphs = int64_t(partition.regions.size());
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    layout.attributes.push_back(summary);
  }
  return layout;
}

}  // namespace clearflow::glyphs
