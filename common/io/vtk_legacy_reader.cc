#include "common/io/vtk_legacy_reader.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "common/io/byte_cursor.h"
#include "common/io/finish_snapshot.h"
#include "common/io/scalar_type.h"

namespace clearflow::io {
namespace {

constexpr uint64_t kMaxTuples = uint64_t{1} << 40;
constexpr int kMaxLegacyComponents = 1024;

std::vector<absl::string_view> Words(absl::string_view line) {
  return absl::StrSplit(line, absl::ByAnyChar(" \t\r\f\v"), absl::SkipEmpty());
}

// VTK >= 8 writes names with blanks and other specials as %XX (vtkDataWriter::EncodeString).
std::string DecodeName(absl::string_view raw) {
  std::string out;
  for (size_t i = 0; i < raw.size(); ++i) {
    int hex = 0;
    if (raw[i] == '%' && i + 2 < raw.size() + 0 &&
        absl::SimpleHexAtoi(raw.substr(i + 1, 2), &hex)) {
      out += char(hex);
      i += 2;
    } else {
      out += raw[i];
    }
  }
  return out;
}

class LegacyParser {
 public:
  LegacyParser(absl::string_view bytes, absl::string_view path)
      : path_(path), c_(bytes, path, 0, true) {}

  absl::StatusOr<field::Snapshot> Run();

 private:
  absl::Status Header();
  // Reads `tuples` x `components` values of `type`; stores them (as a point array named
  // `name`) when `keep`, else skips them.
  absl::Status Values(const std::string& name, ScalarType type, uint64_t tuples, int components,
                      bool keep, std::vector<float>* out);
  absl::Status Attribute(absl::string_view keyword, const std::vector<absl::string_view>& w,
                         size_t line_offset);
  absl::Status FieldBlock(const std::vector<absl::string_view>& w, size_t line_offset,
                          bool dataset_level);
  absl::Status KeepArray(std::string name, int components, std::vector<float> values,
                         size_t offset);
  void SkipMetadata();
  absl::StatusOr<ScalarType> Type(absl::string_view name, size_t offset);
  absl::StatusOr<int64_t> Int(absl::string_view word, size_t offset, absl::string_view what,
                              int64_t lo, int64_t hi);

