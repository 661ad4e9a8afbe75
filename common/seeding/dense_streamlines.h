// The dense streamlines of expressive seeding (Paper E, step 2): one streamline from every node of
// the seeding plane's lattice, traced both ways for half the desired surface length each, and the
// same curves resampled at a common arc-length spacing for the Hausdorff matrix.
//
// Why resample: the exact matrix costs O(n^2 m^2) point pairs in the worst case (m points a
// curve). Tracing at a quarter of the grid spacing gives ~500 points a curve on a 64^3 grid for
// a surface of the domain's size; the matrix does not need them: its entries change by at most
// half the resampling spacing (a point set's distance to a denser sampling of the same curve),
// and the trilinear field has no detail below the grid spacing. bench/seeding_bench measures what
// the resampling costs against the matrix of the full curves.
#pragma once

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "common/integrate/velocity_source.h"
#include "common/mesh/poly_data.h"
#include "common/seeding/hausdorff.h"
#include "common/seeding/seeding_plane.h"
#include "common/status/operation_control.h"

namespace clearflow::seeding {

// 64 points over a full-length curve (spacing length / 63): on box/box.vtk (2,025 streamlines of
// ~430 points, length 2) the resampled matrix is 3.8x faster than the traced curves' and off by at
// most 0.013 (0.8 of a grid spacing; mean 0.00035 against a mean distance of 0.55), and the
// seeding curves it gives stay within a grid spacing (bench/seeding_bench).
inline constexpr int kDefaultMatrixPoints = 64;

struct DenseParams {
  double half_length = 1;   // arc length traced each way from the seed (length units)
  double step = 0.01;       // RK4 step (length units)
  int matrix_points = kDefaultMatrixPoints;  // points of a full-length curve after resampling, [2, 100000]
  double seed_time = 0;
  int threads = 0;
};

struct DenseStreamlines {
  // One polyline per lattice node, in node order (empty for a missing one), with the tracer's
  // point arrays ("time", "arc_length", "seed_id", "speed", "velocity"): the curves as traced.
  mesh::PolyData traced;
  // The resampled curves of the nodes that have one (at least two points and a nonzero length):
  // a seed outside the domain or in a solid, or one that leaves at once, has none.
  CurveSet resampled;
  std::vector<int64_t> node_row;  // per lattice node: its curve in `resampled`, or -1
  double resample_spacing = 0;
  int64_t traced_points = 0;
};

// InvalidArgument naming "length" / "step" / "matrix_points" for a non-finite or non-positive
// half_length or step, more than integrate::kMaxStepsLimit steps a way, or matrix_points outside
// its range; the tracer's errors otherwise (CANCELLED through `control`).
absl::StatusOr<DenseStreamlines> TraceDenseStreamlines(const integrate::VelocitySource& source,
                                                       const SeedingPlane& plane,
                                                       const DenseParams& params,
                                                       const OperationControl* control = nullptr);

// `points` resampled at arc-length spacing `spacing` from its first point: round(L / spacing) + 1
// points (at least 2), the last on the last point. Empty when L = 0 or fewer than 2 points.
std::vector<Eigen::Vector3d> ResampleByArcLength(std::span<const Eigen::Vector3d> points, double spacing);

}  // namespace clearflow::seeding
