// A stream surface through a seeding curve that extends both ways from it, as the dense
// streamlines of expressive seeding do (the similarity was measured on curves traced both ways,
// so the surface shows the same stretch of flow): a forward and a backward surface of half the
// length each, merged into one mesh. The backward half's "time" is negated, so time is signed
// from the seeding curve as on a two-way streamline; "q" runs along the curve on both halves.
// The halves share the seeding curve's positions but not its vertices (the mesh is not welded
// along the curve).
#pragma once

#include <span>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "common/integrate/velocity_source.h"
#include "common/mesh/poly_data.h"
#include "common/status/operation_control.h"

namespace clearflow::seeding {

struct CurveSurfaceParams {
  double half_length = 1;  // arc length of each half's fronts (length units)
  double step = 0.01;      // front spacing = RK4 step = the seed spacing (length units)
  double seed_time = 0;
  int64_t max_vertices = 2'000'000;  // per half
  int threads = 0;
};

// The seeding curve is sampled at round(length / step) + 1 particles, in [2, 1000] (the fronts'
// target edge is their spacing). InvalidArgument naming "seed_curve" for fewer than 2 points, a
// non-finite point or zero length; the surface engine's errors otherwise.
absl::StatusOr<mesh::PolyData> TwoWayStreamSurface(const integrate::VelocitySource& source,
                                                   std::span<const Eigen::Vector3d> curve,
                                                   const CurveSurfaceParams& params,
                                                   const OperationControl* control = nullptr);

// Points and triangles of `parts` one after the other, with the point arrays every part has
// (same name and components), in the first part's order.
mesh::PolyData ConcatenateMeshes(std::span<const mesh::PolyData> parts);

}  // namespace clearflow::seeding
