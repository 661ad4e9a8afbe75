#include "common/surface/timed_attributes.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "absl/strings/str_cat.h"
#include "common/field/trilinear_sampler.h"

namespace clearflow::surface {
namespace {

// The two steps around t and the weight of the upper one; nullopt outside [times.front(),
// times.back()] (a single step answers every t).
struct StepBracket {
  size_t lower = 0, upper = 0;
  double weight = 0;
};
std::optional<StepBracket> BracketOf(const std::vector<double>& times, double t) {
  if (times.size() == 1) return StepBracket{};
  if (!(t >= times.front() && t <= times.back())) return std::nullopt;
  const size_t upper =
      std::min(size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin()),
               times.size() - 1);
  const size_t lower = upper - 1;
  const double span = times[upper] - times[lower];
  return StepBracket{lower, upper, std::clamp((t - times[lower]) / span, 0.0, 1.0)};
}

// Samples one attribute at every vertex; `time_of(v)` gives vertex v's time.
template <typename TimeOf>
void SampleOne(const TimedAttribute& a, TimeOf time_of, mesh::PolyData* mesh) {
  std::vector<field::TrilinearSampler> samplers;
  for (size_t k = 0; k < a.steps.size(); ++k)
    samplers.emplace_back(a.steps[k]->grid, *a.arrays[k], a.steps[k]->valid);
  const int nc = a.arrays.front()->components();
  mesh::DataArray out{a.name, nc, {}};
  out.values.assign(mesh->points.size() * size_t(nc), NAN);
  double lo[9], hi[9];
  for (size_t v = 0; v < mesh->points.size(); ++v) {
    const std::optional<StepBracket> b = BracketOf(a.times, time_of(v));
    if (!b) continue;
    const math::Vec3 p = mesh->points[v].cast<double>();
    if (samplers[b->lower].Sample(p, lo) != field::SampleOutcome::kInside) continue;
    if (b->upper != b->lower &&
        samplers[b->upper].Sample(p, hi) != field::SampleOutcome::kInside)
      continue;
    for (int c = 0; c < nc; ++c) {
      const double value =
          b->upper == b->lower ? lo[c] : (1 - b->weight) * lo[c] + b->weight * hi[c];
      out.values[v * size_t(nc) + size_t(c)] = float(value);
    }
  }
  // Replace an array of the same name (a surface's own `velocity`, say) rather than doubling it.
  for (mesh::DataArray& existing : mesh->point_data)
    if (existing.name == out.name) {
      existing = std::move(out);
      return;
    }
  mesh->point_data.push_back(std::move(out));
}

}  // namespace

absl::Status CheckTimedAttribute(const TimedAttribute& a) {
  if (a.steps.empty())
    return absl::InvalidArgumentError(absl::StrCat("attribute '", a.name, "' has no time steps"));
  if (a.times.size() != a.steps.size() || a.arrays.size() != a.steps.size())
    return absl::InvalidArgumentError(absl::StrCat(
        "attribute '", a.name, "': ", a.times.size(), " times, ", a.steps.size(), " steps and ",
        a.arrays.size(), " arrays (must be equal)"));
  for (size_t k = 0; k < a.steps.size(); ++k) {
    if (a.steps[k] == nullptr || a.arrays[k] == nullptr)
      return absl::InvalidArgumentError(
          absl::StrCat("attribute '", a.name, "': step ", k, " has no data"));
    if (a.arrays[k]->NumTuples() != a.steps[k]->grid.NumPoints())
      return absl::InvalidArgumentError(absl::StrCat(
          "attribute '", a.name, "': step ", k, " has ", a.arrays[k]->NumTuples(),
          " tuples, its grid ", a.steps[k]->grid.NumPoints(), " points"));
    if (a.arrays[k]->components() != a.arrays[0]->components())
      return absl::InvalidArgumentError(absl::StrCat(
          "attribute '", a.name, "': step ", k, " has ", a.arrays[k]->components(),
          " components, step 0 has ", a.arrays[0]->components()));
    if (k > 0 && !(a.times[k] > a.times[k - 1]))
      return absl::InvalidArgumentError(absl::StrCat(
          "attribute '", a.name, "': step times must increase (", a.times[k - 1], " then ",
          a.times[k], ")"));
  }
  return absl::OkStatus();
}

void SampleTimedAttributes(std::span<const TimedAttribute> attributes, double time,
                           mesh::PolyData* mesh) {
  for (const TimedAttribute& a : attributes)
    SampleOne(a, [time](size_t) { return time; }, mesh);
}

void SampleTimedAttributes(std::span<const TimedAttribute> attributes,
                           std::span<const double> vertex_times, mesh::PolyData* mesh) {
  for (const TimedAttribute& a : attributes)
    SampleOne(a, [&](size_t v) { return v < vertex_times.size() ? vertex_times[v] : NAN; }, mesh);
}

}  // namespace clearflow::surface
