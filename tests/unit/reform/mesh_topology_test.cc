#include "common/reform/mesh_topology.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "tests/unit/reform/arap_reformation_test_surfaces.h"

namespace clearflow::reform {
namespace {

using testing::Flat;
using testing::Grid;
using testing::PolarMesh;

mesh::PolyData FlatGrid(int nu, int nv) {
  return Grid(nu, nv, [](int i, int j) { return Eigen::Vector3d(i, j, 0); });
}

mesh::PolyData Triangles(std::vector<Eigen::Vector3d> points,
                         std::vector<std::array<int64_t, 3>> triangles) {
  mesh::PolyData s;
  for (const auto& p : points) s.points.push_back(p.cast<float>());
  s.triangles = std::move(triangles);
  return s;
}

// The message of an InvalidArgument, or a note that it was something else.
std::string Refusal(const mesh::PolyData& s) {
  const auto r = CheckReformable(s);
  if (r.ok()) return "accepted";
  if (r.status().code() != absl::StatusCode::kInvalidArgument) return r.status().ToString();
  return std::string(r.status().message());
}

TEST(CheckReformable, GridCountsMatchTheFormulas) {
  const int nu = 7, nv = 5;
  const auto topo = CheckReformable(FlatGrid(nu, nv));
  ASSERT_TRUE(topo.ok()) << topo.status();
  EXPECT_EQ(topo->vertices_used, nu * nv);
  // Horizontal, vertical and diagonal edges of the split quads.
  EXPECT_EQ(topo->edges, (nu - 1) * nv + nu * (nv - 1) + (nu - 1) * (nv - 1));
  EXPECT_EQ(topo->boundary_loops, 1);
  EXPECT_EQ(topo->degenerate_triangles, 0);
  EXPECT_EQ(topo->unused_vertices, 0);
}

TEST(CheckReformable, AnnulusHasTwoLoopsAndUnusedPointsAreCounted) {
  mesh::PolyData annulus = PolarMesh(2, 6, 0.1, Flat);
  annulus.points.push_back({5, 5, 5});
  annulus.points.insert(annulus.points.begin(), Eigen::Vector3f(9, 9, 9));  // shifts indices
  for (auto& tri : annulus.triangles)
    for (int64_t& v : tri) ++v;
  const auto topo = CheckReformable(annulus);
  ASSERT_TRUE(topo.ok()) << topo.status();
  EXPECT_EQ(topo->boundary_loops, 2);
  EXPECT_EQ(topo->unused_vertices, 2);
  EXPECT_EQ(topo->vertices_used, annulus.NumPoints() - 2);
  // An annulus has Euler characteristic 0.
  EXPECT_EQ(topo->vertices_used - topo->edges + int64_t(annulus.triangles.size()), 0);
}

TEST(CheckReformable, DegenerateTrianglesAreCountedNotRefused) {
  // Point (0, 0) onto the segment (1, 0)-(1, 1): triangle {0, 4, 5} gets zero area.
  mesh::PolyData s = FlatGrid(4, 4);
  s.points[0] = {1.0f, 0.5f, 0.0f};
  const auto collinear = CheckReformable(s);
  ASSERT_TRUE(collinear.ok()) << collinear.status();
  EXPECT_EQ(collinear->degenerate_triangles, 1);
  // Point (1, 1) onto (1, 0): the two triangles on edge {4, 5} get a zero-length edge.
  s = FlatGrid(4, 4);
  s.points[5] = s.points[4];
  const auto needles = CheckReformable(s);
  ASSERT_TRUE(needles.ok()) << needles.status();
  EXPECT_EQ(needles->degenerate_triangles, 2);
  // A sliver well above the threshold (area 1e-6 of the mean) is not degenerate.
  s = FlatGrid(4, 4);
  s.points[0] = {1.0f - 1e-6f, 0.5f, 0.0f};
  const auto sliver = CheckReformable(s);
  ASSERT_TRUE(sliver.ok()) << sliver.status();
  EXPECT_EQ(sliver->degenerate_triangles, 0);
}

TEST(CheckReformable, RefusesEmptyAndBadIndices) {
  EXPECT_EQ(Refusal(mesh::PolyData{}), "surface has no triangles");
  mesh::PolyData s = FlatGrid(3, 3);
  s.triangles[2][1] = 9;
  EXPECT_EQ(Refusal(s), "surface triangle 2 has vertex index 9 outside [0, 9)");
  s.triangles[2][1] = -1;
  EXPECT_EQ(Refusal(s), "surface triangle 2 has vertex index -1 outside [0, 9)");
  s = FlatGrid(3, 3);
  s.triangles[3] = {4, 5, 4};
  EXPECT_EQ(Refusal(s), "surface triangle 3 repeats a vertex (4, 5, 4)");
  s = FlatGrid(3, 3);
  s.points[4].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(Refusal(s), "surface point 4 is not finite");
}

TEST(CheckReformable, RefusesNonManifoldEdgesAndVertices) {
  // Three triangles on edge (0, 1).
  const auto fin = Triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}},
                             {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  EXPECT_EQ(Refusal(fin), "surface edge (0, 1) is non-manifold: 3 triangles share it (at most 2)");
  // Two triangles touching at point 0 only: a bow tie.
  const auto bow =
      Triangles({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}});
  EXPECT_EQ(Refusal(bow),
            "surface vertex 0 is non-manifold: its triangles form more than one fan (a bow tie)");
}

