// Planar reformation of a triangle surface (thesis Paper D, ClearFlow issue 16): the
// local/global as-rigid-as-possible parameterization of Liu et al. 2008, started from the
// least-squares conformal map. It lays the surface flat with every triangle as close to a
// rotated copy of itself as the surface's curvature allows.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/mesh/poly_data.h"
#include "common/reform/mesh_topology.h"

namespace clearflow::reform {

struct ReformParams {
  int max_iterations = 50;  // local/global iterations, in [1, 10000]
  // Stop when |E_prev - E| / max(E_prev, tiny) < tolerance, in [0, 1); 0 runs max_iterations.
  // Also stops once E is below kIsometryEnergyFraction of the surface area: a developable
  // surface has then been unrolled to rounding and further iterations only stir the noise.
  double tolerance = 1e-6;
  // Threads of the local steps and right-hand sides. 0: OpenMP's default, but at most one per
  // kTrianglesPerThread triangles (below that an iteration's fork and join cost more than
  // they save, and far more on a loaded machine, where a waiting thread spins).
  int num_threads = 0;
  // InvalidArgument naming the field and its limit.
  absl::Status Validate() const;
};

inline constexpr int64_t kTrianglesPerThread = 50000;

// An energy this small per unit area means singular values within ~1e-6 of 1 (float input
// coordinates alone leave ~1e-14).
inline constexpr double kIsometryEnergyFraction = 1e-12;

struct Reformation {
  std::vector<Eigen::Vector2d> uv;  // one per input point; (0, 0) for points no triangle uses
  int iterations = 0;               // global steps taken
  bool converged = false;           // stopped by the tolerance (or the isometry floor)
  // Final ARAP energy E = 1/2 sum_t sum_edges cot_e |(u_i - u_j) - R_t (x_i - x_j)|^2 with the
  // best rotation R_t of each triangle, which is sum_t A_t ((s1 - 1)^2 + (s2 - 1)^2) in the
  // singular values of the triangle's Jacobian: CGAL's normalisation (its lambda term vanishes
  // for rotations). Degenerate triangles do not count; near-slivers count with their scaled
  // cotangents (mesh_topology.h).
  double energy = 0;
  // With two or more threads the LSCM start and the factorization run at the same time.
  double seconds_conformal = 0;      // the LSCM start (after the topology check)
  double seconds_factorization = 0;  // the cotangent Laplacian, assembled and factorized once
  double seconds_iterations = 0;     // all local/global iterations
  SurfaceTopology topology;
};

// Local step: per triangle, the rotation closest to the cotangent-weighted covariance S of its
// uv and rest edges (the 2x2 SVD's U V^T with the smaller singular vector flipped if det S < 0,
// written in closed form), in parallel. Global step: one solve of the fixed cotangent Laplacian
// for u and v together, factorized once (Eigen SimplicialLDLT) with one point pinned against
// translation (ARAP fixes rotation and scale itself). Degenerate triangles (mesh_topology.h)
// are left out of the energy and the rotations and join their points only by weak springs;
// near-slivers have their cotangents scaled down together, which keeps the matrix SPD. The
// result depends on nothing but the input (every sum runs in a fixed order, whatever the
// thread count). Errors: Validate's and CheckReformable's InvalidArgument; Internal if a
// factorization fails.
absl::StatusOr<Reformation> ReformPlanar(const mesh::PolyData& surface, const ReformParams& params);

}  // namespace clearflow::reform
