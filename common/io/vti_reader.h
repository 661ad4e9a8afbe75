// Reader for VTK XML ImageData (.vti) files as VTK and ParaView write them: ascii, inline
// base64 and appended (raw or base64) arrays, optional zlib compression, UInt32/UInt64
// headers, either byte order, every numeric type (converted to float32).
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/field/snapshot.h"

namespace clearflow::io {

// Reads every point-data array with 1, 3 or 9 components. Arrays with other component counts
// (2, 4, 6 ...) and all cell data are dropped, but still decoded, so a damaged file is
// reported. A "valid" scalar array becomes the mask, and points with NaN/Inf values are
// invalid too (FinishSnapshot). The piece's Extent becomes grid.extent
// and WholeExtent grid.whole_extent, so a piece of a larger domain keeps its position. The
// time comes from a FieldData array "TimeValue" (ParaView's name) or "TIME", else 0.
// Errors (InvalidArgument unless noted) name the file and the byte offset: NotFound for a
// missing file, a non-identity Direction, several pieces, bad data.
absl::StatusOr<field::Snapshot> ReadVti(const std::string& path);
// The same from bytes in memory; `path` only names them in messages.
absl::StatusOr<field::Snapshot> ParseVti(absl::string_view bytes, absl::string_view path);

}  // namespace clearflow::io
