#include "common/io/vtp_reader.h"

#include <algorithm>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/io/byte_cursor.h"
#include "common/io/vtk_xml_data_array.h"

namespace clearflow::io {
namespace {

absl::StatusOr<int64_t> CountAttribute(const VtkXmlFile& f, const XmlElement& piece,
                                       absl::string_view name) {
  const std::string* v = piece.Attribute(name);
  int64_t n = 0;
  if (!v) return int64_t{0};
  if (!absl::SimpleAtoi(*v, &n) || n < 0 || uint64_t(n) > f.bytes.size() * 1032 + 64)
    return FileError(
        f.path, piece.offset,
        absl::StrCat("<Piece> ", name, "=\"", *v, "\" must be a count the file can hold"));
  return n;
}

// Decodes the file's arrays within kMaxVtpDecodedBytes, all arrays together.
class BudgetedDecoder {
 public:
  explicit BudgetedDecoder(const VtkXmlFile& file) : file_(file) {}
  const VtkXmlFile& file() const { return file_; }
  absl::StatusOr<RawArray> Decode(const XmlElement& element, int64_t tuples) {
    absl::StatusOr<RawArray> raw = DecodeDataArray(file_, element, tuples, left_);
    if (raw.ok()) left_ -= std::min<uint64_t>(left_, raw->bytes.size());
    return raw;
  }

