// Reader for VTK legacy files (.vtk, versions 1.0-5.x) holding DATASET STRUCTURED_POINTS, in
// ASCII or BINARY (big-endian) form: the format of the datasets in ../shared/data.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/field/snapshot.h"

namespace clearflow::io {

// Reads every POINT_DATA array: SCALARS (with or without LOOKUP_TABLE), VECTORS, NORMALS,
// TENSORS and the arrays of FIELD blocks, of any numeric type, converted to float32. Arrays
// whose component count is not 1, 3 or 9 (SCALARS with 2 or 4 components, FIELD arrays of
// other widths, TENSORS6, TEXTURE_COORDINATES, COLOR_SCALARS) and all CELL_DATA are skipped.
// A "valid" scalar becomes the mask; points with NaN/Inf values are invalid too. The time comes from a dataset FIELD array TIME, else from
// a "t=<number>" word in the title line (as in ../shared/data), else 0.
// Errors name the file, the byte offset and line, and what was expected.
absl::StatusOr<field::Snapshot> ReadVtkLegacy(const std::string& path);
absl::StatusOr<field::Snapshot> ParseVtkLegacy(absl::string_view bytes, absl::string_view path);

}  // namespace clearflow::io
