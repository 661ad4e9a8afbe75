#include "common/io/nrrd_reader.h"

#include <charconv>
#include <cmath>
#include <map>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "common/io/byte_cursor.h"
#include "common/io/finish_snapshot.h"
#include "common/io/scalar_type.h"
#include "common/io/zlib_codec.h"

namespace clearflow::io {
namespace {

constexpr uint64_t kMaxInflateRatio = 1032;  // zlib's bound, see vtk_xml_data_array.cc

struct Field {
  std::string value;
  size_t offset = 0;
};

std::vector<absl::string_view> Words(absl::string_view s) {
  return absl::StrSplit(s, absl::ByAnyChar(" \t"), absl::SkipEmpty());
}

// "(1,0,0)" -> {1,0,0}; "none" -> nullopt with ok.
bool ParseVector(absl::string_view w, std::vector<double>& out) {
  out.clear();
  w = absl::StripAsciiWhitespace(w);
  if (!absl::ConsumePrefix(&w, "(") || !absl::ConsumeSuffix(&w, ")")) return false;
  for (absl::string_view part : absl::StrSplit(w, ',')) {
    double v = 0;
    if (!absl::SimpleAtod(absl::StripAsciiWhitespace(part), &v) || !std::isfinite(v)) return false;
    out.push_back(v);
  }
  return true;
}

// Splits "space directions" into its per-axis words: vectors may contain blanks.
std::vector<std::string> SplitVectors(absl::string_view s) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for (char ch : s) {
    if (ch == '(') ++depth;
    if (ch == ')') --depth;
    if ((ch == ' ' || ch == '\t') && depth == 0) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else if (ch != ' ' || depth == 0) {
      cur += ch;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

}  // namespace

absl::StatusOr<field::Snapshot> ReadNrrd(const std::string& path, const FileScope& scope) {
  absl::StatusOr<std::string> file = scope.ReadBytes(path);
  if (!file.ok()) return file.status();
  const std::string name = scope.Name(path);  // how messages call the header
  ByteCursor c(*file, name, 0, true);
  const absl::string_view magic = c.ReadLine();
  if (!absl::StartsWith(magic, "NRRD000") || magic.size() != 8 || magic[7] < '1' || magic[7] > '5')
    return c.ErrorAt(0, absl::StrCat("expected the magic NRRD0001 ... NRRD0005, got \"",
                                     magic.substr(0, 16), "\""));
  std::map<std::string, Field> fields;
  bool blank_line = false;
  while (!c.AtEnd()) {
    const size_t at = c.offset();
    const absl::string_view line = c.ReadLine();
    if (line.empty()) {
      blank_line = true;
      break;
    }
    if (line[0] == '#') continue;
    if (line.find(":=") != absl::string_view::npos) continue;  // key/value pairs: not used
    const size_t colon = line.find(": ");
    if (colon == absl::string_view::npos)
      return c.ErrorAt(at,
                       absl::StrCat("expected \"field: value\", got \"", line.substr(0, 60), "\""));
    std::string key = absl::AsciiStrToLower(std::string(line.substr(0, colon)));
    // NRRD allows some fields with or without blanks ("data file" / "datafile").
    if (key == "datafile") key = "data file";
    if (key == "lineskip") key = "line skip";
    if (key == "byteskip") key = "byte skip";
    if (key == "centerings") key = "centers";
    if (fields.count(key)) return c.ErrorAt(at, absl::StrCat("field \"", key, "\" appears twice"));
    fields[key] = {std::string(absl::StripAsciiWhitespace(line.substr(colon + 2))), at};
  }
  auto get = [&](const std::string& key) -> const Field* {
    auto it = fields.find(key);
    return it == fields.end() ? nullptr : &it->second;
  };
  auto need = [&](const std::string& key) -> absl::StatusOr<const Field*> {
    const Field* f = get(key);
    if (!f) return c.ErrorAt(c.offset(), absl::StrCat("the header has no \"", key, ":\" field"));
    return f;
  };
  absl::StatusOr<const Field*> type_f = need("type");
  if (!type_f.ok()) return type_f.status();
  std::optional<ScalarType> type = ParseNrrdType((*type_f)->value);
  if (!type)
    return c.ErrorAt((*type_f)->offset,
                     absl::StrCat("unsupported type \"", (*type_f)->value, "\""));
  absl::StatusOr<const Field*> dim_f = need("dimension");
  if (!dim_f.ok()) return dim_f.status();
  int dim = 0;
  if (!absl::SimpleAtoi((*dim_f)->value, &dim) || (dim != 3 && dim != 4))
    return c.ErrorAt((*dim_f)->offset,
                     absl::StrCat("dimension must be 3 (scalar) or 4 (components + 3 spatial "
                                  "axes), got \"",
                                  (*dim_f)->value, "\""));
  absl::StatusOr<const Field*> sizes_f = need("sizes");
  if (!sizes_f.ok()) return sizes_f.status();
  std::vector<int64_t> sizes;
  for (absl::string_view w : Words((*sizes_f)->value)) {
    int64_t v = 0;
    if (!absl::SimpleAtoi(w, &v) || v < 1 || v > (int64_t{1} << 31))
      return c.ErrorAt((*sizes_f)->offset,
                       absl::StrCat("sizes must be integers in [1, 2^31], got \"", w, "\""));
    sizes.push_back(v);
  }
  if (int(sizes.size()) != dim)
    return c.ErrorAt((*sizes_f)->offset,
                     absl::StrCat("sizes has ", sizes.size(), " entries, dimension is ", dim));
  const int first_spatial = dim - 3;
  const int components = dim == 4 ? int(sizes[0]) : 1;
  if (components != 1 && components != 3 && components != 9)
    return c.ErrorAt((*sizes_f)->offset,
                     absl::StrCat("the first of 4 axes must have size 1, 3 or 9 "
                                  "(scalar, vector, tensor), got ",
                                  components));
  math::Index3 dims;
  for (int a = 0; a < 3; ++a) dims[a] = sizes[size_t(first_spatial + a)];

  math::Vec3 spacing = math::Vec3::Ones(), origin = math::Vec3::Zero();
  if (const Field* f = get("space directions")) {
    const std::vector<std::string> dirs = SplitVectors(f->value);
    if (int(dirs.size()) != dim)
      return c.ErrorAt(f->offset, absl::StrCat("space directions has ", dirs.size(),
                                               " entries, dimension is ", dim));
    for (int axis = 0; axis < dim; ++axis) {
      const std::string& d = dirs[size_t(axis)];
      if (axis < first_spatial) {
        if (d != "none")
          return c.ErrorAt(f->offset, "space directions of the component axis must be \"none\"");
        continue;
      }
      std::vector<double> v;
      const int a = axis - first_spatial;
      if (!ParseVector(d, v) || v.size() != 3)
        return c.ErrorAt(f->offset,
                         absl::StrCat("space directions entry \"", d, "\" is not a 3-vector"));
      for (int k = 0; k < 3; ++k) {
        if ((k == a) != (v[size_t(k)] != 0.0) || v[size_t(a)] < 0)
          return c.ErrorAt(f->offset,
                           absl::StrCat("space directions entry \"", d, "\" for axis ", a,
                                        " is not axis-aligned with a positive step; only "
                                        "axis-aligned grids are supported"));
      }
      spacing[a] = v[size_t(a)];
    }
  } else if (const Field* f2 = get("spacings")) {
    std::vector<absl::string_view> w = Words(f2->value);
    if (int(w.size()) != dim)
      return c.ErrorAt(f2->offset,
                       absl::StrCat("spacings has ", w.size(), " entries, dimension is ", dim));
    for (int a = 0; a < 3; ++a) {
      if (!absl::SimpleAtod(w[size_t(first_spatial + a)], &spacing[a]) ||
          !std::isfinite(spacing[a]) || spacing[a] <= 0)
        return c.ErrorAt(f2->offset, absl::StrCat("spacings entry \"", w[size_t(first_spatial + a)],
                                                  "\" must be a finite number > 0"));
    }
  }
  if (const Field* f = get("space origin")) {
    std::vector<double> v;
    if (!ParseVector(f->value, v) || v.size() != 3)
      return c.ErrorAt(f->offset,
                       absl::StrCat("space origin \"", f->value, "\" is not a 3-vector"));
    origin = math::Vec3(v[0], v[1], v[2]);
  }
  field::Snapshot snap;
  snap.grid = field::UniformGrid::Make(dims, origin, spacing);
  if (absl::Status s = snap.grid.Validate(); !s.ok())
    return c.ErrorAt((*sizes_f)->offset, s.message());

  // Where the data is.
  absl::StatusOr<const Field*> enc_f = need("encoding");
  if (!enc_f.ok()) return enc_f.status();
  const std::string enc = absl::AsciiStrToLower((*enc_f)->value);
  const bool gzip = enc == "gzip" || enc == "gz";
  const bool ascii = enc == "ascii" || enc == "text" || enc == "txt";
  if (!gzip && !ascii && enc != "raw")
    return c.ErrorAt((*enc_f)->offset, absl::StrCat("encoding \"", enc,
                                                    "\" is not supported "
                                                    "(raw, gzip or ascii)"));
  bool little = kHostLittleEndian;
  if (const Field* f = get("endian")) {
    if (f->value == "little")
      little = true;
    else if (f->value == "big")
      little = false;
    else
      return c.ErrorAt(f->offset,
                       absl::StrCat("endian must be little or big, got \"", f->value, "\""));
  } else if (ScalarSize(*type) > 1 && !ascii) {
    return c.ErrorAt(c.offset(),
                     "the header has no \"endian:\" field, needed for multi-byte types");
  }
  std::string data_name = name;
  std::string detached;
  absl::string_view data = absl::string_view(*file).substr(c.position());
  size_t data_base = c.offset();
  if (const Field* f = get("data file")) {
    if (f->value == "LIST" || Words(f->value).size() > 1)
      return c.ErrorAt(f->offset,
                       "multi-file data (\"data file: LIST\" or a format string) is not supported");
    // Through the scope: confined to the data root, the data file must resolve inside it.
    absl::StatusOr<std::string> data_path = scope.Resolve(path, f->value);
    if (!data_path.ok())
      return absl::Status(
          data_path.status().code(),
          c.ErrorAt(f->offset, absl::StrCat("data file ", scope.Quote(f->value), " ",
                                            data_path.status().message()))
              .message());
    absl::StatusOr<std::string> bytes = scope.ReadBytes(*data_path);
    if (!bytes.ok())
      return absl::Status(bytes.status().code(),
                          absl::StrCat(name, ": data file ", scope.Quote(f->value), ": ",
                                       bytes.status().message()));
    data_name = scope.Name(*data_path);
    detached = *std::move(bytes);
    data = detached;
    data_base = 0;
  } else if (!blank_line) {
    return c.Error(
        "the header ends without the blank line before attached data, and has no \"data file:\"");
  }
  ByteCursor d(data, data_name, data_base, ascii);
  int64_t line_skip = 0, byte_skip = 0;
  if (const Field* f = get("line skip");
      f && (!absl::SimpleAtoi(f->value, &line_skip) || line_skip < 0))
    return c.ErrorAt(f->offset, "line skip must be an integer >= 0");
  if (const Field* f = get("byte skip");
      f && (!absl::SimpleAtoi(f->value, &byte_skip) || byte_skip < -1))
    return c.ErrorAt(f->offset, "byte skip must be an integer >= -1");
  for (int64_t i = 0; i < line_skip && !d.AtEnd(); ++i) d.ReadLine();

  const uint64_t count = uint64_t(snap.grid.NumPoints()) * uint64_t(components);
  const uint64_t nbytes = count * uint64_t(ScalarSize(*type));
  std::vector<float> values(0);
  if (ascii) {
    if (count > (d.remaining() + 1) / 2)
      return d.Error(
          absl::StrCat("needs ", count, " ascii values, only ", d.remaining(), " bytes remain"));
    values.resize(size_t(count));
    for (uint64_t i = 0; i < count; ++i) {
      const absl::string_view tok = d.NextToken();
      double v = 0;
      const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
      if (tok.empty() || r.ec != std::errc() || r.ptr != tok.data() + tok.size())
        return d.Error(absl::StrCat("expected ascii value ", i, " of ", count));
      values[size_t(i)] = float(v);
    }
  } else {
    std::string inflated;
    absl::string_view raw;
    if (gzip) {
      if (byte_skip < 0) return c.Error("byte skip -1 is only allowed with raw encoding");
      const uint64_t want = nbytes + uint64_t(byte_skip);
      if (want > kMaxInflateRatio * d.remaining() + 64)
        return d.Error(absl::StrCat("gzip data of ", d.remaining(), " bytes cannot hold ", want,
                                    " bytes (truncated file or lying sizes?)"));
      inflated.resize(size_t(want));
      if (absl::Status s = InflateExact(d.Rest(), ZFormat::kGzip, inflated.data(), inflated.size());
          !s.ok())
        return d.Error(s.message());
      raw = absl::string_view(inflated).substr(size_t(byte_skip));
    } else {
      if (byte_skip == -1) {
        if (nbytes > d.remaining())
          return d.Error(
              absl::StrCat("needs ", nbytes, " bytes of data, only ", d.remaining(), " remain"));
        d.SeekTo(d.position() + d.remaining() - size_t(nbytes));
      } else if (absl::Status s =
                     d.Take(size_t(std::min<uint64_t>(uint64_t(byte_skip), d.remaining() + 1)),
                            "byte skip")
                         .status();
                 !s.ok()) {
        return s;
      }
      absl::StatusOr<absl::string_view> b = d.Take(size_t(nbytes), "voxel data");
      if (!b.ok()) return b.status();
      raw = *b;
    }
    values.resize(size_t(count));
    ConvertToFloat(raw.data(), size_t(count), *type, little, values.data());
  }
  field::PointArray a;
  a.kind = field::ArrayKind(components);
  if (const Field* f = get("content"); f && !f->value.empty())
    a.name = f->value;
  else
    a.name = components == 1 ? "scalars" : components == 3 ? "velocity" : "tensors";
  a.values = std::move(values);
  snap.arrays.push_back(std::move(a));
  if (absl::Status s = FinishSnapshot(snap, name); !s.ok()) return s;
  return snap;
}

}  // namespace clearflow::io
