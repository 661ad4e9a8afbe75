#include "common/io/scalar_type.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace clearflow::io {
namespace {

template <typename T>
T LoadValue(const char* p, bool swap) {
  using U = std::conditional_t<
      sizeof(T) == 1, uint8_t,
      std::conditional_t<sizeof(T) == 2, uint16_t,
                         std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;
  U u;
  std::memcpy(&u, p, sizeof(U));
  if (swap) {
    if constexpr (sizeof(U) == 2) u = __builtin_bswap16(u);
    if constexpr (sizeof(U) == 4) u = __builtin_bswap32(u);
    if constexpr (sizeof(U) == 8) u = __builtin_bswap64(u);
  }
  T v;
  std::memcpy(&v, &u, sizeof(T));
  return v;
}

template <typename Out>
void Convert(const char* src, size_t count, ScalarType type, bool little_endian, Out* out) {
  const bool swap = little_endian != kHostLittleEndian;
  auto run = [&](auto tag) {
    using T = decltype(tag);
    for (size_t i = 0; i < count; ++i)
      out[i] = static_cast<Out>(LoadValue<T>(src + i * sizeof(T), swap));
  };
  switch (type) {
    case ScalarType::kInt8:
      run(int8_t{});
      break;
    case ScalarType::kUInt8:
      run(uint8_t{});
      break;
    case ScalarType::kInt16:
      run(int16_t{});
      break;
    case ScalarType::kUInt16:
      run(uint16_t{});
      break;
    case ScalarType::kInt32:
      run(int32_t{});
      break;
    case ScalarType::kUInt32:
      run(uint32_t{});
      break;
    case ScalarType::kInt64:
      run(int64_t{});
      break;
    case ScalarType::kUInt64:
      run(uint64_t{});
      break;
    case ScalarType::kFloat32:
      run(float{});
      break;
    case ScalarType::kFloat64:
      run(double{});
      break;
  }
}

}  // namespace

int ScalarSize(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
    case ScalarType::kUInt8:
      return 1;
    case ScalarType::kInt16:
    case ScalarType::kUInt16:
      return 2;
    case ScalarType::kInt32:
    case ScalarType::kUInt32:
    case ScalarType::kFloat32:
      return 4;
    case ScalarType::kInt64:
    case ScalarType::kUInt64:
    case ScalarType::kFloat64:
      return 8;
  }
  return 1;
}

bool IsFloatingPoint(ScalarType type) {
  return type == ScalarType::kFloat32 || type == ScalarType::kFloat64;
}

absl::string_view VtkXmlTypeName(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
      return "Int8";
    case ScalarType::kUInt8:
      return "UInt8";
    case ScalarType::kInt16:
      return "Int16";
    case ScalarType::kUInt16:
      return "UInt16";
    case ScalarType::kInt32:
      return "Int32";
    case ScalarType::kUInt32:
      return "UInt32";
    case ScalarType::kInt64:
      return "Int64";
    case ScalarType::kUInt64:
      return "UInt64";
    case ScalarType::kFloat32:
      return "Float32";
    case ScalarType::kFloat64:
      return "Float64";
  }
  return "UInt8";
}

std::optional<ScalarType> ParseVtkXmlType(absl::string_view name) {
  for (int t = 0; t <= int(ScalarType::kFloat64); ++t)
    if (name == VtkXmlTypeName(ScalarType(t))) return ScalarType(t);
  // Old VTK XML files (version 0.1) may spell vtkIdType as "Int64"/"Int32" already; "Char"
  // and "String" are not numeric arrays we can use.
  return std::nullopt;
}

std::optional<ScalarType> ParseVtkLegacyType(absl::string_view raw) {
  const std::string name = absl::AsciiStrToLower(std::string(raw));
  if (name == "unsigned_char") return ScalarType::kUInt8;
  if (name == "char" || name == "signed_char") return ScalarType::kInt8;
  if (name == "short") return ScalarType::kInt16;
  if (name == "unsigned_short") return ScalarType::kUInt16;
  if (name == "int") return ScalarType::kInt32;
  if (name == "unsigned_int") return ScalarType::kUInt32;
  if (name == "long" || name == "vtktypeint64" || name == "vtkidtype") return ScalarType::kInt64;
  if (name == "unsigned_long" || name == "vtktypeuint64") return ScalarType::kUInt64;
  if (name == "float") return ScalarType::kFloat32;
  if (name == "double") return ScalarType::kFloat64;
  return std::nullopt;
}

std::optional<ScalarType> ParseNrrdType(absl::string_view raw) {
  const std::string n = absl::AsciiStrToLower(std::string(raw));
  // Spellings from the NRRD format definition (teem.sourceforge.net/nrrd/format.html#type).
  if (n == "signed char" || n == "int8" || n == "int8_t") return ScalarType::kInt8;
  if (n == "uchar" || n == "unsigned char" || n == "uint8" || n == "uint8_t")
    return ScalarType::kUInt8;
  if (n == "short" || n == "short int" || n == "signed short" || n == "signed short int" ||
      n == "int16" || n == "int16_t")
    return ScalarType::kInt16;
  if (n == "ushort" || n == "unsigned short" || n == "unsigned short int" || n == "uint16" ||
      n == "uint16_t")
    return ScalarType::kUInt16;
  if (n == "int" || n == "signed int" || n == "int32" || n == "int32_t") return ScalarType::kInt32;
  if (n == "uint" || n == "unsigned int" || n == "uint32" || n == "uint32_t")
    return ScalarType::kUInt32;
  if (n == "longlong" || n == "long long" || n == "long long int" || n == "signed long long" ||
      n == "signed long long int" || n == "int64" || n == "int64_t")
    return ScalarType::kInt64;
  if (n == "ulonglong" || n == "unsigned long long" || n == "unsigned long long int" ||
      n == "uint64" || n == "uint64_t")
    return ScalarType::kUInt64;
  if (n == "float") return ScalarType::kFloat32;
  if (n == "double") return ScalarType::kFloat64;
  return std::nullopt;
}

void ConvertToFloat(const char* src, size_t count, ScalarType type, bool little_endian,
                    float* out) {
  if (type == ScalarType::kFloat32 && little_endian == kHostLittleEndian) {
    std::memcpy(out, src, count * sizeof(float));
    return;
  }
  Convert(src, count, type, little_endian, out);
}

void ConvertToInt64(const char* src, size_t count, ScalarType type, bool little_endian,
                    int64_t* out) {
  if (IsFloatingPoint(type)) {
    // Connectivity stored as floats is unusual but legal; truncate like a C cast, guarding
    // against NaN and out-of-range values (undefined behaviour in a plain cast).
    std::vector<double> tmp(count);
    Convert(src, count, type, little_endian, tmp.data());
    for (size_t i = 0; i < count; ++i)
      out[i] = std::isfinite(tmp[i]) && std::fabs(tmp[i]) < 9.2e18 ? int64_t(tmp[i]) : -1;
    return;
  }
  Convert(src, count, type, little_endian, out);
}

int64_t FirstNonFinite(std::span<const float> values) {
  for (size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) return int64_t(i);
  return -1;
}

}  // namespace clearflow::io