 private:
  const VtkXmlFile& file_;
  uint64_t left_ = kMaxVtpDecodedBytes;
};

const XmlElement* NamedArray(const XmlElement& parent, absl::string_view name) {
  for (const XmlElement* e : parent.ChildrenNamed("DataArray")) {
    const std::string* n = e->Attribute("Name");
    if (n && *n == name) return e;
  }
  return nullptr;
}

// Reads the connectivity and end offsets of `cells` cells; returns leading-0 offsets.
absl::Status ReadCells(BudgetedDecoder& decoder, const XmlElement& element, int64_t cells,
                       int64_t npoints, std::vector<int64_t>& offsets,
                       std::vector<int64_t>& connectivity) {
  const VtkXmlFile& f = decoder.file();
  const XmlElement* off = NamedArray(element, "offsets");
  const XmlElement* conn = NamedArray(element, "connectivity");
  if (!off || !conn)
    return FileError(
        f.path, element.offset,
        absl::StrCat("<", element.name, "> needs DataArrays 'connectivity' and 'offsets'"));
  absl::StatusOr<RawArray> raw_off = decoder.Decode(*off, cells);
  if (!raw_off.ok()) return raw_off.status();
  // One value a cell: several components would give more ends than cells.
  if (raw_off->components != 1)
    return FileError(f.path, off->offset,
                     absl::StrCat("<", element.name, "> offsets must have 1 component, got ",
                                  raw_off->components));
  std::vector<int64_t> ends = ToInt64s(*raw_off);
  offsets.assign(1, 0);
  for (size_t i = 0; i < ends.size(); ++i) {
    if (ends[i] < offsets.back())
      return FileError(f.path, off->offset, absl::StrCat("offsets decrease at cell ", i));
    offsets.push_back(ends[i]);
  }
  absl::StatusOr<RawArray> raw_conn = decoder.Decode(*conn, offsets.back());
  if (!raw_conn.ok()) return raw_conn.status();
  if (raw_conn->components != 1)
    return FileError(f.path, conn->offset,
                     absl::StrCat("<", element.name, "> connectivity must have 1 component, got ",
                                  raw_conn->components));
  connectivity = ToInt64s(*raw_conn);
  for (size_t i = 0; i < connectivity.size(); ++i)
    if (connectivity[i] < 0 || connectivity[i] >= npoints)
      return FileError(f.path, conn->offset,
                       absl::StrCat("connectivity[", i, "] = ", connectivity[i],
                                    " is not a point index in [0, ", npoints, ")"));
  return absl::OkStatus();
}

absl::Status ReadArrays(BudgetedDecoder& decoder, const XmlElement* parent, int64_t tuples,
                        std::vector<mesh::DataArray>& out) {
  if (!parent) return absl::OkStatus();
  for (const XmlElement* e : parent->ChildrenNamed("DataArray")) {
    absl::StatusOr<RawArray> raw = decoder.Decode(*e, tuples);
    if (!raw.ok()) return raw.status();
    out.push_back({raw->name, raw->components, ToFloats(*raw)});
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<mesh::PolyData> ParseVtp(absl::string_view bytes, absl::string_view path) {
  absl::StatusOr<VtkXmlFile> opened = OpenVtkXml(path, bytes, "PolyData");
  if (!opened.ok()) return opened.status();
  const VtkXmlFile& f = *opened;
  BudgetedDecoder decoder(f);
  const XmlElement* pd = f.doc.root.Child("PolyData");
  if (!pd) return FileError(path, f.doc.root.offset, "VTKFile has no <PolyData>");
  const std::vector<const XmlElement*> pieces = pd->ChildrenNamed("Piece");
  if (pieces.size() != 1)
    return FileError(path, pd->offset,
                     absl::StrCat("expected exactly one <Piece>, found ", pieces.size()));
  const XmlElement& piece = *pieces[0];
  int64_t counts[5];
  const char* names[5] = {"NumberOfPoints", "NumberOfVerts", "NumberOfLines", "NumberOfStrips",
                          "NumberOfPolys"};
  for (int i = 0; i < 5; ++i) {
    absl::StatusOr<int64_t> n = CountAttribute(f, piece, names[i]);
    if (!n.ok()) return n.status();
    counts[i] = *n;
  }
  if (counts[3] != 0)
    return FileError(path, piece.offset, "triangle-strip cells are not supported");
  mesh::PolyData poly;
  const int64_t npoints = counts[0];
  if (npoints > 0) {
    const XmlElement* pts = piece.Child("Points");
    const XmlElement* arr = pts ? pts->Child("DataArray") : nullptr;
    if (!arr) return FileError(path, piece.offset, "<Piece> has points but no <Points><DataArray>");
    absl::StatusOr<RawArray> raw = decoder.Decode(*arr, npoints);
    if (!raw.ok()) return raw.status();
    if (raw->components != 3) return FileError(path, arr->offset, "Points must have 3 components");
    const std::vector<float> xyz = ToFloats(*raw);
    poly.points.resize(size_t(npoints));
    for (int64_t i = 0; i < npoints; ++i)
      poly.points[size_t(i)] =
          math::Vec3f(xyz[size_t(3 * i)], xyz[size_t(3 * i + 1)], xyz[size_t(3 * i + 2)]);
  }
  if (counts[1] > 0) {
    const XmlElement* verts = piece.Child("Verts");
    if (!verts) return FileError(path, piece.offset, "<Piece> declares verts but has no <Verts>");
    std::vector<int64_t> offsets;
    if (absl::Status s = ReadCells(decoder, *verts, counts[1], npoints, offsets, poly.verts); !s.ok())
      return s;
    for (int64_t v = 0; v < counts[1]; ++v) {
      if (offsets[size_t(v + 1)] - offsets[size_t(v)] != 1)
        return FileError(path, verts->offset,
                         absl::StrCat("vert ", v, " has ", offsets[size_t(v + 1)] - offsets[size_t(v)],
                                      " points; only single-point vertex cells are supported"));
    }
  }
  if (counts[2] > 0) {
    const XmlElement* lines = piece.Child("Lines");
    if (!lines) return FileError(path, piece.offset, "<Piece> declares lines but has no <Lines>");
    if (absl::Status s =
            ReadCells(decoder, *lines, counts[2], npoints, poly.line_offsets, poly.line_connectivity);
        !s.ok())
      return s;
  }
  if (counts[4] > 0) {
    const XmlElement* polys = piece.Child("Polys");
    if (!polys) return FileError(path, piece.offset, "<Piece> declares polys but has no <Polys>");
    std::vector<int64_t> offsets, conn;
    if (absl::Status s = ReadCells(decoder, *polys, counts[4], npoints, offsets, conn); !s.ok()) return s;
    for (int64_t t = 0; t < counts[4]; ++t) {
      if (offsets[size_t(t + 1)] - offsets[size_t(t)] != 3)
        return FileError(path, polys->offset, absl::StrCat("poly ", t, " is not a triangle"));
      const size_t b = size_t(offsets[size_t(t)]);
      poly.triangles.push_back({conn[b], conn[b + 1], conn[b + 2]});
    }
  }
  if (absl::Status s = ReadArrays(decoder, piece.Child("PointData"), npoints, poly.point_data); !s.ok())
    return s;
  if (absl::Status s =
          ReadArrays(decoder, piece.Child("CellData"), counts[1] + counts[2] + counts[4], poly.cell_data);
      !s.ok())
    return s;
  return poly;
}

absl::StatusOr<mesh::PolyData> ReadVtp(const std::string& path) {
  absl::StatusOr<std::string> bytes = ReadFileBytes(path);
  if (!bytes.ok()) return bytes.status();
  return ParseVtp(*bytes, path);
}

}  // namespace clearflow::io
