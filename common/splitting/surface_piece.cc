#include "common/splitting/surface_piece.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"

namespace clearflow::splitting {

int SurfacePiece::Find(std::string_view name) const {
  for (size_t i = 0; i < arrays.size(); ++i)
    if (arrays[i].name == name)
      return int(i);
  return -1;
}

PieceArray& SurfacePiece::SetArray(std::string_view name, int components) {
  int i = Find(name);
  if (i < 0) {
    arrays.push_back({std::string(name), components, {}});
    i = int(arrays.size()) - 1;
  }
  PieceArray& a = arrays[size_t(i)];
  a.components = components;
  a.values.assign(points.size() * size_t(components), 0.0);
  return a;
}

absl::StatusOr<SurfacePiece> PieceFromPolyData(const mesh::PolyData& surface, std::string_view field) {
  if (surface.triangles.empty())
    return absl::InvalidArgumentError(absl::StrCat(std::string(field), " has no triangles"));
  const int64_t n = surface.NumPoints();
  std::vector<int64_t> remap(size_t(n), -1);
  SurfacePiece piece;
  piece.triangles.reserve(surface.triangles.size());
  std::vector<int64_t> used;
  for (size_t t = 0; t < surface.triangles.size(); ++t) {
    std::array<int64_t, 3> tri = surface.triangles[t];
    for (int64_t& v : tri) {
      if (v < 0 || v >= n)
        return absl::InvalidArgumentError(
            absl::StrCat(std::string(field), ": triangle ", t, " uses point ", v, ", outside [0, ", n, ")"));
      if (remap[size_t(v)] < 0) {
        const math::Vec3f& p = surface.points[size_t(v)];
        if (!(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z())))
          return absl::InvalidArgumentError(
              absl::StrCat(std::string(field), ": point ", v, " (used by triangle ", t, ") is not finite"));
        remap[size_t(v)] = int64_t(used.size());
        used.push_back(v);
      }
      v = remap[size_t(v)];
    }
    piece.triangles.push_back(tri);
  }
  // Points keep their original order (the first use order would shuffle them).
  std::vector<int64_t> order;
  order.reserve(used.size());
  for (int64_t v = 0; v < n; ++v)
    if (remap[size_t(v)] >= 0)
      order.push_back(v);
  std::vector<int64_t> final_index(size_t(n), -1);
  for (size_t i = 0; i < order.size(); ++i)
    final_index[size_t(order[i])] = int64_t(i);
  for (auto& tri : piece.triangles)
    for (int64_t& v : tri)
      v = final_index[size_t(used[size_t(v)])];
  piece.points.reserve(order.size());
  for (int64_t v : order)
    piece.points.push_back(surface.points[size_t(v)].cast<double>());
  for (const mesh::DataArray& a : surface.point_data) {
    if (a.components < 1 || a.NumTuples() != n)
      continue;  // not a per-point array
    PieceArray out{a.name, a.components, {}};
    out.values.reserve(order.size() * size_t(a.components));
    for (int64_t v : order)
      for (int c = 0; c < a.components; ++c)
        out.values.push_back(a.values[size_t(v * a.components + c)]);
    piece.arrays.push_back(std::move(out));
  }
  return piece;
}

mesh::PolyData PieceToPolyData(const SurfacePiece& piece) {
  mesh::PolyData out;
  out.points.reserve(piece.points.size());
  for (const Eigen::Vector3d& p : piece.points)
    out.points.push_back(p.cast<float>());
  out.triangles = piece.triangles;
  for (const PieceArray& a : piece.arrays) {
    mesh::DataArray& d = out.PointArray(a.name, a.components);
    for (size_t i = 0; i < a.values.size(); ++i)
      d.values[i] = float(a.values[i]);
  }
  return out;
}

double TriangleArea(const SurfacePiece& piece, size_t triangle) {
  const auto& t = piece.triangles[triangle];
  const Eigen::Vector3d& a = piece.points[size_t(t[0])];
  return 0.5 * (piece.points[size_t(t[1])] - a).cross(piece.points[size_t(t[2])] - a).norm();
}

double PieceArea(const SurfacePiece& piece) {
  double area = 0;
  for (size_t t = 0; t < piece.triangles.size(); ++t)
    area += TriangleArea(piece, t);
  return area;
}

double AreaMean(const SurfacePiece& piece, const std::vector<double>& values) {
  double sum = 0, area = 0;
  for (size_t t = 0; t < piece.triangles.size(); ++t) {
    const double a = TriangleArea(piece, t);
    const auto& tri = piece.triangles[t];
    sum += a * (values[size_t(tri[0])] + values[size_t(tri[1])] + values[size_t(tri[2])]) / 3.0;
    area += a;
  }
  return area > 0 ? sum / area : 0.0;
}

Eigen::Vector3d AreaCentroid(const SurfacePiece& piece) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double area = 0;
  for (size_t t = 0; t < piece.triangles.size(); ++t) {
    const double a = TriangleArea(piece, t);
    const auto& tri = piece.triangles[t];
    sum += a * (piece.points[size_t(tri[0])] + piece.points[size_t(tri[1])] + piece.points[size_t(tri[2])]) /
           3.0;
    area += a;
  }
  if (area > 0)
    return sum / area;
  Eigen::Vector3d lo, hi;
  PieceBounds(piece, &lo, &hi);
  return piece.points.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0.5 * (lo + hi));
}

void PieceBounds(const SurfacePiece& piece, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  lo->setConstant(std::numeric_limits<double>::infinity());
  hi->setConstant(-std::numeric_limits<double>::infinity());
  for (const Eigen::Vector3d& p : piece.points) {
    *lo = lo->cwiseMin(p);
    *hi = hi->cwiseMax(p);
  }
}

}  // namespace clearflow::splitting
