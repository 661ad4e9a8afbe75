// Free-boundary least-squares conformal map (LSCM, Levy et al. 2002) of a triangle surface into
// the plane: the planar reformation's starting layout, and a reformation of its own that keeps
// angles (not areas).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "common/mesh/poly_data.h"
#include "common/reform/mesh_topology.h"

namespace clearflow::reform {

// Minimizes the conformal energy E_C = E_D - A (Dirichlet energy minus the signed uv area, the
// symmetric formulation of LSCM by Mullen et al. 2008, equal to Levy's) with two points of the
// outer (longest) boundary loop pinned: the two farthest apart (exactly up to 2048 loop points,
// else by repeated farthest-point sweeps). Holes (the other loops) are closed by a fan to their
// centroid for the solve only: with them open, LSCM's near-null modes fold the layout. One
// Eigen SimplicialLDLT solve of E_C as a complex Hermitian form in u + i v. The layout is then
// scaled by one factor so that its area equals the surface's (the pins only fix a similarity).
// One uv per input point; points no triangle uses get (0, 0). Errors: CheckReformable's
// InvalidArgument; Internal if the factorization fails.
absl::StatusOr<std::vector<Eigen::Vector2d>> ConformalMap(const mesh::PolyData& surface);

namespace internal {

// The same map on an analysed surface, one uv per used point (compact index).
absl::StatusOr<std::vector<Eigen::Vector2d>> ConformalMapOfUsedPoints(
    const mesh::PolyData& surface, const SurfaceAnalysis& analysis);
// Scatters per-used-point uv back to one uv per input point, (0, 0) for unused points.
std::vector<Eigen::Vector2d> ToInputPoints(const SurfaceAnalysis& analysis,
                                           const std::vector<Eigen::Vector2d>& used_uv);

}  // namespace internal
}  // namespace clearflow::reform
