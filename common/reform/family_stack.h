// Stacks the reformed members of a family of time surfaces one above the other (thesis ch. 4
// sec. 2, Paper D): member 0 at z = 0, member n + 1 parallel to the placed member n, displaced
// along +z and aligned in the plane by the rigid motion that best maps its points onto the
// corresponding points of member n (same index = same path line).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "common/mesh/poly_data.h"

namespace clearflow::reform {

struct RigidFit2D {
  // A rotation (det +1), or a reflection (det -1) where `reflected`.
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
  double rms = 0;  // sqrt(mean |rotation m + translation - f|^2) over the used pairs; NaN if none
  bool reflected = false;
  int used = 0;  // pairs that took part
};

// Least-squares rigid motion x -> rotation x + translation taking `moving` onto `fixed` (pairs
// by index over the shorter span; no scale). Pairs with use[i] == 0 (when `use` is not empty)
// or a non-finite coordinate are left out. Closed form (2D Kabsch): with the centred pairs and
// H = sum m f^T, the angle maximising trace(R H) is atan2(H01 - H10, H00 + H11) for a rotation
// and atan2(H01 + H10, H00 - H11) for the reflection [[c, s], [s, -c]]. With allow_reflection
// both are fitted and the one with the smaller rms returned (ties: the rotation). One pair
// gives a pure translation, none the identity.
RigidFit2D FitRigid2D(std::span<const Eigen::Vector2d> moving,
                      std::span<const Eigen::Vector2d> fixed, std::span<const uint8_t> use = {},
                      bool allow_reflection = false);

struct StackParams {
  // Distance between consecutive members (uv units), >= 0. When it and spacing_per_time are
  // both 0, 0.25 times the largest side of any placed member's (u', v') bounding box.
  double spacing = 0;
  // If > 0, member n + 1 sits k |t_n+1 - t_n| above member n (|..|: a family traced backwards
  // in time stacks upwards too), and `spacing` is not used.
  double spacing_per_time = 0;
};

struct StackedFamily {
  // Placed copies of the members: points (u', v', z_n), cells and point arrays of the input,
  // with the in-plane vectors and tensors turned by the member's placement (see StackFamily).
  std::vector<mesh::PolyData> members;
  std::vector<double> alignment_rms;  // member 0: 0
  std::vector<double> heights;        // z_n
  std::vector<uint8_t> mirrored;      // 1 where the member's layout was mirrored to fit
};

// Aligns each member n + 1 to the placed member n with FitRigid2D over the pairs alive in both
// (a point array `alive` with value 0 marks a dead path line; without one, all pairs count).
// ARAP layouts are determined up to a reflection, so a member may come out mirrored: each fit
// is tried as a rotation and as a reflection, and the member is mirrored when the reflection's
// rms is below half the rotation's (a mirrored layout gives a rotation rms of the order of the
// surface's size, a correct one a rotation rms of the order of the true deformation) and the
// rotation is not already exact (rms above 1e-9 of the layouts' size). The placement (R, t)
// also turns the arrays that live in the uv plane: metric_e0, metric_e1 and 3-component
// X_reformed arrays get (x, y) -> R (x, y), 4-component X_reformed tensors S -> R S R^T; other
// arrays are copied as they are. A member with no usable pair keeps its uv placement, with rms
// NaN.
// Returns INVALID_ARGUMENT if the members' point counts differ ("members[k]"), `times` is
// neither empty nor one per member (required when spacing_per_time > 0) or not finite, or a
// spacing is negative or not finite.
absl::StatusOr<StackedFamily> StackFamily(std::span<const mesh::PolyData> flat_members,
                                          std::span<const double> times, const StackParams& params);

}  // namespace clearflow::reform
