#include "common/reform/family_members.h"

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"

namespace clearflow::reform {

absl::Status CheckMemberPoints(size_t k, size_t points, size_t first_points) {
  if (points == first_points) return absl::OkStatus();
  return status::InvalidField(
      absl::StrCat("members[", k, "]"),
      absl::StrCat("must have as many points as members[0] (one per path line): got ", points,
                   ", members[0] has ", first_points));
}

}  // namespace clearflow::reform
