#include "common/io/vtk_xml_data_array.h"

#include <charconv>
#include <cstring>
#include <limits>
#include <type_traits>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/field/uniform_grid.h"
#include "common/io/base64.h"
#include "common/io/byte_cursor.h"
#include "common/io/zlib_codec.h"

namespace clearflow::io {
namespace {

// zlib's deflate cannot expand data by more than about 1032:1 (RFC 1951 stored/fixed block
// bounds, zlib FAQ "maximum compression ratio"), so a header claiming more is a lie.
constexpr uint64_t kMaxInflateRatio = 1032;

std::string ArrayLabel(const XmlElement& e) {
  const std::string* name = e.Attribute("Name");
  return name ? absl::StrCat("DataArray '", *name, "'") : std::string("DataArray");
}

// Reads from the raw appended block.
class RawSource {
 public:
  RawSource(absl::string_view bytes, absl::string_view path, size_t start)
      : cursor_(bytes.substr(start), path, start) {}
  absl::Status Read(size_t n, absl::string_view what, absl::string_view* out, std::string*) {
    absl::StatusOr<absl::string_view> b = cursor_.Take(n, what);
    if (!b.ok()) return b.status();
    *out = *b;
    return absl::OkStatus();
  }
  void EndStream() {}
  size_t MaxRemaining() const { return cursor_.remaining(); }
  size_t offset() const { return cursor_.offset(); }
  absl::Status Error(absl::string_view m) const { return cursor_.Error(m); }

 private:
  ByteCursor cursor_;
};

// Reads from base64 text that starts at absolute offset `base`.
class Base64Source {
 public:
  Base64Source(absl::string_view text, absl::string_view path, size_t base)
      : stream_(text), path_(path), base_(base) {}
  absl::Status Read(size_t n, absl::string_view what, absl::string_view* out,
                    std::string* storage) {
    if (n > stream_.MaxRemainingBytes())
      return FileError(
          path_, base_ + stream_.chars_consumed(),
          absl::StrCat("expected ", n, " bytes of ", what, ", the base64 text holds at most ",
                       stream_.MaxRemainingBytes(), " (truncated file?)"));
    storage->clear();
    storage->reserve(n);
    if (!stream_.Read(n, *storage))
      return FileError(path_, base_ + stream_.error_index(),
                       absl::StrCat("bad or truncated base64 data in ", what));
    *out = *storage;
    return absl::OkStatus();
  }
  void EndStream() { stream_.EndStream(); }
  size_t MaxRemaining() const { return stream_.MaxRemainingBytes(); }
  size_t offset() const { return base_ + stream_.chars_consumed(); }
  absl::Status Error(absl::string_view m) const {
    return FileError(path_, base_ + stream_.chars_consumed(), m);
  }

