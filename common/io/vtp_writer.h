// Writer for VTK XML PolyData (.vtp): the geometry the server produces (polylines, triangles
// and their arrays) as ParaView and VTK read it.
#pragma once

#include <string>

#include "absl/status/status.h"
#include "common/io/vtk_xml_array_writer.h"
#include "common/mesh/poly_data.h"

namespace clearflow::io {

using VtpWriteOptions = VtkXmlWriteOptions;

// Points as Float32 x3, Verts, Lines and Polys as Int64 connectivity + offsets (VTK's end
// offsets), point and cell data arrays as Float32 with their component counts. Cells are
// numbered verts, then lines, then triangles, as vtkPolyData numbers them (verts, lines,
// polys, strips).
std::string VtpBytes(const mesh::PolyData& poly, const VtpWriteOptions& options = {});
absl::Status WriteVtp(const mesh::PolyData& poly, const std::string& path,
                      const VtpWriteOptions& options = {});

}  // namespace clearflow::io
