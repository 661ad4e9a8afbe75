// Reader for VTK XML PolyData (.vtp) limited to what VtpBytes writes: points, polylines,
// triangles and their point/cell arrays. Used to check our output and by tools.
#pragma once

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/mesh/poly_data.h"

namespace clearflow::io {

// What the arrays of one .vtp may decode to, all together: zlib inflates up to ~1032:1, so a
// 60 MiB import (the server's limit) could otherwise ask for ~60 GiB. 2 GiB holds 89 million
// points with their coordinates and one float vector array.
inline constexpr uint64_t kMaxVtpDecodedBytes = uint64_t{2} << 30;

// InvalidArgument naming the file and offset for verts, strips, non-triangle polys,
// out-of-range point indices, non-monotonic offsets, offsets or connectivity with more than
// one component, arrays decoding past kMaxVtpDecodedBytes or any decoding error.
absl::StatusOr<mesh::PolyData> ParseVtp(absl::string_view bytes, absl::string_view path);
absl::StatusOr<mesh::PolyData> ReadVtp(const std::string& path);

}  // namespace clearflow::io
