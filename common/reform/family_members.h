// What every family computation (reform, stack, statistics) needs of its members first: they
// correspond point for point (member k's point i and member 0's point i lie on the same path
// line), so they have the same number of points.
#pragma once

#include <cstddef>

#include "absl/status/status.h"

namespace clearflow::reform {

// InvalidArgument naming "members[k]" and both counts when member k's `points` differs from
// member 0's `first_points`.
absl::Status CheckMemberPoints(size_t k, size_t points, size_t first_points);

}  // namespace clearflow::reform
