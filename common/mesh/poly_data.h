// Geometry as it leaves the server: points, polylines and triangles with per-point arrays, in
// the shape of VTK's vtkPolyData so the .vtp writer is a direct transcription.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/math/vec3.h"

namespace clearflow::mesh {

// A per-point (or per-cell) array with any number of components, float32 like VTK's default.
struct DataArray {
  std::string name;
  int components = 1;
  std::vector<float> values;  // components * tuples
  int64_t NumTuples() const { return components ? int64_t(values.size()) / components : 0; }
};

struct PolyData {
  std::vector<math::Vec3f> points;
  // Vertex cells, one point each (a glyph set: one vertex per glyph, which ParaView's Glyph
  // filter and point rendering need to show anything).
  std::vector<int64_t> verts;
  // Polylines, VTK style: line l uses connectivity[offsets[l] .. offsets[l + 1]).
  std::vector<int64_t> line_offsets{0};
  std::vector<int64_t> line_connectivity;
  std::vector<std::array<int64_t, 3>> triangles;
  std::vector<DataArray> point_data;  // one tuple per point
  std::vector<DataArray> cell_data;   // one tuple per cell: verts, then lines, then triangles

  int64_t NumLines() const { return int64_t(line_offsets.size()) - 1; }
  int64_t NumPoints() const { return int64_t(points.size()); }
  // Appends a polyline through existing point indices.
  void AddLine(std::span<const int64_t> point_ids) {
    line_connectivity.insert(line_connectivity.end(), point_ids.begin(), point_ids.end());
    line_offsets.push_back(int64_t(line_connectivity.size()));
  }
  // Adds (or returns the existing) point array; values are resized to one tuple per point.
  DataArray& PointArray(std::string_view name, int components) {
    for (DataArray& a : point_data)
      if (a.name == name) return a;
    point_data.push_back({std::string(name), components, {}});
    point_data.back().values.resize(points.size() * size_t(components));
    return point_data.back();
  }
  const DataArray* FindPointArray(std::string_view name) const {
    for (const DataArray& a : point_data)
      if (a.name == name) return &a;
    return nullptr;
  }
};

}  // namespace clearflow::mesh
