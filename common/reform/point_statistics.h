// Per-point statistics of one scalar over a family of time surfaces (thesis ch. 4 sec. 2):
// point i of every member lies on the same path line, so each point has a distribution of
// values, summarised as the 3D box plots of Paper D (mean, mean +- std dev, median, IQR).
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "common/mesh/poly_data.h"

namespace clearflow::reform {

// One entry per point. Over the n finite values at a point: mean, median, the empirical
// variance sum (x - mean)^2 / n (numpy's default, ddof = 0), the quartiles q1, q3 by linear
// interpolation between order statistics (numpy's default: x[(n - 1) p] interpolated) and
// iqr = q3 - q1. Points with n = 0 get NaN and count 0.
struct PointStatistics {
  std::vector<double> mean, median, variance, q1, q3, iqr;
  std::vector<int> count;
};

// `scalar` names a point array present in every member: a 1-component array, or "X_magnitude"
// for the Euclidean (Frobenius, for 9 components) norm of an array X (when no array is named
// "X_magnitude" itself). NaN values are skipped, and so are values at points whose `alive`
// array (if the member has one) is 0: those path lines have ended.
// Returns INVALID_ARGUMENT if the members' point counts differ ("members[k]") or the array is
// not a scalar; NOT_FOUND if a member lacks the array.
absl::StatusOr<PointStatistics> ComputePointStatistics(std::span<const mesh::PolyData> members,
                                                       std::string_view scalar);

// A glyph set for the box plots: one vertex cell per glyph, at every `stride`-th point of
// `reference_member` (0, stride, 2 stride, ...), with point arrays mean, median, variance,
// std_dev, q1, q3, iqr, count, point_id (the reference point's index) and `normals`, the
// reference surface's unit vertex normals so a glyph can stand on the surface: the member's
// own `normals` / `Normals` array when it has a 3-component one, else computed from its
// triangles (map_jacobian.h's VertexNormals; NaN at a point without triangles).
// Returns INVALID_ARGUMENT if stride < 1 or `stats` does not hold one entry per point.
absl::StatusOr<mesh::PolyData> StatisticsGlyphSet(const mesh::PolyData& reference_member,
                                                  const PointStatistics& stats, int stride);

}  // namespace clearflow::reform
