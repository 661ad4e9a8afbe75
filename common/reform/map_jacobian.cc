#include "common/reform/map_jacobian.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace clearflow::reform {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A triangle whose area is below this fraction of its squared longest edge has no usable plane (3D)
// or no invertible layout (uv).
constexpr double kDegenerateArea = 1e-12;

Eigen::Vector3d Point(const mesh::PolyData& s, int64_t i) {
  return s.points[size_t(i)].cast<double>();
}

bool IndexOk(int64_t i, size_t n) { return i >= 0 && size_t(i) < n; }

// The smallest rotation taking unit vector `from` to unit vector `to` (Rodrigues with the
// unnormalised axis k = from x to, |k| = sin, so R = I + [k]x + [k]x^2 / (1 + cos)). The callers
// make from . to >= 0, far from the antipodal case where the axis is undefined.
Eigen::Matrix3d MinimalRotation(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d k = from.cross(to);
  const double c = from.dot(to);
  Eigen::Matrix3d kx;
  kx << 0, -k.z(), k.y(), k.z(), 0, -k.x(), -k.y(), k.x(), 0;
  return Eigen::Matrix3d::Identity() + kx + kx * kx / (1.0 + c);
}

}  // namespace

TriangleMaps ComputeTriangleMaps(const mesh::PolyData& surface,
                                 std::span<const Eigen::Vector2d> uv) {
  const size_t nt = surface.triangles.size();
  const size_t np = std::min(surface.points.size(), uv.size());
  TriangleMaps out;
  out.forward.assign(nt, Forward::Constant(kNaN));
  out.inverse.assign(nt, Inverse::Constant(kNaN));
  out.valid.assign(nt, 0);
  for (size_t t = 0; t < nt; ++t) {
    const auto& tri = surface.triangles[t];
    if (!IndexOk(tri[0], np) || !IndexOk(tri[1], np) || !IndexOk(tri[2], np)) continue;
    const Eigen::Vector3d x0 = Point(surface, tri[0]);
    Inverse e;
    e.col(0) = Point(surface, tri[1]) - x0;
    e.col(1) = Point(surface, tri[2]) - x0;
    const Eigen::Vector2d& u0 = uv[size_t(tri[0])];
    Eigen::Matrix2d u;
    u.col(0) = uv[size_t(tri[1])] - u0;
    u.col(1) = uv[size_t(tri[2])] - u0;
    if (!e.allFinite() || !u.allFinite()) continue;
    const double edge3 = std::max(
        {e.col(0).squaredNorm(), e.col(1).squaredNorm(), (e.col(1) - e.col(0)).squaredNorm()});
    const double edge2 = std::max(
        {u.col(0).squaredNorm(), u.col(1).squaredNorm(), (u.col(1) - u.col(0)).squaredNorm()});
    const double area3 = 0.5 * e.col(0).cross(e.col(1)).norm();
    const double area2 = 0.5 * std::abs(u.determinant());
    if (!(area3 > kDegenerateArea * edge3) || !(area2 > kDegenerateArea * edge2)) continue;
    const Eigen::Matrix2d gram = e.transpose() * e;  // invertible: the edges span a plane
    out.inverse[t] = e * u.inverse();
    out.forward[t] = u * gram.inverse() * e.transpose();
    out.valid[t] = 1;
  }
  return out;
}

std::vector<Eigen::Vector3d> VertexNormals(const mesh::PolyData& surface) {
  const size_t np = surface.points.size();
  std::vector<Eigen::Vector3d> sum(np, Eigen::Vector3d::Zero());
  for (const auto& tri : surface.triangles) {
    if (!IndexOk(tri[0], np) || !IndexOk(tri[1], np) || !IndexOk(tri[2], np)) continue;
    const Eigen::Vector3d x0 = Point(surface, tri[0]);
    // Twice the area vector; the factor cancels in the normalisation.
    const Eigen::Vector3d a = (Point(surface, tri[1]) - x0).cross(Point(surface, tri[2]) - x0);
    if (!a.allFinite()) continue;
    for (int64_t i : tri) sum[size_t(i)] += a;
  }
  for (Eigen::Vector3d& n : sum) {
    const double len = n.norm();
    n = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Constant(kNaN);
  }
  return sum;
}

PointMaps ComputePointMaps(const mesh::PolyData& surface, std::span<const Eigen::Vector2d> uv,
                           const TriangleMaps& triangle_maps) {
  const size_t np = surface.points.size();
  PointMaps out;
  out.normals = VertexNormals(surface);
  std::vector<Inverse> sum(np, Inverse::Zero());
  std::vector<double> weight(np, 0.0);
  const size_t nt = std::min(surface.triangles.size(), triangle_maps.valid.size());
  for (size_t t = 0; t < nt; ++t) {
    if (!triangle_maps.valid[t]) continue;
    const auto& tri = surface.triangles[t];
    if (!IndexOk(tri[0], np) || !IndexOk(tri[1], np) || !IndexOk(tri[2], np)) continue;
    const Eigen::Vector3d x0 = Point(surface, tri[0]);
    const Eigen::Vector3d a = (Point(surface, tri[1]) - x0).cross(Point(surface, tri[2]) - x0);
    const double area = 0.5 * a.norm();
    const Eigen::Vector3d nt_unit = a / a.norm();
    for (int64_t i : tri) {
      const Eigen::Vector3d& n = out.normals[size_t(i)];
      if (!n.allFinite()) continue;
      // A plane has no side: turn the triangle normal towards the vertex normal so the rotation
      // stays below 90 degrees.
      const Eigen::Vector3d from = nt_unit.dot(n) >= 0 ? nt_unit : Eigen::Vector3d(-nt_unit);
      sum[size_t(i)] += area * (MinimalRotation(from, n) * triangle_maps.inverse[t]);
      weight[size_t(i)] += area;
    }
  }
  out.forward.assign(np, Forward::Constant(kNaN));
  out.inverse.assign(np, Inverse::Constant(kNaN));
  out.valid.assign(np, 0);
  for (size_t i = 0; i < np; ++i) {
    if (!(weight[i] > 0) || i >= uv.size()) continue;
    const Inverse j = sum[i] / weight[i];
    const Eigen::Matrix2d gram = j.transpose() * j;
    // Opposite triangles (a fold in the layout) can cancel; such a vertex has no map.
    if (!(gram.determinant() > kDegenerateArea * gram.trace() * gram.trace())) continue;
    out.inverse[i] = j;
    out.forward[i] = gram.inverse() * j.transpose();
    out.valid[i] = 1;
  }
  return out;
}

PointMaps ComputePointMaps(const mesh::PolyData& surface, std::span<const Eigen::Vector2d> uv) {
  return ComputePointMaps(surface, uv, ComputeTriangleMaps(surface, uv));
}

}  // namespace clearflow::reform
