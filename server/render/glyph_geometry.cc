#include "server/render/glyph_geometry.h"

#include <cmath>
#include <numbers>

#include "Eigen/Geometry"
#include "common/math/curve_frames.h"

namespace clearflow::render {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

class Builder {
 public:
  explicit Builder(GlyphMesh& mesh) : mesh_(mesh) {}
  void SetPart(float part, float tint) { part_ = part; tint_ = tint; }
  void SetTransform(const Eigen::Affine3f& t) { xf_ = t; }

  unsigned Vertex(const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
    const Eigen::Vector3f wp = xf_ * p;
    const Eigen::Vector3f wn = (xf_.linear() * n).normalized();
    mesh_.vertices.push_back({{wp.x(), wp.y(), wp.z()}, {wn.x(), wn.y(), wn.z()}, part_, tint_});
    return static_cast<unsigned>(mesh_.vertices.size() - 1);
  }
  void Tri(unsigned a, unsigned b, unsigned c) { mesh_.indices.insert(mesh_.indices.end(), {a, b, c}); }

  // Disc facing `nz` (+1 / -1) at height z.
  void Disc(float r, float z, float nz, int sides) {
    const unsigned c = Vertex({0, 0, z}, {0, 0, nz});
    const unsigned first = static_cast<unsigned>(mesh_.vertices.size());
    for (int i = 0; i < sides; ++i) {
      const float a = 2 * kPi * static_cast<float>(i) / static_cast<float>(sides);
      Vertex({r * std::cos(a), r * std::sin(a), z}, {0, 0, nz});
    }
    for (int i = 0; i < sides; ++i) {
      const unsigned a = first + static_cast<unsigned>(i), b = first + static_cast<unsigned>((i + 1) % sides);
      if (nz > 0) Tri(c, a, b); else Tri(c, b, a);
    }
  }
  // Frustum side from (r0, z0) to (r1, z1): cylinder when r0 == r1, cone when r1 == 0.
  void Side(float r0, float z0, float r1, float z1, int sides) {
    const float slope = (r0 - r1) / (z1 - z0);  // normal = (cos, sin, slope) normalized
    const unsigned first = static_cast<unsigned>(mesh_.vertices.size());
    for (int i = 0; i <= sides; ++i) {
      const float a = 2 * kPi * static_cast<float>(i) / static_cast<float>(sides);
      const Eigen::Vector3f n(std::cos(a), std::sin(a), slope);
      Vertex({r0 * std::cos(a), r0 * std::sin(a), z0}, n);
      Vertex({r1 * std::cos(a), r1 * std::sin(a), z1}, n);
    }
    for (int i = 0; i < sides; ++i) {
      const unsigned k = first + 2 * static_cast<unsigned>(i);
      if (r0 > 0) Tri(k, k + 2, k + 1);  // a zero radius leaves only one triangle per side
      if (r1 > 0) Tri(k + 1, k + 2, k + 3);
    }
  }
  // Low-vertex variants for dense fields: rings without a seam duplicate, a disc as a fan without
  // a centre vertex, a cone with one shared apex (its normal is the axis).
  unsigned Ring(float r, float z, const Eigen::Vector3f& slant, int sides, bool radial) {
    const unsigned first = static_cast<unsigned>(mesh_.vertices.size());
    for (int i = 0; i < sides; ++i) {
      const float a = 2 * kPi * static_cast<float>(i) / static_cast<float>(sides);
      const Eigen::Vector3f n = radial ? Eigen::Vector3f(std::cos(a), std::sin(a), slant.z()) : slant;
      Vertex({r * std::cos(a), r * std::sin(a), z}, n);
    }
    return first;
  }
  void LowPrism(float r, float z0, float z1, int sides) {
    const unsigned a = Ring(r, z0, Eigen::Vector3f::Zero(), sides, true);
    const unsigned b = Ring(r, z1, Eigen::Vector3f::Zero(), sides, true);
    for (unsigned i = 0; i < static_cast<unsigned>(sides); ++i) {
      const unsigned j = (i + 1) % static_cast<unsigned>(sides);
      Tri(a + i, a + j, b + i);
      Tri(b + i, a + j, b + j);
    }
  }
  void LowFan(float r, float z, int sides) {  // facing -z
    const unsigned a = Ring(r, z, -Eigen::Vector3f::UnitZ(), sides, false);
    for (unsigned i = 1; i + 1 < static_cast<unsigned>(sides); ++i) Tri(a, a + i + 1, a + i);
  }
  void LowCone(float r, float z0, float z1, int sides) {
    const unsigned a = Ring(r, z0, Eigen::Vector3f(0, 0, r / (z1 - z0)), sides, true);
    const unsigned apex = Vertex({0, 0, z1}, {0, 0, 1});
    for (unsigned i = 0; i < static_cast<unsigned>(sides); ++i) Tri(a + i, a + (i + 1) % static_cast<unsigned>(sides), apex);
  }

