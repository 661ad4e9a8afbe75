#include "common/seeding/seeding_plane.h"

#include <cmath>

#include "Eigen/Geometry"

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"

namespace clearflow::seeding {

std::vector<Eigen::Vector3d> SeedingPlane::Nodes() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(size_t(NumNodes()));
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) out.push_back(Node(i, j));
  return out;
}

absl::StatusOr<SeedingPlane> MakeSeedingPlane(const Eigen::Vector3d& centre,
                                              const Eigen::Vector3d& velocity, double half_side,
                                              int size) {
  if (!centre.allFinite())
    return status::InvalidField("point", "must be finite");
  const double speed = velocity.norm();
  if (!velocity.allFinite() || !(speed > 0))
    return absl::FailedPreconditionError(
        absl::StrCat("point: the velocity there is ", speed,
                     ": the seeding plane needs a nonzero velocity for its normal"));
  if (!(std::isfinite(half_side) && half_side > 0))
    return status::InvalidField("width", absl::StrCat("must be finite and > 0, got ", 2 * half_side));
  if (size < kMinLatticeSize || size > kMaxLatticeSize)
    return status::InvalidField("grid", absl::StrCat("must be in [", kMinLatticeSize, ", ",
                                                     kMaxLatticeSize, "], got ", size));
  SeedingPlane plane;
  plane.centre = centre;
  plane.normal = velocity / speed;
  int least = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(plane.normal[a]) < std::abs(plane.normal[least])) least = a;
  Eigen::Vector3d axis = Eigen::Vector3d::Unit(least);
  axis -= axis.dot(plane.normal) * plane.normal;
  plane.axis_u = axis.normalized();
  plane.axis_v = plane.normal.cross(plane.axis_u);
  plane.half_side = half_side;
  plane.size = size;
  return plane;
}

}  // namespace clearflow::seeding