TEST(CheckReformable, RefusesInconsistentOrientation) {
  const auto s = Triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {{0, 1, 2}, {1, 3, 2}});
  EXPECT_EQ(Refusal(s), "accepted");
  const auto flipped =
      Triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {{0, 1, 2}, {1, 2, 3}});
  EXPECT_EQ(Refusal(flipped),
            "surface triangles 0 and 1 traverse edge (1, 2) in the same direction: inconsistent "
            "orientation");
}

TEST(CheckReformable, RefusesSeveralComponents) {
  mesh::PolyData s = FlatGrid(3, 3);
  const int64_t n = s.NumPoints();
  for (int k = 0; k < 3; ++k) s.points.push_back({10.0f + k, 0.0f, float(k % 2)});
  s.triangles.push_back({n, n + 1, n + 2});
  EXPECT_EQ(Refusal(s), "surface has 2 connected components; reformation needs one");
}

TEST(CheckReformable, RefusesClosedSurfaces) {
  const std::string closed =
      "surface is closed (no boundary edge): it cannot be laid flat without a cut";
  const auto tetrahedron = Triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                                     {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}});
  EXPECT_EQ(Refusal(tetrahedron), closed);
  std::vector<std::array<int64_t, 3>> octa;
  // Points +x, -x, +y, -y, +z, -z; the 8 faces counter-clockwise seen from outside.
  for (int64_t x : {0, 1})
    for (int64_t y : {2, 3})
      for (int64_t z : {4, 5}) {
        const bool ccw = ((x == 0) == (y == 2)) == (z == 4);
        octa.push_back(ccw ? std::array<int64_t, 3>{x, y, z} : std::array<int64_t, 3>{x, z, y});
      }
  const auto octahedron =
      Triangles({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}, octa);
  EXPECT_EQ(Refusal(octahedron), closed);
}

TEST(CheckReformable, RefusesHandles) {
  // A torus (8 x 6 grid wrapped both ways) with one quad removed: one boundary loop, genus 1.
  mesh::PolyData torus;
  const int nu = 8, nv = 6;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double a = 2 * testing::kPi * i / nu, b = 2 * testing::kPi * j / nv;
      torus.points.push_back(Eigen::Vector3f(float((2 + std::cos(b)) * std::cos(a)),
                                             float((2 + std::cos(b)) * std::sin(a)),
                                             float(std::sin(b))));
    }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      if (i == 0 && j == 0) continue;
      const int64_t v00 = i * nv + j, v10 = ((i + 1) % nu) * nv + j;
      const int64_t v01 = i * nv + (j + 1) % nv, v11 = ((i + 1) % nu) * nv + (j + 1) % nv;
      torus.triangles.push_back({v00, v10, v11});
      torus.triangles.push_back({v00, v11, v01});
    }
  EXPECT_EQ(Refusal(torus),
            "surface has genus 1 (V - E + F = -1 with 1 boundary loops); reformation needs genus "
            "0: cut its handles open first");
}

TEST(CheckReformable, RefusesAllDegenerate) {
  const auto s = Triangles({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1, 2}});
  EXPECT_EQ(Refusal(s), "surface has no triangle with a nonzero area (all 1 are degenerate)");
}

}  // namespace
}  // namespace clearflow::reform
