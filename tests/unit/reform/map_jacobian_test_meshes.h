// Surfaces with known layouts for the reform tests: a planar grid, and a patch of a polygonal
// cylinder with its exact unrolling. All coordinates are small integers, exact in float, so the
// stored mesh is the analytic one and "isometric" holds to rounding of doubles.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <Eigen/Core>

#include "common/mesh/poly_data.h"

namespace clearflow::reform::testing {

// A rotation of the plane by `degrees` counter-clockwise.
inline Eigen::Matrix2d Rotation(double degrees) {
  const double a = degrees * std::numbers::pi / 180;
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r;
}


// Quads (i, j)-(i + 1, j + 1) split along that diagonal, counter-clockwise seen from +z (for
// the grid) or from outside (for the cylinder).
inline void AddGridTriangles(int nx, int ny, mesh::PolyData& m) {
  auto id = [nx](int i, int j) { return int64_t(j) * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
}

// Points (i h, j h, 0) for i in [0, nx], j in [0, ny]; point index j (nx + 1) + i.
inline mesh::PolyData PlaneGrid(int nx, int ny, float h = 1.f) {
  mesh::PolyData m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.points.emplace_back(float(i) * h, float(j) * h, 0.f);
  AddGridTriangles(nx, ny, m);
  return m;
}

inline std::vector<Eigen::Vector2d> PlaneUv(const mesh::PolyData& m, const Eigen::Matrix2d& a) {
  std::vector<Eigen::Vector2d> uv;
  for (const auto& p : m.points) uv.push_back(a * p.head<2>().cast<double>());
  return uv;
}

// Five facets of the polygon through the integer points of the circle of radius 25, from
// (20, -15) to (20, 15), symmetric about the x axis, so the middle column (25, 0, z) has the
// normal (1, 0, 0) and the tangent (0, 1, 0). Heights z = 0, 5, 10, 15.
struct CylinderPatch {
  mesh::PolyData surface;
  std::vector<Eigen::Vector2d> uv;  // the exact unrolling: u = arc length along the polygon, v = z
  static constexpr int kColumns = 6, kRows = 4, kMiddleColumn = 2;
  static int64_t Index(int column, int row) { return int64_t(row) * kColumns + column; }
};

inline CylinderPatch MakeCylinderPatch() {
  const double xy[CylinderPatch::kColumns][2] = {{20, -15}, {24, -7}, {25, 0},
                                                 {24, 7},   {20, 15}, {15, 20}};
  CylinderPatch c;
  std::vector<double> u(CylinderPatch::kColumns, 0.0);
  for (int i = 1; i < CylinderPatch::kColumns; ++i)
    u[i] = u[i - 1] + std::hypot(xy[i][0] - xy[i - 1][0], xy[i][1] - xy[i - 1][1]);
  for (int j = 0; j < CylinderPatch::kRows; ++j)
    for (int i = 0; i < CylinderPatch::kColumns; ++i) {
      c.surface.points.emplace_back(float(xy[i][0]), float(xy[i][1]), float(5 * j));
      c.uv.emplace_back(u[i], 5.0 * j);
    }
  AddGridTriangles(CylinderPatch::kColumns - 1, CylinderPatch::kRows - 1, c.surface);
  return c;
}

inline void SetVectors(mesh::PolyData& m, const char* name, const std::vector<Eigen::Vector3d>& v) {
  mesh::DataArray a{name, 3, {}};
  for (const Eigen::Vector3d& x : v)
    for (int c = 0; c < 3; ++c) a.values.push_back(float(x[c]));
  m.point_data.push_back(std::move(a));
}

inline Eigen::Vector3d Tuple3(const mesh::DataArray& a, int64_t i) {
  return Eigen::Vector3d(a.values[3 * i], a.values[3 * i + 1], a.values[3 * i + 2]);
}

}  // namespace clearflow::reform::testing
