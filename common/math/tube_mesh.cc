#include "common/math/tube_mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "Eigen/Geometry"
#include "common/math/curve_frames.h"

namespace clearflow::math {

void AppendTube(const std::vector<Vec3f>& line, const std::vector<float>& scalars, float radius, int sides,
                std::vector<Vec3f>& positions, std::vector<Vec3f>& normals, std::vector<float>& scalars_out,
                std::vector<std::array<unsigned, 3>>& triangles) {
  constexpr float kPi = std::numbers::pi_v<float>;
  const size_t n = line.size();
  if (n < 2) return;
  sides = std::max(sides, 3);
  const unsigned base = static_cast<unsigned>(positions.size());
  const std::vector<Vec3f> tangents = PolylineTangents(line);
  const std::vector<Vec3f> frame = TransportedNormals(line);
  for (size_t i = 0; i < n; ++i) {
    const Vec3f binormal = tangents[i].cross(frame[i]);
    for (int k = 0; k < sides; ++k) {
      const float a = 2 * kPi * static_cast<float>(k) / static_cast<float>(sides);
      const Vec3f dir = std::cos(a) * frame[i] + std::sin(a) * binormal;
      positions.push_back(line[i] + radius * dir);
      normals.push_back(dir);
      scalars_out.push_back(scalars.empty() ? 0.0f : scalars[i]);
    }
  }
  const unsigned s = static_cast<unsigned>(sides);
  for (unsigned i = 0; i + 1 < n; ++i) {
    for (unsigned k = 0; k < s; ++k) {
      const unsigned a = base + i * s + k, b = base + i * s + (k + 1) % s;
      triangles.push_back({a, b, a + s});
      triangles.push_back({b, b + s, a + s});
    }
  }
}

}  // namespace clearflow::math
