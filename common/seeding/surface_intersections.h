// Intersecting triangle pairs of a set of stream surfaces: the self-intersection figure of the
// seeding comparison (Paper E; thesis ch. 5 sec. 5: surfaces that cut through themselves or one
// another are the clutter the Edmunds et al. baselines produce). Self pairs lie within one
// surface, mutual pairs in two different ones.
//
// What counts: two closed triangles that share a point and do not share a vertex position
// (within the weld tolerance: neighbours in a mesh touch by construction, and a surface may be
// two halves concatenated without welding the seam). Touching (a vertex on the other's face, an
// edge across the other's edge) counts; coplanar overlap does not (a stream surface folding onto
// itself in one plane has measure zero in practice, and its edges graze rather than cross).
//
// How: every triangle edge is a segment query on an Embree scene of all the surfaces
// (visibility::RayScene::EveryHit, no per-layer merging), and every candidate pair is confirmed by
// a double-precision triangle-triangle test. Two non-coplanar triangles meet iff an edge of one
// meets the other, so the edge queries find every pair Embree's float test sees; a contact exactly
// through a vertex or an edge may be named for only some of the triangles there (see EveryHit).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "common/mesh/poly_data.h"

namespace clearflow::seeding {

// Above this the n x n pairwise table alone would be large; the figures compare a handful.
inline constexpr int64_t kMaxIntersectionSurfaces = 1024;

struct IntersectionOptions {
  // Triangles with vertices closer than this (world units) share a vertex and are never counted.
  // 0 = 1e-6 of the diagonal of the box of every triangle vertex: float32 positions of one point
  // written by two halves differ by a few units in the last place, about 1e-7 of the diagonal.
  double weld_tolerance = 0;
  int threads = 0;  // OpenMP threads; 0 = OpenMP's default. The counts do not depend on it.
};

struct IntersectionCounts {
  int64_t self = 0;    // unordered pairs within one surface, summed over the surfaces
  int64_t mutual = 0;  // unordered pairs with the triangles in two different surfaces
  std::vector<int64_t> per_surface_self;  // self pairs of surfaces[i]
  // n x n, row-major, symmetric: (i, j) the pairs between surfaces i and j, (i, i) the self pairs.
  std::vector<int64_t> pairwise;
  int64_t Pairwise(int i, int j) const {
    return pairwise[size_t(i) * per_surface_self.size() + size_t(j)];
  }
};

// Counts each intersecting unordered triangle pair once. Only triangles count (lines and vertices
// are ignored); a surface without triangles has no pairs. OpenMP-parallel over triangles.
// Errors: InvalidArgument naming "surfaces" (more than kMaxIntersectionSurfaces),
// "surfaces[i].triangles[t]" (an index out of range, or a non-finite point), "weld_tolerance"
// (negative or not finite); the ray scene's ResourceExhausted when Embree cannot build it.
absl::StatusOr<IntersectionCounts> CountIntersections(std::span<const mesh::PolyData> surfaces,
                                                      const IntersectionOptions& options = {});

// The pair test CountIntersections confirms candidates with, in double: true when the closed
// triangles a and b share a point and are not coplanar (every vertex of one within
// `plane_tolerance` of the other's plane, or a degenerate triangle, is coplanar). Exposed for
// tests.
bool TrianglesIntersect(const std::array<Eigen::Vector3d, 3>& a,
                        const std::array<Eigen::Vector3d, 3>& b, double plane_tolerance);

}  // namespace clearflow::seeding
