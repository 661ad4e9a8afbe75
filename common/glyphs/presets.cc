#include "common/glyphs/presets.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"

namespace clearflow::glyphs {
namespace {

// 99th percentile of |detector| over the sampled valid points (0 when there are none).
absl::StatusOr<double> Percentile99(const Detector& detector, const derived::DerivedFields& fields,
                                    int stride) {
  auto bound = DetectorField::Bind(detector, fields, "preset");
  if (!bound.ok()) return bound.status();
  const field::UniformGrid& grid = fields.snapshot()->grid;
  const math::Index3 dims = grid.Dims();
  std::vector<double> magnitudes;
  for (int64_t k = 0; k < dims.z(); k += stride) {
    for (int64_t j = 0; j < dims.y(); j += stride) {
      for (int64_t i = 0; i < dims.x(); i += stride) {
        const double v = bound->At(grid.Index(i, j, k));
        if (std::isfinite(v)) magnitudes.push_back(std::abs(v));
      }
    }
  }
  if (magnitudes.empty()) return 0.0;
  const size_t at = std::min(magnitudes.size() - 1, size_t(0.99 * double(magnitudes.size())));
  std::nth_element(magnitudes.begin(), magnitudes.begin() + at, magnitudes.end());
  return magnitudes[at];
}

// A positive width for control points, so a field that is zero everywhere still gets valid
// (strictly increasing) transfer functions.
double Positive(double a) { return a > 0 ? a : 1e-30; }

absl::StatusOr<AttributeLayout> Make(GlyphAttribute attribute, Detector detector,
                                     std::vector<ControlPoint> points) {
  auto tf = TransferFunction::Make(std::move(points), "preset");
  if (!tf.ok()) return tf.status();
  return AttributeLayout{attribute, std::move(detector), *std::move(tf), CoherencyMeasure::kBoth};
}

}  // namespace

absl::StatusOr<std::vector<AttributeLayout>> PresetLayout(absl::string_view preset,
                                                          const math::Vec3& main_flow,
                                                          const derived::DerivedFields& fields,
                                                          int stride) {
  stride = std::max(stride, 1);
  const Detector speed{"velocity_magnitude"}, q{"q"}, lambda2{"lambda2"};
  struct Ramp {
    double a, b;  // irrelevant below a, opaque from b
  };
  auto ramp_of = [&](const Detector& d) -> absl::StatusOr<Ramp> {
    auto p = Percentile99(d, fields, stride);
    if (!p.ok()) return p.status();
    const double a = Positive(0.05 * *p);
    return Ramp{a, std::max(0.25 * *p, 2 * a)};
  };
  auto r_q = ramp_of(q);
  if (!r_q.ok()) return r_q.status();
  std::vector<absl::StatusOr<AttributeLayout>> made;
  if (preset == "box") {
    auto u = Percentile99(speed, fields, stride);
    if (!u.ok()) return u.status();
    const double top = Positive(*u);
    made.push_back(Make(GlyphAttribute::kVelocity, speed, {{0.5 * top, 0}, {0.8 * top, 1}}));
    made.push_back(Make(GlyphAttribute::kVorticity, q, {{r_q->a, 0}, {r_q->b, 1}}));
    made.push_back(Make(GlyphAttribute::kStrain, q, {{-r_q->b, 1}, {-r_q->a, 0}}));
  } else if (preset == "manifold") {
    if (!main_flow.allFinite() || main_flow.norm() == 0) {
      return status::InvalidField("main_flow", "the manifold preset needs a finite, non-zero main-flow direction");
    }
    const Detector against{std::string(kVelocityAlong), main_flow};
    auto r_u = ramp_of(against);
    if (!r_u.ok()) return r_u.status();
    auto r_l2 = ramp_of(lambda2);
    if (!r_l2.ok()) return r_l2.status();
    made.push_back(Make(GlyphAttribute::kVelocity, against, {{-r_u->b, 1}, {-r_u->a, 0}}));
    made.push_back(Make(GlyphAttribute::kVorticity, lambda2, {{-r_l2->b, 1}, {-r_l2->a, 0}}));
    made.push_back(Make(GlyphAttribute::kStrain, q, {{-r_q->b, 1}, {-r_q->a, 0}}));
  } else {
    return status::InvalidField("preset", absl::StrCat("unknown preset '", preset, "'; one of box, manifold"));
  }
  std::vector<AttributeLayout> layouts;
  for (auto& m : made) {
    if (!m.ok()) return m.status();
    layouts.push_back(*std::move(m));
  }
  return layouts;
}

}  // namespace clearflow::glyphs
