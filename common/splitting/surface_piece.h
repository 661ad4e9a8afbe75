// A piece of a parameterized surface while it is being split (Paper C): triangles, points and
// per-point arrays in double precision. The splitting cuts triangles exactly along iso-lines; with
// float points (mesh::PolyData) every inserted crossing would be rounded off its edge and the
// pieces' areas would stop adding up to the parent's (by ~1e-8 relative per level), so the tree is
// built in double and converted to PolyData only for the session and the files.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "common/mesh/poly_data.h"

namespace clearflow::splitting {

struct PieceArray {
  std::string name;
  int components = 1;
  std::vector<double> values;  // components per point
};

struct SurfacePiece {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int64_t, 3>> triangles;
  std::vector<PieceArray> arrays;

  int64_t NumPoints() const { return int64_t(points.size()); }
  // The array's index, or -1.
  int Find(std::string_view name) const;
  // Adds (or resets) a point array of `components` zeros; returns it.
  PieceArray& SetArray(std::string_view name, int components);
};

// The triangles of `surface` and the points they use (compacted, in their original order), with
// every point array. InvalidArgument naming `field` when there are no triangles, an index is out of
// range, or a used point is not finite.
absl::StatusOr<SurfacePiece> PieceFromPolyData(const mesh::PolyData& surface, std::string_view field);
// Float points and arrays, triangles, and the arrays as point data (a VTK-ready surface).
mesh::PolyData PieceToPolyData(const SurfacePiece& piece);

double TriangleArea(const SurfacePiece& piece, size_t triangle);
double PieceArea(const SurfacePiece& piece);
// The area-weighted mean of a scalar point array over the piece (linear over each triangle: a
// triangle weighs its area times the mean of its corners); 0 for a piece without area.
double AreaMean(const SurfacePiece& piece, const std::vector<double>& values);
// The area-weighted centroid of the triangles.
Eigen::Vector3d AreaCentroid(const SurfacePiece& piece);
// The box of the points used by the triangles (lo > hi for an empty piece).
void PieceBounds(const SurfacePiece& piece, Eigen::Vector3d* lo, Eigen::Vector3d* hi);

}  // namespace clearflow::splitting
