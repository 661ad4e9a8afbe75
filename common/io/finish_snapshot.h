// The checks every reader applies to the snapshot it built: at least one usable point array,
// the grid/array sizes consistent, the "valid" scalar turned into the mask and points with
// NaN/Inf values made invalid (Snapshot::MaskNonFinitePoints).
#pragma once

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "common/field/snapshot.h"

namespace clearflow::io {

// InvalidArgument "<path>: ..." when the file held no point array with 1, 3 or 9 components
// or the sizes disagree. NaN/Inf values are no error: their points become invalid.
absl::Status FinishSnapshot(field::Snapshot& snapshot, absl::string_view path);

}  // namespace clearflow::io
