// The two baseline seeding strategies that expressive seeding is compared with (thesis ch. 5
// sec. 5), reworked, as the thesis does, to seed N curves around a point of interest:
//
// - Edmunds et al. 2011: seeding curves are iso-lines of s = u . n, computed on the seeding plane
//   (n its normal) instead of the domain boundary.
// - Edmunds et al. 2012: seeding curves are integral curves of the curvature vector field
//   kappa = (u x a) x u / |u|^4 (a = (grad u) u, the steady acceleration); the clustering that
//   placed them is replaced by the user's point. More curves start from points placed along
//   b = normalize(u x kappa), orthogonal to both curvature and velocity.
//
// Both return N seeding curves as 3D polylines, curve 0 grown from the point of interest, in the
// shape the expressive seeding's tensor lines have, so the three go through the same surface
// stage and the same figures.
#pragma once

#include <vector>

#include "Eigen/Core"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/integrate/velocity_source.h"
#include "common/seeding/seeding_plane.h"

namespace clearflow::seeding {

inline constexpr int kMaxBaselineCurves = 64;

struct BaselineParams {
  int count = 1;     // N: seeding curves wanted, in [1, kMaxBaselineCurves]
  double width = 0;  // arc length of each seeding curve, world units, > 0
  // Edmunds 2012 only: the RK2 step along the curvature and binormal fields, world units;
  // 0 = a quarter of the grid's smallest spacing.
  double step = 0;
  // Edmunds 2012 only: arc length between neighbouring centres along b; 0 = 2 half_side / count
  // (the centres spread over the seeding plane's extent).
  double spacing = 0;
  double seed_time = 0;  // the time the velocity is sampled at (a steady source ignores it)

  // InvalidArgument naming "count", "width", "step", "spacing" or "seed_time".
  absl::Status Validate() const;
};

// The seeding curves, in placement order. Slot 0 is the point of interest; slot 2k - 1 is the
// k-th placement above (Edmunds 2011: iso-value s0 + k delta) or forward along b (2012), slot
// 2k the k-th below or backward. A placement whose curve has fewer than 2 points (no iso-line
// there, no curvature, no velocity) is dropped and counted in `dropped`, so `curves` may hold
// fewer than N curves, and curves[0] is the point's own only when slots[0] == 0.
struct SeedCurves {
  std::vector<std::vector<Eigen::Vector3d>> curves;
  // The point each curve was grown from: for 2012 its seed; for 2011 the point of its iso-line
  // closest to the point of interest (the middle of the trimmed curve).
  std::vector<Eigen::Vector3d> centres;
  std::vector<int> slots;
  std::vector<double> iso_values;  // 2011 only: the value of s = u . n each curve is a level of
  int dropped = 0;
};

// Edmunds 2011 on the seeding plane. s is sampled at the plane's lattice nodes (a node where the
// source has no velocity is missing, and a lattice cell with a missing corner has no iso-line);
// iso-lines come from marching squares (saddle cells split by the cell-centre average) chained
// into polylines through the lattice edges they cross. The levels: s0 = s at the point of
// interest, then s0 + k delta in the order +1, -1, +2, -2, ..., skipping levels outside the open
// range (s_min, s_max) of s on the nodes, until N levels are placed; delta = (s_max - s_min) /
// (N + 1), so N - 1 levels besides s0 always fit. Each level keeps its iso-line component
// nearest the point, trimmed to arc length <= width centred on its point closest to the point of
// interest (each side up to width / 2; a closed loop up to half its perimeter each side).
// Errors: Validate's; FailedPrecondition naming "point" when the source has no velocity at the
// plane's centre, or "plane" when it has none at any node.
absl::StatusOr<SeedCurves> Edmunds2011Curves(const integrate::VelocitySource& source,
                                             const SeedingPlane& plane,
                                             const BaselineParams& params);

// Edmunds 2012 from the plane's centre. Each curve follows kappa / |kappa| both ways from its
// seed (RK2 midpoint, the direction's sign kept continuous with the previous step), up to width
// / 2 each way, stopping where the velocity is missing or |kappa| < 1e-3 / (grid diagonal) (a
// radius of curvature of a thousand domains: the direction is noise there). For N > 1 the
// further seeds lie along b = normalize(u x kappa) from the centre at arc lengths k spacing,
// taken forward and backward in turn (+1, -1, +2, ...) and from the other side when one side
// ends early. Errors: Validate's; FailedPrecondition naming "point" when the source has no
// velocity at the plane's centre.
absl::StatusOr<SeedCurves> Edmunds2012Curves(const integrate::VelocitySource& source,
                                             const SeedingPlane& plane,
                                             const BaselineParams& params);

// grad u at (p, t), J(i, j) = d u_i / d x_j, by central differences with h = half the grid's
// smallest spacing (over the axes with more than one point; a flat axis has derivative 0),
// one-sided (from p) where one of the two samples has no velocity. FailedPrecondition when the
// velocity at p is needed and missing, or an axis has neither sample.
absl::StatusOr<Eigen::Matrix3d> VelocityGradient(const integrate::VelocitySource& source,
                                                 const Eigen::Vector3d& p, double t);

// The curvature vector of the streamline through (p, t): (u x a) x u / |u|^4 with a = (grad u) u;
// it points to the centre of curvature and its length is the curvature (1 / radius).
// FailedPrecondition when the velocity at p is missing or zero, or VelocityGradient fails.
absl::StatusOr<Eigen::Vector3d> CurvatureVector(const integrate::VelocitySource& source,
                                                const Eigen::Vector3d& p, double t);

}  // namespace clearflow::seeding