  absl::string_view path_;
  ByteCursor c_;
  bool binary_ = false;
  field::Snapshot snap_;
  bool have_dims_ = false;
  math::Index3 dims_ = math::Index3::Ones();
  bool have_time_ = false;
  uint64_t section_tuples_ = 0;
  bool in_point_data_ = false;
  bool in_cell_data_ = false;
  double title_time_ = 0.0;
  bool have_title_time_ = false;
};

absl::StatusOr<int64_t> LegacyParser::Int(absl::string_view word, size_t offset,
                                          absl::string_view what, int64_t lo, int64_t hi) {
  int64_t v = 0;
  if (!absl::SimpleAtoi(word, &v) || v < lo || v > hi)
    return c_.ErrorAt(offset, absl::StrCat(what, " must be an integer in [", lo, ", ", hi,
                                           "], got \"", word, "\""));
  return v;
}

absl::StatusOr<ScalarType> LegacyParser::Type(absl::string_view name, size_t offset) {
  std::optional<ScalarType> t = ParseVtkLegacyType(name);
  if (!t)
    return c_.ErrorAt(offset, absl::StrCat("unsupported data type \"", name,
                                           "\" (expected unsigned_char, char, short, "
                                           "unsigned_short, int, unsigned_int, long, "
                                           "unsigned_long, float, double or vtkIdType)"));
  return *t;
}

absl::Status LegacyParser::Header() {
  const absl::string_view magic = c_.ReadLine();
  constexpr absl::string_view kMagic = "# vtk DataFile Version ";
  if (!absl::StartsWithIgnoreCase(magic, kMagic))
    return c_.ErrorAt(0, "expected \"# vtk DataFile Version x.y\" on the first line");
  double version = 0;
  if (!absl::SimpleAtod(Words(magic.substr(kMagic.size())).empty()
                            ? absl::string_view()
                            : Words(magic.substr(kMagic.size()))[0],
                        &version) ||
      version < 1.0 || version >= 6.0)
    return c_.ErrorAt(0, absl::StrCat("unsupported legacy VTK version in \"", magic,
                                      "\" (expected 1.0 ... 5.x)"));
  const absl::string_view title = c_.ReadLine();
  for (absl::string_view w : Words(title)) {
    if (absl::StartsWith(w, "t=") && absl::SimpleAtod(w.substr(2), &title_time_) &&
        std::isfinite(title_time_)) {
      have_title_time_ = true;
      break;
    }
  }
  const size_t fmt_offset = c_.offset();
  const std::string fmt =
      absl::AsciiStrToUpper(std::string(absl::StripAsciiWhitespace(c_.ReadLine())));
  if (fmt == "BINARY")
    binary_ = true;
  else if (fmt != "ASCII")
    return c_.ErrorAt(fmt_offset,
                      absl::StrCat("expected ASCII or BINARY on line 3, got \"", fmt, "\""));
  c_.SkipWhitespace();
  const size_t ds_offset = c_.offset();
  const std::vector<absl::string_view> ds = Words(c_.ReadLine());
  if (ds.size() != 2 || !absl::EqualsIgnoreCase(ds[0], "DATASET"))
    return c_.ErrorAt(ds_offset, "expected \"DATASET STRUCTURED_POINTS\"");
  if (!absl::EqualsIgnoreCase(ds[1], "STRUCTURED_POINTS"))
    return c_.ErrorAt(
        ds_offset, absl::StrCat("DATASET ", ds[1], " is not supported (only STRUCTURED_POINTS)"));
  return absl::OkStatus();
}

absl::Status LegacyParser::Values(const std::string& name, ScalarType type, uint64_t tuples,
                                  int components, bool keep, std::vector<float>* out) {
  const uint64_t count = tuples * uint64_t(components);
  if (binary_) {
    const uint64_t nbytes = count * uint64_t(ScalarSize(type));
    if (nbytes > c_.remaining())
      return c_.Error(absl::StrCat("array '", name, "' needs ", nbytes, " bytes (", tuples,
                                   " tuples x ", components, " components), only ", c_.remaining(),
                                   " remain (truncated file or wrong size?)"));
    absl::StatusOr<absl::string_view> data = c_.Take(size_t(nbytes), name);
    if (!data.ok()) return data.status();
    if (keep) {
      out->resize(size_t(count));
      ConvertToFloat(data->data(), size_t(count), type, /*little_endian=*/false, out->data());
    }
    return absl::OkStatus();
  }
  // ASCII: every value takes at least one character and one separator.
  if (count > (c_.remaining() + 1) / 2)
    return c_.Error(absl::StrCat("array '", name, "' needs ", count, " ascii values, only ",
                                 c_.remaining(), " bytes remain (truncated file?)"));
  if (keep) out->resize(size_t(count));
  for (uint64_t i = 0; i < count; ++i) {
    const size_t at = c_.offset();
    const absl::string_view tok = c_.NextToken();
    double v = 0;
    const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (tok.empty() || r.ec != std::errc() || r.ptr != tok.data() + tok.size())
      return c_.ErrorAt(
          tok.empty() ? at : c_.offset() - tok.size(),
          absl::StrCat("array '", name, "': expected value ", i, " of ", count,
                       tok.empty() ? ", found end of file"
                                   : absl::StrCat(", found \"", tok.substr(0, 32), "\"")));
    if (keep) (*out)[size_t(i)] = static_cast<float>(v);
  }
  return absl::OkStatus();
}

absl::Status LegacyParser::KeepArray(std::string name, int components, std::vector<float> values,
                                     size_t offset) {
  if (snap_.FindArray(name))
    return c_.ErrorAt(offset, absl::StrCat("duplicate point array '", name, "'"));
  field::PointArray a;
  a.name = std::move(name);
  a.kind = field::ArrayKind(components);
  a.values = std::move(values);
  snap_.arrays.push_back(std::move(a));
  return absl::OkStatus();
}

void LegacyParser::SkipMetadata() {
  // VTK >= 8 may follow an array with "METADATA" and lines up to an empty line.
  if (!absl::EqualsIgnoreCase(c_.PeekToken(), "METADATA")) return;
  c_.NextToken();
  c_.ReadLine();
  while (!c_.AtEnd()) {
    if (absl::StripAsciiWhitespace(c_.ReadLine()).empty()) return;
  }
}

absl::Status LegacyParser::FieldBlock(const std::vector<absl::string_view>& w, size_t line_offset,
                                      bool dataset_level) {
  if (w.size() < 3) return c_.ErrorAt(line_offset, "expected \"FIELD name numArrays\"");
  absl::StatusOr<int64_t> narrays = Int(w[2], line_offset, "FIELD numArrays", 0, 1 << 20);
  if (!narrays.ok()) return narrays.status();
  for (int64_t k = 0; k < *narrays; ++k) {
    c_.SkipWhitespace();
    const size_t at = c_.offset();
    const std::vector<absl::string_view> a = Words(c_.ReadLine());
    if (a.size() == 1 && a[0] == "NULL_ARRAY") continue;
    if (a.size() != 4)
      return c_.ErrorAt(at, absl::StrCat("FIELD array ", k,
                                         ": expected \"name numComponents "
                                         "numTuples type\""));
    const std::string name = DecodeName(a[0]);
    absl::StatusOr<int64_t> nc =
        Int(a[1], at, "FIELD array numComponents", 1, kMaxLegacyComponents);
    if (!nc.ok()) return nc.status();
    absl::StatusOr<int64_t> nt = Int(a[2], at, "FIELD array numTuples", 0, int64_t(kMaxTuples));
    if (!nt.ok()) return nt.status();
    absl::StatusOr<ScalarType> type = Type(a[3], at);
    if (!type.ok()) return type.status();
    const bool is_time = dataset_level && (name == "TIME" || name == "TimeValue") && *nt >= 1;
    const bool keep_point = in_point_data_ && !dataset_level && (*nc == 1 || *nc == 3 || *nc == 9);
    if (keep_point && uint64_t(*nt) != section_tuples_)
      return c_.ErrorAt(at, absl::StrCat("FIELD array '", name, "' has ", *nt,
                                         " tuples, POINT_DATA declares ", section_tuples_));
    std::vector<float> values;
    if (absl::Status s =
            Values(name, *type, uint64_t(*nt), int(*nc), keep_point || is_time, &values);
        !s.ok())
      return s;
    SkipMetadata();
    if (is_time) {
      if (!std::isfinite(values[0])) return c_.ErrorAt(at, "FIELD array TIME is not finite");
      snap_.time = values[0];
      have_time_ = true;
    } else if (keep_point) {
      if (absl::Status s = KeepArray(name, int(*nc), std::move(values), at); !s.ok()) return s;
    }
  }
  return absl::OkStatus();
}

absl::Status LegacyParser::Attribute(absl::string_view keyword,
                                     const std::vector<absl::string_view>& w, size_t at) {
  const std::string key = absl::AsciiStrToUpper(std::string(keyword));
  const bool keep_section = in_point_data_;
  if (key == "FIELD") return FieldBlock(w, at, false);
  if (key == "LOOKUP_TABLE") {  // a table of RGBA entries: "LOOKUP_TABLE name size"
    if (w.size() < 3) return c_.ErrorAt(at, "expected \"LOOKUP_TABLE name size\"");
    absl::StatusOr<int64_t> n = Int(w[2], at, "LOOKUP_TABLE size", 0, int64_t(kMaxTuples));
    if (!n.ok()) return n.status();
    return Values("LOOKUP_TABLE", binary_ ? ScalarType::kUInt8 : ScalarType::kFloat32, uint64_t(*n),
                  4, false, nullptr);
  }
  if (key == "SCALARS" || key == "VECTORS" || key == "NORMALS" || key == "TENSORS" ||
      key == "TENSORS6" || key == "TEXTURE_COORDINATES" || key == "COLOR_SCALARS") {
    if (w.size() < 3)
      return c_.ErrorAt(at, absl::StrCat("expected \"", key, " name ",
                                         key == "COLOR_SCALARS" ? "nValues" : "type", "\""));
    const std::string name = DecodeName(w[1]);
    int components = 1;
    ScalarType type = ScalarType::kFloat32;
    if (key == "COLOR_SCALARS") {
      absl::StatusOr<int64_t> nv = Int(w[2], at, "COLOR_SCALARS nValues", 1, kMaxLegacyComponents);
      if (!nv.ok()) return nv.status();
      components = int(*nv);
      type = binary_ ? ScalarType::kUInt8 : ScalarType::kFloat32;
    } else if (key == "TEXTURE_COORDINATES") {
      if (w.size() < 4) return c_.ErrorAt(at, "expected \"TEXTURE_COORDINATES name dim type\"");
      absl::StatusOr<int64_t> d = Int(w[2], at, "TEXTURE_COORDINATES dim", 1, 3);
      if (!d.ok()) return d.status();
      components = int(*d);
      absl::StatusOr<ScalarType> t = Type(w[3], at);
      if (!t.ok()) return t.status();
      type = *t;
    } else {
      absl::StatusOr<ScalarType> t = Type(w[2], at);
      if (!t.ok()) return t.status();
      type = *t;
      components = key == "SCALARS" ? 1 : key == "TENSORS" ? 9 : key == "TENSORS6" ? 6 : 3;
      if (key == "SCALARS" && w.size() >= 4) {
        absl::StatusOr<int64_t> nc = Int(w[3], at, "SCALARS numComp", 1, 4);
        if (!nc.ok()) return nc.status();
        components = int(*nc);
      }
      if (key == "SCALARS") {
        // The LOOKUP_TABLE line is optional in practice (vtkDataReader accepts its absence).
        if (absl::EqualsIgnoreCase(c_.PeekToken(), "LOOKUP_TABLE")) {
          c_.SkipWhitespace();
          c_.ReadLine();
        }
      }
    }
    const bool keep = keep_section && key != "TEXTURE_COORDINATES" && key != "COLOR_SCALARS" &&
                      (components == 1 || components == 3 || components == 9);
    std::vector<float> values;
    if (absl::Status s = Values(name, type, section_tuples_, components, keep, &values); !s.ok())
      return s;
    SkipMetadata();
    if (keep) return KeepArray(name, components, std::move(values), at);
    return absl::OkStatus();
  }
  return c_.ErrorAt(at, absl::StrCat("unknown keyword \"", keyword.substr(0, 40),
                                     "\" in the attribute data (expected SCALARS, VECTORS, "
                                     "NORMALS, TENSORS, FIELD, POINT_DATA or CELL_DATA)"));
}

absl::StatusOr<field::Snapshot> LegacyParser::Run() {
  if (absl::Status s = Header(); !s.ok()) return s;
  math::Vec3 origin = math::Vec3::Zero(), spacing = math::Vec3::Ones();
  bool grid_done = false;
  while (true) {
    c_.SkipWhitespace();
    if (c_.AtEnd()) break;
    const size_t at = c_.offset();
    const absl::string_view line = c_.ReadLine();
    const std::vector<absl::string_view> w = Words(line);
    if (w.empty()) continue;
    const std::string key = absl::AsciiStrToUpper(std::string(w[0]));
    if (key == "DIMENSIONS") {
      if (w.size() != 4) return c_.ErrorAt(at, "expected \"DIMENSIONS nx ny nz\"");
      for (int a = 0; a < 3; ++a) {
        absl::StatusOr<int64_t> d =
            Int(w[1 + a], at, absl::StrCat("DIMENSIONS[", a, "]"), 1, int64_t{1} << 31);
        if (!d.ok()) return d.status();
        dims_[a] = *d;
      }
      have_dims_ = true;
      continue;
    }
    if (key == "ORIGIN" || key == "SPACING" || key == "ASPECT_RATIO") {
      if (w.size() != 4) return c_.ErrorAt(at, absl::StrCat("expected \"", key, " x y z\""));
      math::Vec3& v = key == "ORIGIN" ? origin : spacing;
      for (int a = 0; a < 3; ++a) {
        if (!absl::SimpleAtod(w[1 + a], &v[a]) || !std::isfinite(v[a]))
          return c_.ErrorAt(
              at, absl::StrCat(key, "[", a, "] must be a finite number, got \"", w[1 + a], "\""));
      }
      continue;
    }
    if (key == "FIELD" && !in_point_data_ && !in_cell_data_) {
      if (absl::Status s = FieldBlock(w, at, true); !s.ok()) return s;
      continue;
    }
    if (key == "POINT_DATA" || key == "CELL_DATA") {
      if (!grid_done) {
        if (!have_dims_) return c_.ErrorAt(at, absl::StrCat(key, " before DIMENSIONS"));
        snap_.grid = field::UniformGrid::Make(dims_, origin, spacing);
        if (absl::Status s = snap_.grid.Validate(); !s.ok()) return c_.ErrorAt(at, s.message());
        grid_done = true;
      }
      if (w.size() != 2) return c_.ErrorAt(at, absl::StrCat("expected \"", key, " n\""));
      absl::StatusOr<int64_t> n = Int(w[1], at, key, 0, int64_t(kMaxTuples));
      if (!n.ok()) return n.status();
      in_point_data_ = key == "POINT_DATA";
      in_cell_data_ = !in_point_data_;
      if (in_point_data_ && *n != snap_.grid.NumPoints())
        return c_.ErrorAt(at, absl::StrCat("POINT_DATA ", *n, " does not match the ",
                                           snap_.grid.NumPoints(), " points of DIMENSIONS"));
      section_tuples_ = uint64_t(*n);
      continue;
    }
    if (!in_point_data_ && !in_cell_data_)
      return c_.ErrorAt(at, absl::StrCat("unknown keyword \"", w[0].substr(0, 40),
                                         "\" (expected DIMENSIONS, ORIGIN, SPACING, FIELD, "
                                         "POINT_DATA or CELL_DATA)"));
    if (absl::Status s = Attribute(w[0], w, at); !s.ok()) return s;
  }
  if (!grid_done) {
    if (!have_dims_) return c_.Error("file ends without DIMENSIONS");
    snap_.grid = field::UniformGrid::Make(dims_, origin, spacing);
    if (absl::Status s = snap_.grid.Validate(); !s.ok()) return c_.Error(s.message());
  }
  if (!have_time_ && have_title_time_) snap_.time = title_time_;
  if (absl::Status s = FinishSnapshot(snap_, path_); !s.ok()) return s;
  return std::move(snap_);
}

}  // namespace

absl::StatusOr<field::Snapshot> ParseVtkLegacy(absl::string_view bytes, absl::string_view path) {
  return LegacyParser(bytes, path).Run();
}

absl::StatusOr<field::Snapshot> ReadVtkLegacy(const std::string& path) {
  absl::StatusOr<std::string> bytes = ReadFileBytes(path);
  if (!bytes.ok()) return bytes.status();
  return ParseVtkLegacy(*bytes, path);
}

}  // namespace clearflow::io
