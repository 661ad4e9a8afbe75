// Decoding of one VTK XML <DataArray> in any of the layouts VTK writes: format="ascii",
// "binary" (inline base64) or "appended" (raw or base64 <AppendedData>), each with or without
// vtkZLibDataCompressor, UInt32 or UInt64 headers, either byte order. Shared by the .vti and
// .vtp readers. Layouts follow vtkXMLDataParser (VTK 9.1):
//   uncompressed: [header: byte count N][N bytes]
//   compressed:   [header: nblocks, block size, last block size, nblocks compressed sizes]
//                 [the zlib blocks back to back]
// Inline base64 encodes an uncompressed array as one stream and a compressed one as two (the
// header, then the blocks), which vtkBase64InputStream's EndReading separates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/field/point_array.h"
#include "common/io/scalar_type.h"
#include "common/io/xml_parser.h"

namespace clearflow::io {

// File-level settings from <VTKFile> and <AppendedData>.
struct VtkXmlFile {
  absl::string_view path;
  absl::string_view bytes;  // the whole file
  XmlDocument doc;
  bool little_endian = true;
  int header_bytes = 4;  // UInt32 (VTK's default) or UInt64
  bool zlib = false;
  size_t appended_start = absl::string_view::npos;  // first byte after the '_'
  bool appended_base64 = false;
};

// Parses the XML, checks <VTKFile type=expected_type>, reads byte_order, header_type,
// compressor and locates the appended data.
absl::StatusOr<VtkXmlFile> OpenVtkXml(absl::string_view path, absl::string_view bytes,
                                      absl::string_view expected_type);

// An array's values as stored: `bytes` holds tuples * components values of `type` in the
// byte order `little_endian`.
struct RawArray {
  std::string name;
  ScalarType type = ScalarType::kFloat32;
  int components = 1;
  int64_t tuples = 0;
  bool little_endian = kHostLittleEndian;
  std::string bytes;
};

inline constexpr int kMaxComponents = 1024;

// Decodes `element` (a <DataArray>) holding `tuples` tuples. Errors name the file, the byte
// offset and the array; InvalidArgument before anything is allocated or inflated when the array
// would decode to more than `max_bytes` (what a caller's limit has left).
absl::StatusOr<RawArray> DecodeDataArray(const VtkXmlFile& file, const XmlElement& element,
                                         int64_t tuples,
                                         uint64_t max_bytes = UINT64_MAX);

// Converts to a float32 point array (1, 3 or 9 components). NaN/Inf values are kept: the
// reader's FinishSnapshot makes their points invalid.
absl::StatusOr<field::PointArray> ToPointArray(const RawArray& raw, absl::string_view path);
std::vector<float> ToFloats(const RawArray& raw);
std::vector<int64_t> ToInt64s(const RawArray& raw);

}  // namespace clearflow::io