 private:
  Base64Stream stream_;
  absl::string_view path_;
  size_t base_;
};

template <typename Source>
absl::Status ReadBinary(const VtkXmlFile& file, Source& src, const std::string& label,
                        uint64_t expected_bytes, std::string& out) {
  const int hs = file.header_bytes;
  const bool le = file.little_endian;
  std::string storage;
  absl::string_view chunk;
  if (!file.zlib) {
    if (absl::Status s = src.Read(size_t(hs), absl::StrCat(label, " header"), &chunk, &storage);
        !s.ok())
      return s;
    const uint64_t n = LoadUnsigned(chunk.data(), hs, le);
    if (n != expected_bytes)
      return src.Error(absl::StrCat(label, " header declares ", n, " bytes, expected ",
                                    expected_bytes, " (tuples x components x type size)"));
    if (absl::Status s = src.Read(size_t(n), label, &chunk, &storage); !s.ok()) return s;
    out.assign(chunk.data(), chunk.size());
    return absl::OkStatus();
  }
  if (absl::Status s =
          src.Read(size_t(3 * hs), absl::StrCat(label, " compression header"), &chunk, &storage);
      !s.ok())
    return s;
  const uint64_t nblocks = LoadUnsigned(chunk.data(), hs, le);
  const uint64_t block_size = LoadUnsigned(chunk.data() + hs, hs, le);
  const uint64_t last_size = LoadUnsigned(chunk.data() + 2 * hs, hs, le);
  if (nblocks > src.MaxRemaining() / uint64_t(hs))
    return src.Error(absl::StrCat(label, " compression header declares ", nblocks,
                                  " blocks, more than the file can hold"));
  if (absl::Status s =
          src.Read(size_t(nblocks * hs), absl::StrCat(label, " block sizes"), &chunk, &storage);
      !s.ok())
    return s;
  std::vector<uint64_t> csize(nblocks);
  uint64_t ctotal = 0;
  for (uint64_t b = 0; b < nblocks; ++b) {
    csize[b] = LoadUnsigned(chunk.data() + b * hs, hs, le);
    ctotal += csize[b];
    if (csize[b] > src.MaxRemaining())
      return src.Error(absl::StrCat(label, " compressed block ", b, " declares ", csize[b],
                                    " bytes, more than the file can hold"));
  }
  src.EndStream();
  if (last_size > block_size)
    return src.Error(absl::StrCat(label, " last block size ", last_size, " exceeds the block size ",
                                  block_size));
  const uint64_t total =
      nblocks == 0 ? 0 : (nblocks - 1) * block_size + (last_size ? last_size : block_size);
  if (nblocks > 0 && block_size == 0)
    return src.Error(absl::StrCat(label, " compression header has block size 0"));
  if (total != expected_bytes)
    return src.Error(absl::StrCat(label, " compression header declares ", total,
                                  " uncompressed bytes, expected ", expected_bytes));
  if (ctotal > src.MaxRemaining())
    return src.Error(absl::StrCat(label, " compressed blocks total ", ctotal,
                                  " bytes, more than the file holds"));
  for (uint64_t b = 0; b < nblocks; ++b) {
    const uint64_t u = (b + 1 == nblocks && last_size) ? last_size : block_size;
    if (u > kMaxInflateRatio * csize[b] + 64)
      return src.Error(absl::StrCat(label, " block ", b, ": ", csize[b],
                                    " compressed bytes cannot inflate to ", u));
  }
  // The blocks are contiguous and independent: read them at once, inflate in parallel.
  const size_t blocks_offset = src.offset();
  if (absl::Status s =
          src.Read(size_t(ctotal), absl::StrCat(label, " compressed blocks"), &chunk, &storage);
      !s.ok())
    return s;
  out.resize(size_t(expected_bytes));
  std::vector<uint64_t> cstart(nblocks + 1, 0);
  for (uint64_t b = 0; b < nblocks; ++b) cstart[b + 1] = cstart[b] + csize[b];
  std::vector<absl::Status> errors(nblocks);
  const int64_t nb = int64_t(nblocks);
#pragma omp parallel for schedule(dynamic, 4) if (nb > 8)
  for (int64_t b = 0; b < nb; ++b) {
    const uint64_t u = (uint64_t(b) + 1 == nblocks && last_size) ? last_size : block_size;
    errors[size_t(b)] =
        InflateExact(chunk.substr(size_t(cstart[size_t(b)]), size_t(csize[size_t(b)])),
                     ZFormat::kZlib, out.data() + uint64_t(b) * block_size, size_t(u));
  }
  for (uint64_t b = 0; b < nblocks; ++b) {
    if (!errors[b].ok())
      // Raw data: the block's own offset; base64: the start of the encoded blocks.
      return FileError(
          file.path,
          std::is_same_v<Source, RawSource> ? blocks_offset + size_t(cstart[b]) : blocks_offset,
          absl::StrCat(label, " zlib block ", b, ": ", errors[b].message()));
  }
  return absl::OkStatus();
}

absl::Status ParseAscii(const VtkXmlFile& file, const XmlElement& e, const std::string& label,
                        uint64_t count, RawArray& raw) {
  absl::string_view text = e.text;
  if (count > (text.size() + 1) / 2)
    return FileError(file.path, e.text_offset,
                     absl::StrCat(label, " needs ", count, " ascii values, the element holds only ",
                                  text.size(), " characters"));
  const bool floating = IsFloatingPoint(raw.type);
  raw.type = floating ? ScalarType::kFloat64 : ScalarType::kInt64;
  raw.little_endian = kHostLittleEndian;
  raw.bytes.resize(size_t(count) * 8);
  size_t p = 0;
  for (uint64_t i = 0; i < count; ++i) {
    while (p < text.size() && IsSpace(text[p])) ++p;
    const char* begin = text.data() + p;
    const char* end = text.data() + text.size();
    std::from_chars_result r;
    if (floating) {
      double v = 0;
      r = std::from_chars(begin, end, v);
      std::memcpy(raw.bytes.data() + i * 8, &v, 8);
    } else {
      int64_t v = 0;
      r = std::from_chars(begin, end, v);
      std::memcpy(raw.bytes.data() + i * 8, &v, 8);
    }
    if (r.ec != std::errc() || (r.ptr < end && !IsSpace(*r.ptr)))
      return FileError(
          file.path, e.text_offset + p,
          absl::StrCat(label, ": expected ascii value ", i, " of ", count,
                       r.ptr == begin ? ", found end of data" : ", found a bad number"));
    p = size_t(r.ptr - text.data());
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<VtkXmlFile> OpenVtkXml(absl::string_view path, absl::string_view bytes,
                                      absl::string_view expected_type) {
  VtkXmlFile f;
  f.path = path;
  f.bytes = bytes;
  absl::StatusOr<XmlDocument> doc = ParseXml(bytes, path, "AppendedData");
  if (!doc.ok()) return doc.status();
  f.doc = *std::move(doc);
  const XmlElement& root = f.doc.root;
  if (root.name != "VTKFile")
    return FileError(path, root.offset,
                     absl::StrCat("expected <VTKFile>, found <", root.name, ">"));
  const std::string* type = root.Attribute("type");
  if (!type || *type != expected_type)
    return FileError(path, root.offset,
                     absl::StrCat("expected VTKFile type=\"", expected_type, "\", found \"",
                                  type ? *type : "", "\""));
  if (const std::string* bo = root.Attribute("byte_order")) {
    if (*bo == "LittleEndian")
      f.little_endian = true;
    else if (*bo == "BigEndian")
      f.little_endian = false;
    else
      return FileError(
          path, root.offset,
          absl::StrCat("byte_order must be LittleEndian or BigEndian, got \"", *bo, "\""));
  }
  if (const std::string* ht = root.Attribute("header_type")) {
    if (*ht == "UInt32")
      f.header_bytes = 4;
    else if (*ht == "UInt64")
      f.header_bytes = 8;
    else
      return FileError(path, root.offset,
                       absl::StrCat("header_type must be UInt32 or UInt64, got \"", *ht, "\""));
  }
  if (const std::string* c = root.Attribute("compressor"); c && !c->empty()) {
    if (*c != "vtkZLibDataCompressor")
      return FileError(
          path, root.offset,
          absl::StrCat("compressor \"", *c, "\" is not supported (only vtkZLibDataCompressor)"));
    f.zlib = true;
  }
  if (f.doc.stop_offset != absl::string_view::npos) {
    // The <AppendedData> element is the last child of the last open element.
    const XmlElement* appended = &root;
    while (!appended->children.empty()) appended = &appended->children.back();
    const std::string* enc = appended->Attribute("encoding");
    if (!enc || (*enc != "raw" && *enc != "base64"))
      return FileError(path, appended->offset,
                       "AppendedData encoding must be \"raw\" or \"base64\"");
    f.appended_base64 = *enc == "base64";
    size_t p = f.doc.stop_offset;
    while (p < bytes.size() && IsSpace(bytes[p])) ++p;
    if (p >= bytes.size() || bytes[p] != '_')
      return FileError(path, p, "expected '_' that starts the appended data");
    f.appended_start = p + 1;
  }
  return f;
}

absl::StatusOr<RawArray> DecodeDataArray(const VtkXmlFile& file, const XmlElement& e,
                                         int64_t tuples, uint64_t max_bytes) {
  RawArray raw;
  const std::string label = ArrayLabel(e);
  if (const std::string* name = e.Attribute("Name")) raw.name = *name;
  const std::string* type = e.Attribute("type");
  if (!type) return FileError(file.path, e.offset, absl::StrCat(label, " has no type attribute"));
  std::optional<ScalarType> st = ParseVtkXmlType(*type);
  if (!st)
    return FileError(
        file.path, e.offset,
        absl::StrCat(label, " has unsupported type \"", *type, "\" (expected Int8 ... Float64)"));
  raw.type = *st;
  if (const std::string* nc = e.Attribute("NumberOfComponents")) {
    if (!absl::SimpleAtoi(*nc, &raw.components) || raw.components < 1 ||
        raw.components > kMaxComponents)
      return FileError(file.path, e.offset,
                       absl::StrCat(label, " NumberOfComponents must be 1..", kMaxComponents,
                                    ", got \"", *nc, "\""));
  }
  if (const std::string* nt = e.Attribute("NumberOfTuples")) {
    int64_t declared = 0;
    if (!absl::SimpleAtoi(*nt, &declared) || declared != tuples)
      return FileError(file.path, e.offset,
                       absl::StrCat(label, " NumberOfTuples=\"", *nt, "\", expected ", tuples));
  }
  if (tuples < 0 || tuples > field::kMaxGridPoints * 4)
    return FileError(file.path, e.offset,
                     absl::StrCat(label, ": ", tuples, " tuples is above the limit"));
  raw.tuples = tuples;
  raw.little_endian = file.little_endian;
  const uint64_t count = uint64_t(tuples) * uint64_t(raw.components);
  const uint64_t nbytes = count * uint64_t(ScalarSize(raw.type));
  const std::string* format = e.Attribute("format");
  if (!format)
    return FileError(file.path, e.offset, absl::StrCat(label, " has no format attribute"));
  // ascii values are held as 8-byte numbers.
  const uint64_t decoded_bytes = *format == "ascii" ? count * 8 : nbytes;
  if (decoded_bytes > max_bytes)
    return FileError(file.path, e.offset,
                     absl::StrCat(label, " decodes to ", decoded_bytes,
                                  " bytes, above the limit of ", max_bytes, " left for it"));
  if (*format == "ascii") {
    if (absl::Status s = ParseAscii(file, e, label, count, raw); !s.ok()) return s;
  } else if (*format == "binary") {
    Base64Source src(e.text, file.path, e.text_offset);
    if (absl::Status s = ReadBinary(file, src, label, nbytes, raw.bytes); !s.ok()) return s;
  } else if (*format == "appended") {
    if (file.appended_start == absl::string_view::npos)
      return FileError(file.path, e.offset,
                       absl::StrCat(label, " is appended but the file has no <AppendedData>"));
    const std::string* off = e.Attribute("offset");
    uint64_t offset = 0;
    if (!off || !absl::SimpleAtoi(*off, &offset) ||
        offset > file.bytes.size() - file.appended_start)
      return FileError(file.path, e.offset,
                       absl::StrCat(label, " needs an offset inside the appended data, got \"",
                                    off ? *off : "", "\""));
    const size_t start = file.appended_start + size_t(offset);
    if (file.appended_base64) {
      Base64Source src(file.bytes.substr(start), file.path, start);
      if (absl::Status s = ReadBinary(file, src, label, nbytes, raw.bytes); !s.ok()) return s;
    } else {
      RawSource src(file.bytes, file.path, start);
      if (absl::Status s = ReadBinary(file, src, label, nbytes, raw.bytes); !s.ok()) return s;
    }
  } else {
    return FileError(
        file.path, e.offset,
        absl::StrCat(label, " has format \"", *format, "\", expected ascii, binary or appended"));
  }
  return raw;
}

std::vector<float> ToFloats(const RawArray& raw) {
  const size_t n = raw.bytes.size() / size_t(ScalarSize(raw.type));
  std::vector<float> out(n);
  ConvertToFloat(raw.bytes.data(), n, raw.type, raw.little_endian, out.data());
  return out;
}

std::vector<int64_t> ToInt64s(const RawArray& raw) {
  const size_t n = raw.bytes.size() / size_t(ScalarSize(raw.type));
  std::vector<int64_t> out(n);
  ConvertToInt64(raw.bytes.data(), n, raw.type, raw.little_endian, out.data());
  return out;
}

absl::StatusOr<field::PointArray> ToPointArray(const RawArray& raw, absl::string_view path) {
  absl::StatusOr<field::ArrayKind> kind = field::ArrayKindFromComponents(raw.components);
  if (!kind.ok())
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": array '", raw.name, "': ", kind.status().message()));
  field::PointArray a;
  a.name = raw.name;
  a.kind = *kind;
  a.values = ToFloats(raw);
  return a;
}

}  // namespace clearflow::io
