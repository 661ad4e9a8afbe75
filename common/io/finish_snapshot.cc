#include "common/io/finish_snapshot.h"

#include "absl/strings/str_cat.h"

namespace clearflow::io {

absl::Status FinishSnapshot(field::Snapshot& snapshot, absl::string_view path) {
  if (snapshot.arrays.empty())
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": the file holds no point-data array with 1, 3 or 9 components"));
  // Sizes first: the masks index every array by point.
  if (absl::Status s = snapshot.Validate(); !s.ok())
    return absl::InvalidArgumentError(absl::StrCat(path, ": ", s.message()));
  snapshot.DeriveMaskFromValidArray();
  snapshot.MaskNonFinitePoints();
  return absl::OkStatus();
}

}  // namespace clearflow::io
