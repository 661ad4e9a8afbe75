// The seeding plane of expressive seeding (Paper E, thesis ch. 4 sec. 3): a square centred at the
// point of interest whose normal is the velocity there (seeding curves orthogonal to the flow, as
// Edmunds et al. 2012 found best), sampled on a K x K lattice of seeds for the dense streamlines.
//
// Plane coordinates (u, v) are lengths along two unit axes in the plane, (0, 0) at the point:
// a tensor computed on them (the similarity tensor, per length squared) keeps its meaning when
// the lattice is refined. Lattice node (i, j) sits at
//   u = -half_side + i * spacing,  v = -half_side + j * spacing,  index j * size + i.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"

namespace clearflow::seeding {

inline constexpr int kMinLatticeSize = 3;
inline constexpr int kMaxLatticeSize = 256;  // 65,536 streamlines, a 34 GB Hausdorff matrix
// The most stream surfaces seeded around one point (seeding curves on one plane).
inline constexpr int kMaxSeedSurfaces = 64;

struct SeedingPlane {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // the point of interest
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); // unit, along the velocity at the centre
  Eigen::Vector3d axis_u = Eigen::Vector3d::UnitX(); // unit, orthogonal to normal
  Eigen::Vector3d axis_v = Eigen::Vector3d::UnitY(); // normal x axis_u
  double half_side = 0.5;                            // the plane spans [-half_side, half_side]^2
  int size = kMinLatticeSize;                        // K: lattice nodes per side

  double Spacing() const { return 2 * half_side / (size - 1); }
  int64_t NumNodes() const { return int64_t(size) * size; }
  int64_t Index(int i, int j) const { return int64_t(j) * size + i; }
  Eigen::Vector2d NodeUv(int i, int j) const {
    return {-half_side + i * Spacing(), -half_side + j * Spacing()};
  }
  Eigen::Vector3d At(const Eigen::Vector2d& uv) const {
    return centre + uv.x() * axis_u + uv.y() * axis_v;
  }
  Eigen::Vector3d Node(int i, int j) const { return At(NodeUv(i, j)); }
  bool Contains(const Eigen::Vector2d& uv) const {
    return std::abs(uv.x()) <= half_side && std::abs(uv.y()) <= half_side;
  }
  // All nodes in index order (the seeds of the dense streamlines).
  std::vector<Eigen::Vector3d> Nodes() const;
};

// The plane at `centre` with normal velocity / |velocity|, half side `half_side`, `size` nodes
// per side. axis_u is the unit vector of the coordinate axis least aligned with the normal,
// projected into the plane (a deterministic frame). Errors: InvalidArgument naming "point" (not
// finite), "width" (half_side not finite or <= 0) or "grid" (size outside [kMinLatticeSize,
// kMaxLatticeSize]); FailedPrecondition naming "point" when the velocity there is zero or not
// finite (the plane has no normal).
absl::StatusOr<SeedingPlane> MakeSeedingPlane(const Eigen::Vector3d& centre,
                                              const Eigen::Vector3d& velocity, double half_side,
                                              int size);

}  // namespace clearflow::seeding
