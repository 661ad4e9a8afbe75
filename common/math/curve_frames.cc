#include "common/math/curve_frames.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace clearflow::math {

std::vector<Vec3f> PolylineTangents(std::span<const Vec3f> line) {
  const size_t n = line.size();
  std::vector<Vec3f> t(n, Vec3f::UnitZ());
  if (n < 2) return t;
  for (size_t i = 0; i < n; ++i) {
    const Vec3f d = line[std::min(i + 1, n - 1)] - line[i == 0 ? 0 : i - 1];
    if (d.squaredNorm() > 0) t[i] = d.normalized();
  }
  return t;
}

namespace {

// TransportedNormals along the given unit tangents.
std::vector<Vec3f> TransportAlong(const std::vector<Vec3f>& tangents, const Vec3f& first) {
  std::vector<Vec3f> normals(tangents.size());
  if (tangents.empty()) return normals;
  Vec3f t = tangents[0];
  const Vec3f off = first - first.dot(t) * t;
  Vec3f normal = off.squaredNorm() > 1e-12f * std::max(first.squaredNorm(), 1e-30f) ? Vec3f(off.normalized())
                                                                                       : t.unitOrthogonal();
  for (size_t i = 0; i < tangents.size(); ++i) {
    const Vec3f& t_new = tangents[i];
    normal = Eigen::Quaternionf::FromTwoVectors(t, t_new) * normal;
    normal = (normal - normal.dot(t_new) * t_new).normalized();  // against rounding drift
    t = t_new;
    normals[i] = normal;
  }
  return normals;
}

}  // namespace

std::vector<Vec3f> TransportedNormals(std::span<const Vec3f> line, const Vec3f& first) {
  return TransportAlong(PolylineTangents(line), first);
}

std::vector<Vec3f> StreamRibbonNormals(std::span<const Vec3f> line, std::span<const Vec3f> velocity,
                                       std::span<const Vec3f> vorticity) {
  const std::vector<Vec3f> tangents = PolylineTangents(line);
  std::vector<Vec3f> normals = TransportAlong(tangents, Vec3f::Zero());
  const size_t n = line.size();
  if (velocity.size() != n || vorticity.size() != n || n < 2) return normals;
  float top_speed = 0;
  for (const Vec3f& u : velocity) {
    if (u.allFinite()) top_speed = std::max(top_speed, u.norm());
  }
  // Turning rate per unit arc length at each vertex.
  auto rate = [&](size_t i) {
    const float speed = velocity[i].norm();
    const float r = speed > 1e-12f * top_speed && speed > 0 ? 0.5f * vorticity[i].dot(tangents[i]) / speed : 0.0f;
    return std::isfinite(r) ? r : 0.0f;  // a NaN sample (masked cell) adds no turn
  };
  double theta = 0;  // double: thousands of steps add up
  float previous = rate(0);
  for (size_t i = 1; i < n; ++i) {
    const float current = rate(i);
    theta += 0.5 * double(previous + current) * double((line[i] - line[i - 1]).norm());
    previous = current;
    const float c = float(std::cos(theta)), s = float(std::sin(theta));
    const Vec3f& t = tangents[i];
    const Vec3f nv = normals[i];
    normals[i] = (c * nv + s * t.cross(nv)).normalized();
  }
  return normals;
}

}  // namespace clearflow::math
