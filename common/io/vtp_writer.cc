#include "common/io/vtp_writer.h"

#include <vector>

#include "absl/strings/str_cat.h"
#include "common/io/vti_writer.h"

namespace clearflow::io {
namespace {

absl::string_view Bytes(const void* data, size_t n) {
  return absl::string_view(static_cast<const char*>(data), n);
}

}  // namespace

std::string VtpBytes(const mesh::PolyData& poly, const VtpWriteOptions& options) {
  VtkXmlArrayWriter writer(options);
  const int64_t npoints = poly.NumPoints();
  size_t bytes = poly.points.size() * 12 + poly.verts.size() * 16 + poly.line_connectivity.size() * 8 +
                 poly.line_offsets.size() * 8 + poly.triangles.size() * 32;
  for (const auto* list : {&poly.point_data, &poly.cell_data})
    for (const mesh::DataArray& a : *list) bytes += a.values.size() * 4;
  writer.Reserve(bytes);
  const int64_t nlines = poly.NumLines() > 0 ? poly.NumLines() : 0;
  const int64_t ntris = int64_t(poly.triangles.size());
  const int64_t nverts = int64_t(poly.verts.size());
  std::string out =
      absl::StrCat("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" ",
                   writer.FileAttributes(), ">\n  <PolyData>\n");
  absl::StrAppend(&out, "    <Piece NumberOfPoints=\"", npoints,
                  "\" NumberOfVerts=\"", nverts, "\" NumberOfLines=\"", nlines,
                  "\" NumberOfStrips=\"0\" NumberOfPolys=\"", ntris, "\">\n");
  auto arrays = [&](const std::vector<mesh::DataArray>& list, absl::string_view tag) {
    absl::StrAppend(&out, "      <", tag, ">\n");
    for (const mesh::DataArray& a : list)
      out += writer.DataArray(ScalarType::kFloat32, a.name, a.components, a.NumTuples(),
                              Bytes(a.values.data(), a.values.size() * sizeof(float)), "        ");
    absl::StrAppend(&out, "      </", tag, ">\n");
  };
  arrays(poly.point_data, "PointData");
  arrays(poly.cell_data, "CellData");
  std::vector<float> xyz(size_t(npoints) * 3);
  for (int64_t i = 0; i < npoints; ++i)
    for (int k = 0; k < 3; ++k) xyz[size_t(3 * i + k)] = poly.points[size_t(i)][k];
  absl::StrAppend(&out, "      <Points>\n",
                  writer.DataArray(ScalarType::kFloat32, "Points", 3, npoints,
                                   Bytes(xyz.data(), xyz.size() * sizeof(float)), "        "),
                  "      </Points>\n");
  auto cells = [&](absl::string_view tag, const std::vector<int64_t>& connectivity,
                   const std::vector<int64_t>& offsets) {
    absl::StrAppend(
        &out, "      <", tag, ">\n",
        writer.DataArray(ScalarType::kInt64, "connectivity", 1, int64_t(connectivity.size()),
                         Bytes(connectivity.data(), connectivity.size() * 8), "        "),
        writer.DataArray(ScalarType::kInt64, "offsets", 1, int64_t(offsets.size()),
                         Bytes(offsets.data(), offsets.size() * 8), "        "),
        "      </", tag, ">\n");
  };
  if (nverts > 0) {
    std::vector<int64_t> ends(static_cast<size_t>(nverts));
    for (int64_t v = 0; v < nverts; ++v) ends[size_t(v)] = v + 1;
    cells("Verts", poly.verts, ends);
  }
  if (nlines > 0) {
    // VTK stores end offsets; PolyData keeps a leading 0.
    std::vector<int64_t> ends(poly.line_offsets.begin() + 1, poly.line_offsets.end());
    cells("Lines", poly.line_connectivity, ends);
  }
  if (ntris > 0) {
    std::vector<int64_t> conn(static_cast<size_t>(ntris) * 3), ends(static_cast<size_t>(ntris));
    for (int64_t t = 0; t < ntris; ++t) {
      for (int k = 0; k < 3; ++k) conn[size_t(3 * t + k)] = poly.triangles[size_t(t)][size_t(k)];
      ends[size_t(t)] = 3 * (t + 1);
    }
    cells("Polys", conn, ends);
  }
  absl::StrAppend(&out, "    </Piece>\n  </PolyData>\n");
  writer.Finish(out);
  return out;
}

absl::Status WriteVtp(const mesh::PolyData& poly, const std::string& path,
                      const VtpWriteOptions& options) {
  return WriteFileBytes(path, VtpBytes(poly, options));
}

}  // namespace clearflow::io
