// A surface carried into its planar reformation with its attributes transformed by the rules
// of tensor algebra (thesis eqs. 3.4, 3.5, 4.1): scalars are invariant, vectors contravariant,
// the strain rate a mixed tensor, plus the metric tensor that shows the layout's distortion and
// the tangential ratio that shows what the layout cannot (the off-surface part).
#pragma once

#include <span>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "common/mesh/poly_data.h"
#include "common/reform/map_jacobian.h"

namespace clearflow::reform {

// ubar = J_fwd u (eq. 3.4). The normal component of u is lost (J_fwd's null space).
Eigen::Vector2d ReformVector(const Forward& forward, const Eigen::Vector3d& u);
// Sbar_ij = (dxbar_i / dx_h) (dx_k / dxbar_j) S_hk = (J_fwd S J_inv)_ij (eq. 3.5). Its trace and
// eigenvalues are those of P S P on the tangent plane (P = J_inv J_fwd is the orthogonal
// projector onto it), whatever the distortion of the layout.
Eigen::Matrix2d ReformMixedTensor(const Forward& forward, const Eigen::Matrix3d& s,
                                  const Inverse& inverse);
// |u_tan| / |u| with u_tan = u - (u . n) n, n a unit normal: 1 for a tangent vector, 0 for a
// normal one. A zero vector gives 1: the reformation loses nothing of it.
double TangentialRatio(const Eigen::Vector3d& u, const Eigen::Vector3d& normal);
// |P S P|_F / |S|_F with P = I - n n^T, the same for tensors (1 for S = 0).
double TangentialRatio(const Eigen::Matrix3d& s, const Eigen::Vector3d& normal);

// The reformed surface of `source` under the layout `uv` (one finite uv per source point):
// the same points in the same order, at (u, v, 0), with source's verts, lines, triangles and
// cell data. Point arrays:
//   - every source point array, copied as it is (scalars are invariant);
//   - metric_area (sqrt(l0 l1) = dA / dAbar), metric_eigenvalues (l0, l1), metric_e0 and
//     metric_e1 (unit, (x, y, 0)), of the metric tensor (metric_tensor.h);
//   - for every 3-component array X except `normals` / `Normals` (velocity, vorticity and any
//     other: all are taken as contravariant vectors): X_reformed = (J_fwd X, 0) and
//     X_tangential_ratio; `tangential_ratio` repeats velocity_tangential_ratio when the source
//     has `velocity`;
//   - for every 9-component array X (row-major 3x3; strain_rate, or a velocity gradient, both
//     mixed tensors): X_reformed = J_fwd X J_inv, 4 components row-major, and
//     X_tangential_ratio (the tensor ratio above).
// The per-point maps and normals are those of ComputePointMaps (map_jacobian.h); a point with
// no valid map gets NaN in every derived array. A derived array replaces a source array of the
// same name.
// Returns INVALID_ARGUMENT if uv.size() != the point count, a uv is not finite, or a source
// point array does not hold one tuple per point.
absl::StatusOr<mesh::PolyData> ReformedSurface(const mesh::PolyData& source,
                                               std::span<const Eigen::Vector2d> uv);

}  // namespace clearflow::reform
