// Tensor lines of the metric tensor of a planar reformation (thesis ch. 4 sec. 2): curves on
// the flat surface tangent to the major eigenvector e0 everywhere, colored by sqrt(l0), the
// stretch of 3D lengths along them. They show the directions of the layout's distortion.
//
// The metric is interpolated linearly (barycentric) inside each flat triangle and decomposed;
// an eigenvector has no sign, so each step flips e0 to keep dot(previous, e0) >= 0 (without
// that the backward half, and any line crossing e0's sign convention, would zig-zag). RK2
// (midpoint), both directions from each seed. A direction ends at the boundary of the flat
// surface (the step is halved four times to come close to it), at a degenerate point
// (l0 - l1 <= isotropy_tolerance (l0 + l1): e0 is undefined there), after max_length or after
// max_steps.
#pragma once

#include <span>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/mesh/poly_data.h"

namespace clearflow::reform {

struct TensorLineParams {
  double step_fraction = 0.2;  // step length, as a fraction of the mean uv edge length, (0, 1]
  double max_length = 0;       // uv length per direction from the seed; 0: the uv bounds' diagonal
  int max_steps = 10000;       // per direction, [1, 1e6]
  double isotropy_tolerance = 1e-3;  // [0, 1)
  absl::Status Validate() const;
};

// `flat_surface`: points (u, v, z) with z ignored, and triangles; `metric_per_point` one
// tensor per point (NaN entries make a triangle unusable, as if outside). `num_lines` seeds are
// taken from the Halton sequence (bases 2, 3) over the uv bounds, keeping those that fall in a
// usable triangle at a non-degenerate tensor (at most 64 num_lines + 256 candidates), so the
// seeds are deterministic and well spread; fewer lines come out when few candidates qualify.
// Output: polylines through points (u, v, 0), one per seed that moved, with point arrays
// `sqrt_eigenvalue` (sqrt(l0) at the point) and `line_id` (0, 1, ... in output order).
// Returns INVALID_ARGUMENT ("tensor_lines.num_lines", ...) unless num_lines is in [0, 10000],
// if metric_per_point does not hold one tensor per point, or for invalid params.
absl::StatusOr<mesh::PolyData> MetricTensorLines(const mesh::PolyData& flat_surface,
                                                 std::span<const Eigen::Matrix2d> metric_per_point,
                                                 int num_lines,
                                                 const TensorLineParams& params = {});

}  // namespace clearflow::reform
