// The derivatives of a planar reformation (thesis eqs. 3.4, 3.5): for a surface and its flat
// layout uv (one 2D point per surface point), the linear map between each 3D triangle and its
// flat image, and per-vertex maps that the transformation rules and the metric tensor use.
//
// Per triangle with edges E = [x1 - x0, x2 - x0] (3x2) and U = [u1 - u0, u2 - u0] (2x2) the
// piecewise-linear map is x = x0 + E a, xbar = u0 + U a, so
//   inverse  = dx / dxbar = E U^-1               (3x2),
//   forward  = dxbar / dx = U (E^T E)^-1 E^T      (2x3),
// the forward map being the inverse's pseudo-inverse: it first projects a 3D vector onto the
// triangle's plane (its null space is the triangle normal) and forward * inverse = I (2x2).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "common/mesh/poly_data.h"

namespace clearflow::reform {

using Forward = Eigen::Matrix<double, 2, 3>;  // d xbar / d x on the tangent plane
using Inverse = Eigen::Matrix<double, 3, 2>;  // d x / d xbar

struct TriangleMaps {
  std::vector<Forward> forward;  // one per surface.triangles entry
  std::vector<Inverse> inverse;
  // 0 where the triangle is degenerate (area below 1e-12 of its squared longest edge, in 3D
  // or in uv, or a non-finite corner) or names a point without a uv; its maps are NaN.
  std::vector<uint8_t> valid;
};

// `uv` holds one layout point per surface point; triangles that index past it are invalid.
TriangleMaps ComputeTriangleMaps(const mesh::PolyData& surface,
                                 std::span<const Eigen::Vector2d> uv);

// Per-point maps. A vertex's incident triangles lie in different planes on a curved surface,
// and averaging their 3x2 inverses as they are would shorten tangent vectors (by cos(a / 2)
// for two facets at an angle a), breaking even an exact isometry. So each valid incident
// triangle's inverse is first carried onto the vertex tangent plane by the smallest rotation
// that takes the triangle's plane to it (normal to `normals[i]`), and these are averaged with
// the triangles' 3D areas as weights. The forward map is the pseudo-inverse of that average,
// (J^T J)^-1 J^T: its null space is the vertex normal and forward * inverse = I, so a vector
// in the tangent plane goes to uv and back unchanged. A point with no valid incident triangle
// (or a zero vertex normal, or incident layouts that cancel) gets NaN maps and valid = 0.
struct PointMaps {
  std::vector<Forward> forward;  // one per surface point
  std::vector<Inverse> inverse;
  std::vector<uint8_t> valid;
  std::vector<Eigen::Vector3d> normals;  // unit vertex normals (VertexNormals)
};

PointMaps ComputePointMaps(const mesh::PolyData& surface, std::span<const Eigen::Vector2d> uv,
                           const TriangleMaps& triangle_maps);
PointMaps ComputePointMaps(const mesh::PolyData& surface, std::span<const Eigen::Vector2d> uv);

// Unit vertex normals: the sum of the incident triangles' area vectors (cross products, so the
// triangles' winding decides the side: consistent winding is assumed), normalised. Degenerate
// triangles add (almost) nothing; a point with no incident area gets NaN.
std::vector<Eigen::Vector3d> VertexNormals(const mesh::PolyData& surface);

}  // namespace clearflow::reform
