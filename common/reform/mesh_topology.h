// The topology a planar reformation needs: one connected, consistently oriented, manifold
// triangle surface with at least one boundary loop and genus 0 (a disk, or a disk with holes),
// and the counts the reformation reports about it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "common/mesh/poly_data.h"

namespace clearflow::reform {

// A triangle is degenerate when its area is below this fraction of the mean triangle area (or
// exactly zero): it has no well-defined Jacobian, so the reformation leaves it out of its
// energy and weights, and counts it.
inline constexpr double kDegenerateAreaFraction = 1e-12;

struct SurfaceTopology {
  int64_t vertices_used = 0;         // points referenced by at least one triangle
  int64_t edges = 0;                 // distinct undirected edges
  int boundary_loops = 0;            // 1 for a disk, 2 for an annulus, ...
  int64_t degenerate_triangles = 0;  // area < kDegenerateAreaFraction * mean area
  int64_t unused_vertices = 0;       // points no triangle uses (the maps give them uv (0, 0))
};

// Checks `surface.triangles` (points only through them; polylines and vertex cells are ignored).
// InvalidArgument, with a message naming "surface" and the offending triangle, vertex or count,
// for: no triangles; an index outside [0, points); a triangle repeating a vertex; a used point
// that is not finite; an edge shared by more than two triangles; a vertex whose triangles form
// more than one fan (a bow tie); two triangles that traverse a shared edge in the same
// direction (inconsistent orientation); more than one connected component; no boundary (a
// closed surface cannot be laid flat without a cut); genus > 0 (nor can a handle); every
// triangle degenerate. Several boundary loops (holes) are fine. Degenerate triangles and unused
// points are counted, not refused.
absl::StatusOr<SurfaceTopology> CheckReformable(const mesh::PolyData& surface);

namespace internal {

// Above this magnitude a triangle's cotangents are scaled down together (all three by one
// factor): the triangle keeps a positive semi-definite energy of rank 2, so the assembled
// matrices stay SPD once pinned, while a near-sliver no longer dominates their conditioning.
// Clamping each cotangent on its own would not keep that (an (e, e, pi - 2e) sliver turns
// indefinite).
inline constexpr double kMaxCotangent = 1e4;

// A degenerate triangle keeps the points it joins connected with springs of this fraction of
// the mean |cot| on its edges: without them a point used only by degenerate triangles (or a
// part of the surface hanging on them) would leave the matrices singular. They pull towards
// zero-length edges, and are too weak to move anything else.
inline constexpr double kDegenerateSpringFraction = 1e-6;

// One triangle flattened isometrically into its own plane: vertex 0 at the origin, vertex 1 on
// the positive x axis, vertex 2 above it (counter-clockwise), as cgal_param.cpp's metrics do.
struct FlatTriangle {
  std::array<Eigen::Vector2d, 3> x;  // local coordinates, x[0] = 0
  // cot of the angle at corner k (the edge k+1 -> k+2 opposite), times cot_scale.
  std::array<double, 3> cot{};
  double cot_scale = 1;     // < 1 only for a near-sliver (kMaxCotangent)
  double area = 0;          // 3D area
  bool degenerate = false;  // then x = 0 and cot = the spring weight, on all three edges
};

// What the maps need besides the counts, computed in the same pass as CheckReformable.
struct SurfaceAnalysis {
  SurfaceTopology topology;
  std::vector<FlatTriangle> triangles;   // one per surface triangle
  std::vector<int64_t> compact_index;    // point -> index among used points, or -1
  std::vector<int64_t> used_points;      // compact index -> point
  std::vector<int64_t> boundary_points;  // every boundary point, loop after loop
  // Each loop's points in order, in the direction its triangles traverse it.
  std::vector<std::vector<int64_t>> boundary_loops;
  double total_area = 0;     // of the non-degenerate triangles
  double min_area = 0;       // below it a triangle is degenerate
  double spring_weight = 0;  // the cot weight of a degenerate triangle's edges
};

// Flattens one triangle, or marks it degenerate (area <= min_area) with `spring` weights.
FlatTriangle FlattenTriangle(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                             const Eigen::Vector3d& p2, double min_area, double spring);

absl::StatusOr<SurfaceAnalysis> AnalyzeSurface(const mesh::PolyData& surface);

}  // namespace internal
}  // namespace clearflow::reform
