#include "common/seeding/similarity_curves.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"

namespace clearflow::seeding {
namespace {

// A tensor line that meets a degenerate point of the field (where the two eigenvalues cross and
// the eigenvectors swap) turns sharply there: sign continuity alone lets it fold back and run to
// and fro between two such points. The line is cut where its direction turns by more than
// kMaxTurnDegrees in one step, on both sides of its start.
constexpr double kMaxTurnDegrees = 45;

TensorLine TrimAtTurns(const TensorLine& line) {
  const size_t n = line.points.size();
  if (n < 3) return line;
  const double cos_max = std::cos(kMaxTurnDegrees * M_PI / 180);
  auto turned = [&](size_t a, size_t b, size_t c) {
    const Eigen::Vector2d u = line.points[b] - line.points[a], v = line.points[c] - line.points[b];
    const double nu = u.norm(), nv = v.norm();
    return nu > 0 && nv > 0 && u.dot(v) < cos_max * nu * nv;
  };
  const size_t start = size_t(line.start_index);
  size_t last = n - 1, first = 0;
  for (size_t k = start + 1; k + 1 < n; ++k)
    if (k >= 1 && turned(k - 1, k, k + 1)) {
      last = k;
      break;
    }
  for (size_t k = start; k >= 1 && k + 1 < n; --k)
    if (turned(k - 1, k, k + 1)) {
      first = k;
      break;
    }
  if (first == 0 && last == n - 1) return line;
  TensorLine out = line;
  out.points.assign(line.points.begin() + std::ptrdiff_t(first), line.points.begin() + std::ptrdiff_t(last) + 1);
  out.metric_length.clear();
  for (size_t k = first; k <= last; ++k) out.metric_length.push_back(line.metric_length[k] - line.metric_length[first]);
  out.start_index = int64_t(start - first);
  out.length = 0;
  for (size_t k = 1; k < out.points.size(); ++k) out.length += (out.points[k] - out.points[k - 1]).norm();
  if (first > 0) out.backward_end = TensorLineEnd::kDegenerate;
  if (last < n - 1) out.forward_end = TensorLineEnd::kDegenerate;
  return out;
}

// The point at metric length m along `line` (interpolated between its points).
Eigen::Vector2d AtMetric(const TensorLine& line, double m) {
  const std::vector<double>& s = line.metric_length;
  if (m <= s.front()) return line.points.front();
  if (m >= s.back()) return line.points.back();
  const size_t k = size_t(std::upper_bound(s.begin(), s.end(), m) - s.begin());
  const double span = s[k] - s[k - 1];
  const double w = span > 0 ? (m - s[k - 1]) / span : 0.0;
  return line.points[k - 1] + w * (line.points[k] - line.points[k - 1]);
}

// The centres of the further surfaces: positions m0 + j * delta (j = +-1, +-2, ...: nearest the
// point of interest first) inside the line's metric range, delta = range / count, so the count
// centres (the point of interest among them) split the line's dissimilarity evenly.
std::vector<double> SpreadAlong(double m0, double total, int count) {
  std::vector<double> out;
  const double delta = total / double(count);
  for (int j = 1; int(out.size()) < count - 1 && j <= 2 * count; ++j)
    for (const int sign : {1, -1}) {
      const double m = m0 + sign * j * delta;
      if (int(out.size()) < count - 1 && m >= -1e-12 * total && m <= total * (1 + 1e-12)) out.push_back(m);
    }
  return out;
}

}  // namespace

absl::StatusOr<SimilarityCurves> TraceSimilarityCurves(const SimilarityField& field, const SeedingPlane& plane,
                                                       const SimilarityCurveParams& params) {
  if (params.count < 1 || params.count > kMaxSeedSurfaces)
    return status::InvalidField("count", absl::StrCat("must be in [1, ", kMaxSeedSurfaces, "], got ", params.count));
  if (!(std::isfinite(params.width) && params.width > 0))
    return status::InvalidField("width", absl::StrCat("must be finite and > 0, got ", params.width));
  const Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  if (!TensorAt(field, origin))
    return absl::FailedPreconditionError(
        "point: the similarity tensor is undefined there (the streamlines of the point and its neighbours are "
        "missing: it lies in a solid, at a wall or where the flow leaves at once)");
  TensorLineParams line_params;
  line_params.eigenvector = Eigenvector::kMin;
  line_params.step = params.step > 0 ? params.step : 0.25 * plane.Spacing();
  line_params.half_length = params.width / 2;
  if (absl::Status s = line_params.Validate(); !s.ok()) return status::WithFieldPrefix(s, "tensor_");

  SimilarityCurves out;
  auto add_min_line = [&](const Eigen::Vector2d& centre) {
    absl::StatusOr<TensorLine> line = TraceTensorLine(field, centre, line_params);
    if (line.ok()) *line = TrimAtTurns(*line);
    out.centres.push_back(centre);
    if (line.ok() && line->points.size() >= 2) {
      out.curves.push_back(line->points);
      out.stops.emplace_back(std::string(TensorLineEndName(line->backward_end)),
                             std::string(TensorLineEndName(line->forward_end)));
      return;
    }
    // No preferred direction at the centre: a straight segment along u, clipped to the plane.
    const double h = std::min(params.width / 2, plane.half_side);
    Eigen::Vector2d a = centre - h * Eigen::Vector2d::UnitX(), b = centre + h * Eigen::Vector2d::UnitX();
    a.x() = std::max(a.x(), -plane.half_side);
    b.x() = std::min(b.x(), plane.half_side);
    out.curves.push_back({a, b});
    out.stops.emplace_back("degenerate", "degenerate");
  };
  add_min_line(origin);
  if (params.count == 1) return out;

  TensorLineParams max_params = line_params;
  max_params.eigenvector = Eigenvector::kMax;
  max_params.half_length = 2 * plane.half_side * std::sqrt(2.0);  // to the plane's edge
  const absl::StatusOr<TensorLine> traced_max = TraceTensorLine(field, origin, max_params);
  const TensorLine max_line = traced_max.ok() ? TrimAtTurns(*traced_max) : TensorLine();
  out.max_line = max_line.points;
  if (max_line.points.size() < 2 || !(max_line.metric_length.back() > 0)) {
    // No dissimilarity to follow (a uniform flow): spread evenly along the plane's v axis instead.
    const double delta = 2 * plane.half_side / double(params.count);
    for (int j = 1; int(out.centres.size()) < params.count && j <= params.count; ++j)
      for (const int sign : {1, -1})
        if (int(out.centres.size()) < params.count && j * delta <= plane.half_side)
          add_min_line(Eigen::Vector2d(0, sign * j * delta));
    return out;
  }
  const double m0 = max_line.metric_length[size_t(max_line.start_index)];
  for (const double m : SpreadAlong(m0, max_line.metric_length.back(), params.count))
    add_min_line(AtMetric(max_line, m));
  return out;
}

}  // namespace clearflow::seeding
