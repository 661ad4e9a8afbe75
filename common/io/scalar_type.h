// The numeric element types of the file formats we read, their names in each format, and the
// conversion of stored bytes (either byte order) to float32 or int64, plus finding NaN/Inf.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "common/field/point_array.h"

namespace clearflow::io {

enum class ScalarType : uint8_t {
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat32,
  kFloat64
};

int ScalarSize(ScalarType type);
bool IsFloatingPoint(ScalarType type);
// VTK XML names: "Int8" ... "UInt64", "Float32", "Float64".
absl::string_view VtkXmlTypeName(ScalarType type);
std::optional<ScalarType> ParseVtkXmlType(absl::string_view name);
// Legacy VTK names: unsigned_char, char, short, ..., float, double, vtkIdType, vtktypeint64.
// "long" is 8 bytes, as vtkDataReader reads it on LP64 systems (Linux, macOS).
std::optional<ScalarType> ParseVtkLegacyType(absl::string_view name);
// NRRD type names and their C-like aliases ("float", "uchar", "unsigned char", "int32_t" ...).
std::optional<ScalarType> ParseNrrdType(absl::string_view name);

constexpr bool kHostLittleEndian = std::endian::native == std::endian::little;

// Converts `count` values of `type`, stored with the given byte order at `src`, to float32
// (doubles out of float range become +-Inf; FinishSnapshot makes such points invalid).
void ConvertToFloat(const char* src, size_t count, ScalarType type, bool little_endian, float* out);
void ConvertToInt64(const char* src, size_t count, ScalarType type, bool little_endian,
                    int64_t* out);

// Index of the first NaN or Inf value, or -1.
int64_t FirstNonFinite(std::span<const float> values);

}  // namespace clearflow::io
