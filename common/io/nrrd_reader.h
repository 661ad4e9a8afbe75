// Reader for NRRD volumes (formats NRRD0001-NRRD0005): attached (.nrrd) and detached (.nhdr
// header + "data file:"), encodings raw, gzip and ascii, either endianness, every numeric type.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/field/snapshot.h"
#include "common/io/file_scope.h"

namespace clearflow::io {

// Three spatial axes hold a scalar; four axes whose first has size 1, 3 or 9 hold a scalar,
// vector or tensor (components fastest, as NRRD stores them). Spacing comes from "spacings" or
// from axis-aligned "space directions" (anything rotated or negative is rejected), the origin
// from "space origin". The array is named by "content:", else "scalars", "velocity" or
// "tensors". A detached header's "data file:" is resolved through `scope` (relative to the
// header's folder; confined, it must lead inside the data root, else InvalidArgument naming
// the field). Errors name the file (header or data file, by scope.Name), the byte offset and
// line. NaN/Inf values make their points invalid (FinishSnapshot).
absl::StatusOr<field::Snapshot> ReadNrrd(const std::string& path,
                                         const FileScope& scope = FileScope());

}  // namespace clearflow::io