  void Sphere(float r, int stacks, int slices) {
    const unsigned first = static_cast<unsigned>(mesh_.vertices.size());
    for (int i = 0; i <= stacks; ++i) {
      const float th = kPi * static_cast<float>(i) / static_cast<float>(stacks);
      for (int j = 0; j <= slices; ++j) {
        const float ph = 2 * kPi * static_cast<float>(j) / static_cast<float>(slices);
        const Eigen::Vector3f n(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
        Vertex(r * n, n);
      }
    }
    const unsigned row = static_cast<unsigned>(slices + 1);
    for (unsigned i = 0; i < static_cast<unsigned>(stacks); ++i) {
      for (unsigned j = 0; j < static_cast<unsigned>(slices); ++j) {
        const unsigned a = first + i * row + j, b = a + row;
        if (i != 0) Tri(a, b, a + 1);
        if (i + 1 != static_cast<unsigned>(stacks)) Tri(a + 1, b, b + 1);
      }
    }
  }
  // Torus in the xy plane, major radius R, minor r.
  void Torus(float big_r, float r, int segments, int sides) {
    const unsigned first = static_cast<unsigned>(mesh_.vertices.size());
    for (int i = 0; i <= segments; ++i) {
      const float u = 2 * kPi * static_cast<float>(i) / static_cast<float>(segments);
      for (int j = 0; j <= sides; ++j) {
        const float v = 2 * kPi * static_cast<float>(j) / static_cast<float>(sides);
        const Eigen::Vector3f n(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
        const Eigen::Vector3f c(big_r * std::cos(u), big_r * std::sin(u), 0);
        Vertex(c + r * n, n);
      }
    }
    const unsigned row = static_cast<unsigned>(sides + 1);
    for (unsigned i = 0; i < static_cast<unsigned>(segments); ++i) {
      for (unsigned j = 0; j < static_cast<unsigned>(sides); ++j) {
        const unsigned a = first + i * row + j, b = a + row;
        Tri(a, b, a + 1);
        Tri(a + 1, b, b + 1);
      }
    }
  }
  // Axis-aligned box [lo, hi] with flat faces.
  void Box(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int s = 0; s < 2; ++s) {
        Eigen::Vector3f n = Eigen::Vector3f::Zero();
        n[axis] = s ? 1.0f : -1.0f;
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        unsigned idx[4];
        for (int k = 0; k < 4; ++k) {
          Eigen::Vector3f p;
          p[axis] = s ? hi[axis] : lo[axis];
          p[u] = (k == 1 || k == 2) ? hi[u] : lo[u];
          p[v] = (k >= 2) ? hi[v] : lo[v];
          idx[k] = Vertex(p, n);
        }
        if (s) { Tri(idx[0], idx[1], idx[2]); Tri(idx[0], idx[2], idx[3]); }
        else { Tri(idx[0], idx[2], idx[1]); Tri(idx[0], idx[3], idx[2]); }
      }
    }
  }

 private:
  GlyphMesh& mesh_;
  Eigen::Affine3f xf_ = Eigen::Affine3f::Identity();
  float part_ = kPartRigid, tint_ = 1;
};

}  // namespace

