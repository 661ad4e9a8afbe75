#include "common/seeding/dense_streamlines.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/integrate/integral_curves.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"

namespace clearflow::seeding {

std::vector<Eigen::Vector3d> ResampleByArcLength(std::span<const Eigen::Vector3d> points, double spacing) {
  if (points.size() < 2 || !(spacing > 0)) return {};
  std::vector<double> s(points.size(), 0.0);
  for (size_t i = 1; i < points.size(); ++i) s[i] = s[i - 1] + (points[i] - points[i - 1]).norm();
  const double total = s.back();
  if (!(total > 0)) return {};
  const int64_t n = std::max<int64_t>(2, std::llround(total / spacing) + 1);
  std::vector<Eigen::Vector3d> out;
  out.reserve(size_t(n));
  size_t seg = 1;
  for (int64_t k = 0; k < n; ++k) {
    const double target = total * double(k) / double(n - 1);
    while (seg + 1 < points.size() && s[seg] < target) ++seg;
    const double span = s[seg] - s[seg - 1];
    const double w = span > 0 ? std::clamp((target - s[seg - 1]) / span, 0.0, 1.0) : 0.0;
    out.push_back(points[seg - 1] + w * (points[seg] - points[seg - 1]));
  }
  out.back() = points.back();
  return out;
}

absl::StatusOr<DenseStreamlines> TraceDenseStreamlines(const integrate::VelocitySource& source,
                                                       const SeedingPlane& plane, const DenseParams& params,
                                                       const OperationControl* control) {
  if (!(std::isfinite(params.half_length) && params.half_length > 0))
    return status::InvalidField("length", absl::StrCat("must be finite and > 0, got ", 2 * params.half_length));
  if (!(std::isfinite(params.step) && params.step > 0))
    return status::InvalidField("step", absl::StrCat("must be finite and > 0, got ", params.step));
  const double steps = std::ceil(params.half_length / params.step) + 1;
  if (steps > double(integrate::kMaxStepsLimit))
    return status::InvalidField("length", absl::StrCat("/ 2 / step = ", steps, " steps a way, above the limit of ",
                                                       integrate::kMaxStepsLimit));
  if (params.matrix_points < 2 || params.matrix_points > 100000)
    return status::InvalidField("matrix_points",
                                absl::StrCat("must be in [2, 100000], got ", params.matrix_points));

  integrate::CurveParams curve;
  curve.integrator.method = integrate::Method::kRK4;
  curve.integrator.step_unit = integrate::StepUnit::kLength;
  curve.integrator.step_size = params.step;
  curve.integrator.max_length = params.half_length;
  curve.integrator.max_steps = int64_t(steps);
  curve.direction = integrate::Direction::kBoth;
  curve.seed_time = params.seed_time;
  curve.num_threads = params.threads;
  const std::vector<Eigen::Vector3d> seeds = plane.Nodes();
  DenseStreamlines out;
  ASSIGN_OR_RETURN(out.traced, integrate::TraceStreamlinesToPolyData(source, seeds, curve, {}, control));

  out.resample_spacing = 2 * params.half_length / double(params.matrix_points - 1);
  out.node_row.assign(seeds.size(), -1);
  out.traced_points = out.traced.NumPoints();
  std::vector<Eigen::Vector3d> points;
  for (int64_t l = 0; l < out.traced.NumLines(); ++l) {
    const int64_t begin = out.traced.line_offsets[size_t(l)], end = out.traced.line_offsets[size_t(l) + 1];
    points.clear();
    for (int64_t k = begin; k < end; ++k)
      points.push_back(out.traced.points[size_t(out.traced.line_connectivity[size_t(k)])].cast<double>());
    std::vector<Eigen::Vector3d> resampled = ResampleByArcLength(points, out.resample_spacing);
    if (resampled.empty()) continue;
    out.node_row[size_t(l)] = out.resampled.size();
    out.resampled.Add(resampled);
  }
  return out;
}

}  // namespace clearflow::seeding
