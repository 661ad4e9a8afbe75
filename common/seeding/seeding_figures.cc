#include "common/seeding/seeding_figures.h"

#include "absl/strings/str_cat.h"
#include "common/integrate/integral_curves.h"
#include "common/seeding/dense_streamlines.h"
#include "common/seeding/hausdorff.h"
#include "common/seeding/surface_intersections.h"
#include "common/splitting/split_visibility.h"
#include "common/status/status_macros.h"

namespace clearflow::seeding {
namespace {

// The streamlines of every seeding curve (curve index per row), points as traced.
absl::StatusOr<std::pair<CurveSet, std::vector<int>>> CurveStreamlines(
    const integrate::VelocitySource& source, std::span<const std::vector<Eigen::Vector3d>> curves,
    const FigureParams& params, const OperationControl* control) {
  std::vector<Eigen::Vector3d> seeds;
  std::vector<int> owner;
  for (size_t c = 0; c < curves.size(); ++c) {
    const double spacing = [&] {
      double length = 0;
      for (size_t i = 1; i < curves[c].size(); ++i) length += (curves[c][i] - curves[c][i - 1]).norm();
      return length / double(std::max(1, params.streamlines_per_curve - 1));
    }();
    std::vector<Eigen::Vector3d> along = ResampleByArcLength(curves[c], spacing);
    if (along.empty() && !curves[c].empty()) along = {curves[c].front()};
    for (const Eigen::Vector3d& p : along) {
      seeds.push_back(p);
      owner.push_back(int(c));
    }
  }
  integrate::CurveParams curve;
  curve.integrator.method = integrate::Method::kRK4;
  curve.integrator.step_unit = integrate::StepUnit::kLength;
  curve.integrator.step_size = params.step;
  curve.integrator.max_length = params.half_length;
  curve.integrator.max_steps = int64_t(std::ceil(params.half_length / params.step)) + 1;
  curve.direction = integrate::Direction::kBoth;
  curve.seed_time = params.seed_time;
  curve.num_threads = params.threads;
  ASSIGN_OR_RETURN(const integrate::CurveSet traced,
                   integrate::TraceStreamlines(source, seeds, curve, {}, control));
  CurveSet out;
  std::vector<int> rows;
  std::vector<Eigen::Vector3d> points;
  for (size_t i = 0; i < traced.curves.size(); ++i) {
    points.clear();
    for (const integrate::CurveVertex& v : traced.curves[i].vertices) points.push_back(v.position);
    if (points.empty()) continue;
    out.Add(points);
    rows.push_back(owner[i]);
  }
  return std::pair{std::move(out), std::move(rows)};
}

}  // namespace

absl::StatusOr<SeedingFigures> MeasureSeeding(const integrate::VelocitySource& source,
                                              std::span<const mesh::PolyData> surfaces,
                                              std::span<const std::vector<Eigen::Vector3d>> curves,
                                              const FigureParams& params, const OperationControl* control) {
  SeedingFigures out;
  out.views = params.views;
  std::vector<mesh::PolyData> drawn;
  for (const mesh::PolyData& s : surfaces)
    if (!s.triangles.empty()) drawn.push_back(s);
  if (drawn.empty()) return absl::InvalidArgumentError("no surface has triangles: nothing to measure");
  ASSIGN_OR_RETURN(const splitting::VisibilitySummary seen,
                   splitting::MeasureVisibility(drawn, params.views, params.width, params.height, control));
  out.depth_complexity_mean = seen.depth_complexity_mean;
  out.visible_area_fraction = seen.visible_area_fraction;
  out.occluded_fraction = seen.occluded_fraction;

  ASSIGN_OR_RETURN(const IntersectionCounts crossings, CountIntersections(drawn));
  out.self_intersections = crossings.self;
  out.mutual_intersections = crossings.mutual;

  if (curves.size() >= 2) {
    ASSIGN_OR_RETURN(auto lines, CurveStreamlines(source, curves, params, control));
    const auto& [set, owner] = lines;
    if (set.size() >= 2) {
      ASSIGN_OR_RETURN(const Eigen::MatrixXd h, HausdorffMatrix(set, params.threads));
      const int n = int(curves.size());
      std::vector<double> sum(size_t(n) * n, 0.0), count(size_t(n) * n, 0.0);
      for (int64_t i = 0; i < set.size(); ++i)
        for (int64_t j = i + 1; j < set.size(); ++j) {
          const int a = owner[size_t(i)], b = owner[size_t(j)];
          if (a == b) continue;
          const size_t key = size_t(std::min(a, b)) * n + size_t(std::max(a, b));
          sum[key] += h(i, j);
          count[key] += 1;
        }
      double total = 0;
      int pairs = 0;
      for (size_t k = 0; k < sum.size(); ++k)
        if (count[k] > 0) {
          total += sum[k] / count[k];
          ++pairs;
        }
      out.redundancy = pairs ? total / pairs : 0.0;
      out.redundancy_relative = params.surface_width > 0 ? out.redundancy / params.surface_width : 0.0;
    }
  }
  return out;
}

}  // namespace clearflow::seeding