GlyphMesh BuildImpostorQuad() {
  GlyphMesh mesh;
  for (const auto& [u, w] : {std::pair{-1.0f, -1.0f}, {1.0f, -1.0f}, {-1.0f, 1.0f}, {1.0f, 1.0f}}) {
    mesh.vertices.push_back({{u, w, 0}, {0, 0, 1}, kPartRigid, 1});
  }
  mesh.indices = {0, 1, 2, 2, 1, 3};
  return mesh;
}

GlyphMesh BuildGlyphMesh(GlyphKind kind, bool low_detail) {
  GlyphMesh mesh;
  Builder b(mesh);
  const bool lo = low_detail;
  switch (kind) {
    case GlyphKind::kArrow: {
      // Shaft radius 0.06, head radius 0.16 over the last 30%: reads as an arrow at 10 px. The low
      // detail version (4-sided shaft, 6-sided head, no hidden shaft cap: 18 triangles; vtkArrowSource has 30) is for
      // dense fields, where each arrow covers a few pixels.
      constexpr float shaft = kArrowShaftRadius, head = kArrowHeadRadius, neck = kArrowNeck;
      if (lo) {  // 21 vertices, 18 triangles; a 2-3 px shaft needs no more than 4 sides
        b.LowPrism(shaft, 0.0f, neck, 4);
        b.LowFan(head, neck, 6);
        b.LowCone(head, neck, 1.0f, 6);
        break;
      }
      b.Disc(shaft, 0.0f, -1, 10);
      b.Side(shaft, 0.0f, shaft, neck, 10);
      b.Disc(head, neck, -1, 10);
      b.Side(head, neck, 0.0f, 1.0f, 10);
      break;
    }
    case GlyphKind::kVorticity: {
      // Ring (diameter 1) in the rotation plane, two heads marking the counter-clockwise sense about
      // +z, and a thin axis along +z (omega) with a small tip on the positive side.
      b.Torus(0.42f, 0.035f, lo ? 16 : 32, lo ? 5 : 8);
      for (int k = 0; k < 2; ++k) {
        const float a = kPi * (0.5f + static_cast<float>(k));
        Eigen::Affine3f t = Eigen::Affine3f::Identity();
        t.translate(Eigen::Vector3f(0.42f * std::cos(a), 0.42f * std::sin(a), 0));
        // Cone axis (+z local) -> tangent (-sin a, cos a, 0).
        t.rotate(Eigen::Quaternionf::FromTwoVectors(Eigen::Vector3f::UnitZ(),
                                                    Eigen::Vector3f(-std::sin(a), std::cos(a), 0)));
        t.translate(Eigen::Vector3f(0, 0, -0.08f));
        b.SetTransform(t);
        b.Disc(0.1f, 0.0f, -1, lo ? 6 : 10);
        b.Side(0.1f, 0.0f, 0.0f, 0.24f, lo ? 6 : 10);
      }
      b.SetTransform(Eigen::Affine3f::Identity());
      b.SetPart(kPartRigid, 0.55f);
      b.Side(0.022f, -0.45f, 0.022f, 0.38f, lo ? 4 : 6);
      b.Side(0.05f, 0.38f, 0.0f, 0.52f, lo ? 4 : 8);
      b.Disc(0.05f, 0.38f, -1, lo ? 4 : 8);
      if (!lo) b.Disc(0.022f, -0.45f, -1, 6);
      break;
    }
    case GlyphKind::kStrainEllipsoid:
      b.Sphere(1.0f, lo ? 8 : 14, lo ? 12 : 24);
      break;
    case GlyphKind::kBoxPlot: {
      // Heights are placed by the vertex shader from the instance's params (see scene.h).
      b.SetPart(kPartBoxRigid, 1.0f);
      b.Sphere(0.3f, lo ? 8 : 12, lo ? 12 : 20);
      b.SetPart(kPartSigmaPlus, 0.0f);
      b.Torus(0.42f, 0.035f, lo ? 16 : 28, lo ? 4 : 6);
      b.SetPart(kPartSigmaMinus, 0.0f);
      b.Torus(0.42f, 0.035f, lo ? 16 : 28, lo ? 4 : 6);
      b.SetPart(kPartMedian, 0.5f);
      b.Box({-0.4f, -0.4f, -0.025f}, {0.4f, 0.4f, 0.025f});
      b.SetPart(kPartIqr, 0.75f);
      b.Box({-0.2f, -0.2f, 0.0f}, {0.2f, 0.2f, 1.0f});
      break;
    }
  }
  return mesh;
}

