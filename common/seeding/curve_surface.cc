#include "common/seeding/curve_surface.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "common/surface/stream_surface.h"

namespace clearflow::seeding {

mesh::PolyData ConcatenateMeshes(std::span<const mesh::PolyData> parts) {
  mesh::PolyData out;
  if (parts.empty()) return out;
  std::vector<mesh::DataArray> arrays;
  for (const mesh::DataArray& a : parts[0].point_data) {
    const bool everywhere = std::all_of(parts.begin(), parts.end(), [&](const mesh::PolyData& p) {
      const mesh::DataArray* b = p.FindPointArray(a.name);
      return b && b->components == a.components;
    });
    if (everywhere) arrays.push_back({a.name, a.components, {}});
  }
  for (const mesh::PolyData& part : parts) {
    const int64_t offset = out.NumPoints();
    out.points.insert(out.points.end(), part.points.begin(), part.points.end());
    for (const auto& t : part.triangles) out.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    for (int64_t l = 0; l < part.NumLines(); ++l) {
      std::vector<int64_t> ids;
      for (int64_t k = part.line_offsets[size_t(l)]; k < part.line_offsets[size_t(l) + 1]; ++k)
        ids.push_back(part.line_connectivity[size_t(k)] + offset);
      out.AddLine(ids);
    }
    for (mesh::DataArray& a : arrays) {
      const mesh::DataArray* src = part.FindPointArray(a.name);
      a.values.insert(a.values.end(), src->values.begin(), src->values.end());
    }
  }
  out.point_data = std::move(arrays);
  return out;
}

absl::StatusOr<mesh::PolyData> TwoWayStreamSurface(const integrate::VelocitySource& source,
                                                   std::span<const Eigen::Vector3d> curve,
                                                   const CurveSurfaceParams& params,
                                                   const OperationControl* control) {
  if (curve.size() < 2) return status::InvalidField("seed_curve", absl::StrCat("needs at least 2 points, got ", curve.size()));
  double length = 0;
  for (size_t i = 1; i < curve.size(); ++i) length += (curve[i] - curve[i - 1]).norm();
  if (!std::isfinite(length) || !(length > 0))
    return status::InvalidField("seed_curve", "must have finite points and a nonzero length");
  const int samples = int(std::clamp(std::round(length / params.step) + 1, 2.0, 1000.0));
  ASSIGN_OR_RETURN(surface::SeedingCurve seeding,
                   surface::SeedingCurve::FromPolyline(std::vector<math::Vec3>(curve.begin(), curve.end()), samples));
  surface::StreamSurfaceParams p;
  p.integrator.method = integrate::Method::kRK4;
  p.integrator.step_unit = integrate::StepUnit::kLength;
  p.integrator.step_size = params.step;
  p.integrator.max_steps = 100;
  p.seed_time = params.seed_time;
  p.front_advance = surface::FrontAdvance::kArcLength;
  p.front_step_length = params.step;
  p.max_length = params.half_length;
  p.max_edge_length = length / double(samples - 1);
  p.max_vertices = params.max_vertices;
  p.num_threads = params.threads;
  std::vector<mesh::PolyData> halves;
  for (const integrate::Direction d : {integrate::Direction::kBackward, integrate::Direction::kForward}) {
    p.direction = d;
    ASSIGN_OR_RETURN(surface::IntegralSurface half, surface::StreamSurface(source, seeding, p, {}, control));
    if (d == integrate::Direction::kBackward) {
      for (mesh::DataArray& a : half.mesh.point_data)
        if (a.name == "time")
          for (float& v : a.values) v = -std::abs(v);
    }
    halves.push_back(std::move(half.mesh));
  }
  return ConcatenateMeshes(halves);
}

}  // namespace clearflow::seeding
