// Parameterized test surfaces for the splitting tests: sheets extruded along z from a path in the
// xy plane, q along the axis (0 at the bottom, 1 at the top) and time along the path (its arc
// length), as a stream surface of a swirling flow would have them.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "common/mesh/poly_data.h"

namespace clearflow::splitting::testing {

// path(s), s in [0, 1], sampled at `ns` points; `nz` points along the height.
inline mesh::PolyData ExtrudedSheet(const std::function<Eigen::Vector2d(double)>& path, int ns, int nz,
                                    double height) {
  mesh::PolyData m;
  std::vector<double> arc(size_t(ns), 0.0);
  for (int i = 1; i < ns; ++i)
    arc[size_t(i)] =
        arc[size_t(i - 1)] + (path(double(i) / (ns - 1)) - path(double(i - 1) / (ns - 1))).norm();
  m.points.reserve(size_t(ns * nz));
  for (int i = 0; i < ns; ++i) {
    const Eigen::Vector2d p = path(double(i) / (ns - 1));
    for (int j = 0; j < nz; ++j)
      m.points.push_back(math::Vec3f(float(p.x()), float(p.y()), float(height * j / (nz - 1))));
  }
  // Both arrays first: adding one may move the other (point_data grows).
  m.PointArray("q", 1);
  m.PointArray("time", 1);
  std::vector<float>& q = m.point_data[0].values;
  std::vector<float>& t = m.point_data[1].values;
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < nz; ++j) {
      q[size_t(i * nz + j)] = float(double(j) / (nz - 1));
      t[size_t(i * nz + j)] = float(arc[size_t(i)]);
    }
  for (int i = 0; i + 1 < ns; ++i)
    for (int j = 0; j + 1 < nz; ++j) {
      const int64_t a = i * nz + j, b = (i + 1) * nz + j, c = (i + 1) * nz + j + 1, d = i * nz + j + 1;
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  return m;
}

// An Archimedean scroll: r = r0 + (r1 - r0) s over `turns` turns, time growing outwards.
inline mesh::PolyData Scroll(double r0 = 0.2, double r1 = 1.0, double turns = 3.0, int ns = 600, int nz = 30,
                             double height = 1.0) {
  return ExtrudedSheet(
      [=](double s) {
        const double th = 2 * std::numbers::pi * turns * s, r = r0 + (r1 - r0) * s;
        return Eigen::Vector2d(r * std::cos(th), r * std::sin(th));
      },
      ns, nz, height);
}

// Two concentric cylinders joined at one edge: most of a turn at radius r0, a radial step out, most
// of a turn at r1 (time along the path: inner first).
inline mesh::PolyData JoinedCylinders(double r0 = 0.6, double r1 = 1.0, int ns = 500, int nz = 30,
                                      double height = 1.0) {
  const double turn = 0.95 * 2 * std::numbers::pi;
  const double l0 = turn * r0, l1 = r1 - r0, l2 = turn * r1, total = l0 + l1 + l2;
  return ExtrudedSheet(
      [=](double s) {
        const double d = s * total;
        if (d <= l0)
          return Eigen::Vector2d(r0 * std::cos(d / r0), r0 * std::sin(d / r0));
        if (d <= l0 + l1) {
          const double r = r0 + (d - l0);
          return Eigen::Vector2d(r * std::cos(turn), r * std::sin(turn));
        }
        const double th = turn - (d - l0 - l1) / r1;  // back the other way round
        return Eigen::Vector2d(r1 * std::cos(th), r1 * std::sin(th));
      },
      ns, nz, height);
}

// A flat square sheet, q = y, time = x: nothing occludes anything from its centre.
inline mesh::PolyData FlatSheet(int n = 20) {
  return ExtrudedSheet([](double s) { return Eigen::Vector2d(s, 0.0); }, n, n, 1.0);
}

}  // namespace clearflow::splitting::testing