std::vector<Vec3f> SmoothNormals(const std::vector<Vec3f>& positions,
                                 const std::vector<std::array<unsigned, 3>>& triangles) {
  std::vector<Vec3f> normals(positions.size(), Vec3f::Zero());
  for (const auto& t : triangles) {
    const Vec3f n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    for (unsigned v : t) normals[v] += n;
  }
  for (Vec3f& n : normals) {
    const float len = n.norm();
    n = len > 0 ? Vec3f(n / len) : Vec3f::UnitZ();
  }
  return normals;
}

void AppendRibbon(const std::vector<Vec3f>& line, const std::vector<Vec3f>& normals, const std::vector<float>& scalars,
                  float width, std::vector<Vec3f>& positions, std::vector<Vec3f>& normals_out,
                  std::vector<float>& scalars_out, std::vector<std::array<unsigned, 3>>& triangles) {
  const size_t n = line.size();
  if (n < 2) return;
  const unsigned base = static_cast<unsigned>(positions.size());
  const std::vector<Vec3f> tangents = math::PolylineTangents(line);
  const std::vector<Vec3f> frame = normals.size() == n ? std::vector<Vec3f>() : math::TransportedNormals(line);
  Vec3f previous = Vec3f::Zero();
  auto perpendicular = [](const Vec3f& v, const Vec3f& t) { return Vec3f(v - v.dot(t) * t); };
  for (size_t i = 0; i < n; ++i) {
    const Vec3f& t = tangents[i];
    Vec3f normal = perpendicular(frame.empty() ? normals[i] : frame[i], t);
    // A given normal along the curve (or zero) says nothing: keep the previous one's direction.
    if (normal.squaredNorm() < 1e-12f) normal = perpendicular(previous.squaredNorm() > 0 ? previous : t.unitOrthogonal(), t);
    normal.normalize();
    previous = normal;
    const Vec3f across = 0.5f * width * t.cross(normal);
    for (const float side : {-1.0f, 1.0f}) {
      positions.push_back(line[i] + side * across);
      normals_out.push_back(normal);
      scalars_out.push_back(scalars.empty() ? 0.0f : scalars[i]);
    }
  }
  for (unsigned i = 0; i + 1 < n; ++i) {
    const unsigned a = base + 2 * i;
    triangles.push_back({a, a + 1, a + 2});
    triangles.push_back({a + 1, a + 3, a + 2});
  }
}

mesh::PolyData GlyphSetTriangles(const GlyphSet& set) {
  const GlyphMesh unit = BuildGlyphMesh(set.kind, set.instances.size() >= kLowDetailInstances);
  mesh::PolyData poly;
  poly.points.reserve(unit.vertices.size() * set.instances.size());
  poly.triangles.reserve(unit.indices.size() / 3 * set.instances.size());
  for (const GlyphInstance& g : set.instances) {
    const Eigen::Matrix3f m = g.rotation.toRotationMatrix() * g.scale.asDiagonal();
    const int64_t base = int64_t(poly.points.size());
    for (const GlyphVertex& v : unit.vertices) {
      poly.points.push_back(m * Vec3f(v.pos[0], v.pos[1], v.pos[2]) + g.position);
    }
    for (size_t i = 0; i + 2 < unit.indices.size(); i += 3) {
      poly.triangles.push_back({base + unit.indices[i], base + unit.indices[i + 1], base + unit.indices[i + 2]});
    }
  }
  return poly;
}

}  // namespace clearflow::render
