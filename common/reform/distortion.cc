#include "common/reform/distortion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace clearflow::reform {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

DistortionFigures NaNFigures(int64_t flips) {
  return {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, flips};
}

struct TriangleMap {
  double area_3d = 0, area_uv_signed = 0;
  double s1 = 0, s2 = 0, det = 0;
  bool flat = false;  // degenerate in 3D: no Jacobian
};

// cgal_param.cpp's distortion_json, one triangle: the local frame of the 3D triangle, J = P Q^-1
// and the closed-form singular values of a 2x2 matrix.
TriangleMap MapOf(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                  const Eigen::Vector2d& u0, const Eigen::Vector2d& u1, const Eigen::Vector2d& u2) {
  TriangleMap m;
  const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0;
  const Eigen::Vector3d normal = e1.cross(e2);
  const double l1 = e1.norm();
  m.area_3d = 0.5 * normal.norm();
  Eigen::Matrix2d p;
  p << u1.x() - u0.x(), u2.x() - u0.x(), u1.y() - u0.y(), u2.y() - u0.y();
  m.area_uv_signed = 0.5 * p.determinant();
  if (!(l1 > 0) || !(m.area_3d > 0)) {  // the anchor's J is NaN here
    m.flat = true;
    return m;
  }
  const Eigen::Vector3d xh = e1 / l1;
  const Eigen::Vector3d yh = normal.normalized().cross(xh);
  Eigen::Matrix2d q;
  q << l1, e2.dot(xh), 0.0, e2.dot(yh);
  const Eigen::Matrix2d j = p * q.inverse();
  const double e = 0.5 * (j(0, 0) + j(1, 1)), f = 0.5 * (j(0, 0) - j(1, 1));
  const double g = 0.5 * (j(1, 0) + j(0, 1)), h = 0.5 * (j(1, 0) - j(0, 1));
  const double qn = std::sqrt(e * e + h * h), rn = std::sqrt(f * f + g * g);
  m.s1 = qn + rn;
  m.s2 = std::abs(qn - rn);
  m.det = j.determinant();
  return m;
}

struct Stat {
  double sum = 0, max = -std::numeric_limits<double>::infinity(),
         min = std::numeric_limits<double>::infinity();
  int64_t n = 0;
  void Add(double v) {
    sum += v;
    ++n;
    max = std::max(max, v);
    min = std::min(min, v);
  }
  double Mean() const { return n > 0 ? sum / double(n) : kNaN; }
  double Max() const { return n > 0 ? max : kNaN; }
  double Min() const { return n > 0 ? min : kNaN; }
};

}  // namespace

DistortionFigures MeasureDistortion(const mesh::PolyData& surface,
                                    std::span<const Eigen::Vector2d> uv) {
  const int64_t n = surface.NumPoints();
  if (int64_t(uv.size()) != n) return NaNFigures(-1);
  std::vector<TriangleMap> maps;
  maps.reserve(surface.triangles.size());
  double area_3d = 0, area_uv = 0, area_uv_signed = 0;
  for (const auto& tri : surface.triangles) {
    for (int64_t v : tri)
      if (v < 0 || v >= n) return NaNFigures(-1);
    const auto point = [&](int k) { return surface.points[size_t(tri[size_t(k)])].cast<double>(); };
    const auto at = [&](int k) { return uv[size_t(tri[size_t(k)])]; };
    maps.push_back(MapOf(point(0), point(1), point(2), at(0), at(1), at(2)));
    area_3d += maps.back().area_3d;
    area_uv += std::abs(maps.back().area_uv_signed);
    area_uv_signed += maps.back().area_uv_signed;
  }
  if (!(area_uv > 0)) return NaNFigures(0);       // every uv triangle collapsed: nothing to measure
  const double c = std::sqrt(area_3d / area_uv);  // the global scale normalisation
  const double orient = area_uv_signed >= 0 ? 1.0 : -1.0;
  Stat area, area_sym, conformal;
  int64_t flips = 0;
  for (const TriangleMap& m : maps) {
    if (m.flat) continue;
    if (m.det * orient < 0) ++flips;
    const double s1 = c * m.s1, s2 = c * m.s2;
    if (!(s2 > 0) || !std::isfinite(s1)) continue;
    const double a = s1 * s2;
    area.Add(a);
    area_sym.Add(std::max(a, 1.0 / a));
    conformal.Add(s1 / s2);
  }
  return {area.Mean(),    area.Min(),       area.Max(),      area_sym.Mean(),
          area_sym.Max(), conformal.Mean(), conformal.Max(), flips};
}

AlignmentError RigidAlignmentError(std::span<const Eigen::Vector2d> uv,
                                   std::span<const Eigen::Vector2d> reference,
                                   bool allow_reflection) {
  if (uv.size() != reference.size()) return {kNaN, kNaN};
  if (uv.empty()) return {};
  Eigen::Vector2d cu = Eigen::Vector2d::Zero(), cr = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < uv.size(); ++i) {
    cu += uv[i];
    cr += reference[i];
  }
  cu /= double(uv.size());
  cr /= double(uv.size());
  // sum_i b_i . M a_i over rotations M(t) = [c -s; s c] is cos t * dot + sin t * cross, and
  // over reflections [c s; s -c] it is cos t * rdot + sin t * rcross: each is largest at the
  // angle of its two sums, where it equals their hypotenuse.
  double dot = 0, cross = 0, rdot = 0, rcross = 0;
  for (size_t i = 0; i < uv.size(); ++i) {
    const Eigen::Vector2d a = uv[i] - cu, b = reference[i] - cr;
    dot += a.x() * b.x() + a.y() * b.y();
    cross += a.x() * b.y() - a.y() * b.x();
    rdot += a.x() * b.x() - a.y() * b.y();
    rcross += a.y() * b.x() + a.x() * b.y();
  }
  Eigen::Matrix2d m = Eigen::Matrix2d::Identity();
  const double rotation = std::hypot(dot, cross), reflection = std::hypot(rdot, rcross);
  if (allow_reflection && reflection > rotation) {
    m << rdot / reflection, rcross / reflection, rcross / reflection, -rdot / reflection;
  } else if (rotation > 0) {
    m << dot / rotation, -cross / rotation, cross / rotation, dot / rotation;
  }
  AlignmentError out;
  double sum = 0;
  for (size_t i = 0; i < uv.size(); ++i) {
    const double d = (m * (uv[i] - cu) - (reference[i] - cr)).norm();
    sum += d * d;
    out.max = std::max(out.max, d);
  }
  out.rms = std::sqrt(sum / double(uv.size()));
  return out;
}

}  // namespace clearflow::reform
