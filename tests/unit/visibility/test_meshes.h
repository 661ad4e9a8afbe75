// Closed-form test geometry for the visibility tests, as mesh::PolyData.
#pragma once

#include <cmath>
#include <numbers>

#include "common/mesh/poly_data.h"

namespace clearflow::visibility::testing {

// UV sphere: `stacks` rings of `slices` quads between two pole vertices.
inline mesh::PolyData Sphere(const Eigen::Vector3f& center, float radius, int stacks, int slices) {
  mesh::PolyData g;
  constexpr double kPi = std::numbers::pi;
  g.points.push_back(center + Eigen::Vector3f(0, 0, radius));
  for (int i = 1; i < stacks; ++i) {
    const double theta = kPi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2 * kPi * j / slices;
      g.points.push_back(center + radius * Eigen::Vector3d(std::sin(theta) * std::cos(phi),
                                                           std::sin(theta) * std::sin(phi), std::cos(theta))
                                               .cast<float>());
    }
  }
  g.points.push_back(center + Eigen::Vector3f(0, 0, -radius));
  const int64_t south = int64_t(g.points.size()) - 1;
  auto ring = [&](int i, int j) { return int64_t(1 + (i - 1) * slices + (j % slices)); };
  for (int j = 0; j < slices; ++j) g.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      g.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      g.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  for (int j = 0; j < slices; ++j) g.triangles.push_back({south, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
  return g;
}

// A square of side `side` in the plane through `center` spanned by unit vectors u, v, as an
// n x n grid of quads (2 triangles each), so rays meet many shared edges and vertices.
inline mesh::PolyData Square(const Eigen::Vector3f& center, const Eigen::Vector3f& u, const Eigen::Vector3f& v,
                             float side, int n) {
  mesh::PolyData g;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      g.points.push_back(center + side * ((float(i) / n - 0.5f) * u + (float(j) / n - 0.5f) * v));
  auto id = [&](int i, int j) { return int64_t(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      g.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      g.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return g;
}

}  // namespace clearflow::visibility::testing
