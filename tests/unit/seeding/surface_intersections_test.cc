// The intersection counter against a brute-force count with an independent triangle-triangle
// test (separating axes): crossing planes, a strip extruded from a figure eight (it cuts through
// itself along a line), and the cases that must give 0: a closed sphere, parallel planes, two
// halves of a surface concatenated without welding the seam.
#include "common/seeding/surface_intersections.h"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <random>
#include <vector>

#include "Eigen/Geometry"
#include "tests/unit/visibility/test_meshes.h"

namespace clearflow::seeding {
namespace {

using Triangle = std::array<Eigen::Vector3d, 3>;

// The surface x(s, w) over [s0, s1] x [w0, w1] on an ns x nw grid of quads, two triangles each.
mesh::PolyData Patch(const std::function<Eigen::Vector3d(double, double)>& x, double s0, double s1,
                     int ns, double w0, double w1, int nw) {
  mesh::PolyData g;
  for (int i = 0; i <= ns; ++i)
    for (int j = 0; j <= nw; ++j)
      g.points.push_back(x(s0 + (s1 - s0) * i / ns, w0 + (w1 - w0) * j / nw).cast<float>());
  auto id = [&](int i, int j) { return int64_t(i) * (nw + 1) + j; };
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < nw; ++j) {
      g.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      g.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return g;
}

// Closed triangles a and b are disjoint iff some axis separates their projections: the two
// normals, the nine edge-edge cross products, and (for coplanar pairs, such as the flat columns
// of an extruded strip) the six in-plane edge normals.
bool SatIntersect(const Triangle& a, const Triangle& b) {
  std::vector<Eigen::Vector3d> axes{(a[1] - a[0]).cross(a[2] - a[0]),
                                    (b[1] - b[0]).cross(b[2] - b[0])};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      axes.push_back((a[(i + 1) % 3] - a[i]).cross(b[(j + 1) % 3] - b[j]));
  for (int i = 0; i < 3; ++i) {
    axes.push_back(axes[0].cross(a[(i + 1) % 3] - a[i]));
    axes.push_back(axes[1].cross(b[(i + 1) % 3] - b[i]));
  }
  for (const Eigen::Vector3d& axis : axes) {
    if (axis.squaredNorm() < 1e-30) continue;
    double alo = HUGE_VAL, ahi = -HUGE_VAL, blo = HUGE_VAL, bhi = -HUGE_VAL;
    for (const auto& p : a) alo = std::min(alo, axis.dot(p)), ahi = std::max(ahi, axis.dot(p));
    for (const auto& p : b) blo = std::min(blo, axis.dot(p)), bhi = std::max(bhi, axis.dot(p));
    if (ahi < blo || bhi < alo) return false;
  }
  return true;
}

Triangle Tri(const mesh::PolyData& g, size_t t) {
  Triangle out;
  for (int k = 0; k < 3; ++k) out[k] = g.points[size_t(g.triangles[t][k])].cast<double>();
  return out;
}

bool ShareVertex(const Triangle& a, const Triangle& b) {
  for (const auto& p : a)
    for (const auto& q : b)
      if (p == q) return true;
  return false;
}

// Brute force: every pair of triangles of g and h (each unordered pair once when same).
int64_t BruteForce(const mesh::PolyData& g, const mesh::PolyData& h, bool same) {
  int64_t count = 0;
  for (size_t i = 0; i < g.triangles.size(); ++i)
    for (size_t j = same ? i + 1 : 0; j < h.triangles.size(); ++j) {
      const Triangle a = Tri(g, i), b = Tri(h, j);
      if (!ShareVertex(a, b) && SatIntersect(a, b)) ++count;
    }
  return count;
}

IntersectionCounts Count(const std::vector<mesh::PolyData>& surfaces,
                         const IntersectionOptions& options = {}) {
  absl::StatusOr<IntersectionCounts> c = CountIntersections(surfaces, options);
  EXPECT_TRUE(c.ok()) << c.status();
  return c.ok() ? *c : IntersectionCounts{};
}

// A tilted plane and one crossing it (generic offsets: no vertex lies on the other surface).
std::vector<mesh::PolyData> CrossingPlanes() {
  return {Patch([](double s, double w) { return Eigen::Vector3d(s, w, 0.003 + 0.01 * s); }, -1, 1,
                10, -1, 1, 10),
          Patch([](double s, double w) { return Eigen::Vector3d(0.0371 + 0.1 * w, s, w); }, -0.9,
                0.9, 9, -0.5, 0.5, 7)};
}

// A figure eight (x, y) = (cos s, sin 2s / 2) extruded along z: the strip passes through its
// own earlier part along the line x = y = 0.
mesh::PolyData FigureEightStrip(int ns, int nw) {
  return Patch(
      [](double s, double w) {
        return Eigen::Vector3d(std::cos(s), 0.5 * std::sin(2 * s), w + 0.05 * std::sin(3 * s));
      },
      0.1234, 2 * M_PI - 0.3, ns, 0, 1, nw);
}

TEST(CountIntersections, CrossingPlanesMatchTheBruteForceCount) {
  const std::vector<mesh::PolyData> planes = CrossingPlanes();
  const int64_t expected = BruteForce(planes[0], planes[1], false);
  ASSERT_GT(expected, 0);
  const IntersectionCounts c = Count(planes);
  EXPECT_EQ(c.mutual, expected);
  EXPECT_EQ(c.self, 0);
  EXPECT_EQ(c.Pairwise(0, 1), expected);
  EXPECT_EQ(c.Pairwise(1, 0), expected);
  EXPECT_EQ(c.Pairwise(0, 0), 0);
  // Order of the surfaces and the thread count change nothing.
  const IntersectionCounts swapped = Count({planes[1], planes[0]}, {.threads = 1});
  EXPECT_EQ(swapped.mutual, expected);
  // The crossing line is a straight segment through the 10 x 10 quads of the first plane: it
  // crosses about 2 triangles per column there (a loose check of scale, not the exact count).
  EXPECT_GE(expected, 10);
}

TEST(CountIntersections, FoldedStripCountsItsSelfIntersections) {
  const mesh::PolyData strip = FigureEightStrip(120, 6);
  const int64_t expected = BruteForce(strip, strip, true);
  ASSERT_GT(expected, 0);
  const IntersectionCounts c = Count({strip});
  EXPECT_EQ(c.self, expected);
  EXPECT_EQ(c.per_surface_self[0], expected);
  EXPECT_EQ(c.mutual, 0);
}

TEST(CountIntersections, SelfAndMutualAreKeptApart) {
  const std::vector<mesh::PolyData> planes = CrossingPlanes();
  const mesh::PolyData strip = FigureEightStrip(60, 4);
  mesh::PolyData none;  // no triangles: no pairs, and no place in the scene
  none.points = {Eigen::Vector3f(0, 0, 0)};
  const IntersectionCounts c = Count({planes[0], none, strip, planes[1]});
  EXPECT_EQ(c.per_surface_self[2], BruteForce(strip, strip, true));
  EXPECT_EQ(c.self, c.per_surface_self[2]);
  EXPECT_EQ(c.Pairwise(0, 3), BruteForce(planes[0], planes[1], false));
  EXPECT_EQ(c.Pairwise(0, 2), BruteForce(planes[0], strip, false));
  EXPECT_EQ(c.Pairwise(2, 3), BruteForce(strip, planes[1], false));
  EXPECT_EQ(c.Pairwise(1, 2), 0);
  EXPECT_EQ(c.mutual, c.Pairwise(0, 3) + c.Pairwise(0, 2) + c.Pairwise(2, 3));
  EXPECT_GT(c.Pairwise(2, 3), 0);  // the strip spans z in [0, 1]: it crosses the second plane
}

TEST(CountIntersections, ClosedSphereHasNone) {
  const mesh::PolyData sphere =
      visibility::testing::Sphere(Eigen::Vector3f(0.1f, -0.2f, 0.3f), 1.5f, 24, 48);
  const IntersectionCounts c = Count({sphere});
  EXPECT_EQ(c.self, 0);
}

TEST(CountIntersections, ParallelPlanesHaveNone) {
  const IntersectionCounts c =
      Count({Patch([](double s, double w) { return Eigen::Vector3d(s, w, 0); }, -1, 1, 8, -1, 1, 8),
             Patch([](double s, double w) { return Eigen::Vector3d(s, w, 0.01); }, -0.7, 1.3, 11,
                   -1, 1, 5)});
  EXPECT_EQ(c.self, 0);
  EXPECT_EQ(c.mutual, 0);
}

TEST(CountIntersections, UnweldedHalvesHaveNone) {
  // A curved surface written as two halves whose seam points are duplicated, in one PolyData:
  // the triangles on either side of the seam touch, and share vertex positions, not indices.
  auto x = [](double s, double w) {
    return Eigen::Vector3d(s, w, 0.3 * std::sin(2 * s) * std::cos(w));
  };
  mesh::PolyData left = Patch(x, -1, 0, 7, -1, 1, 9), right = Patch(x, 0, 1, 6, -1, 1, 9);
  const int64_t shift = left.NumPoints();
  for (auto t : right.triangles)
    left.triangles.push_back({t[0] + shift, t[1] + shift, t[2] + shift});
  left.points.insert(left.points.end(), right.points.begin(), right.points.end());
  const IntersectionCounts c = Count({left});
  EXPECT_EQ(c.self, 0);
  // The same halves as two surfaces: no mutual pairs either.
  const IntersectionCounts two = Count({Patch(x, -1, 0, 7, -1, 1, 9), Patch(x, 0, 1, 6, -1, 1, 9)});
  EXPECT_EQ(two.mutual, 0);
}

TEST(CountIntersections, TriangleTestAgreesWithSeparatingAxes) {
  // Random triangle pairs in a small box: about half of them meet.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(0, 1);
  auto r = [&] { return uniform(rng); };
  int agree = 0, meet = 0;
  for (int n = 0; n < 4000; ++n) {
    Triangle a, b;
    for (auto& p : a) p = Eigen::Vector3d(r(), r(), r());
    for (auto& p : b) p = Eigen::Vector3d(r(), r(), r());
    const bool expected = SatIntersect(a, b);
    meet += expected;
    agree += TrianglesIntersect(a, b, 1e-12) == expected;
  }
  EXPECT_EQ(agree, 4000);
  EXPECT_GT(meet, 400);
  // Coplanar triangles are not counted, overlapping or not.
  const Triangle a{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)};
  const Triangle b{Eigen::Vector3d(0.2, 0.2, 0), Eigen::Vector3d(2, 0.2, 0),
                   Eigen::Vector3d(0.2, 2, 0)};
  EXPECT_FALSE(TrianglesIntersect(a, b, 1e-12));
  // A vertex touching the other's face counts.
  const Triangle c{Eigen::Vector3d(0.2, 0.2, 0), Eigen::Vector3d(0.3, 0.2, 1),
                   Eigen::Vector3d(0.2, 0.3, 1)};
  EXPECT_TRUE(TrianglesIntersect(a, c, 1e-12));
}

TEST(CountIntersections, RefusesBadInputNamingTheField) {
  std::vector<mesh::PolyData> surfaces = CrossingPlanes();
  surfaces[1].triangles[3][1] = 100000;
  absl::StatusOr<IntersectionCounts> c = CountIntersections(surfaces);
  ASSERT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(c.status().message().find("surfaces[1].triangles[3]"), std::string::npos) << c.status();
  surfaces = CrossingPlanes();
  surfaces[0].points[5].x() = NAN;
  c = CountIntersections(surfaces);
  ASSERT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(c.status().message().find("surfaces[0].triangles["), std::string::npos) << c.status();
  c = CountIntersections(CrossingPlanes(), {.weld_tolerance = -1});
  ASSERT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(c.status().message().find("weld_tolerance"), std::string::npos) << c.status();
  const IntersectionCounts empty = Count({});
  EXPECT_EQ(empty.self + empty.mutual, 0);
}

// 100k triangles: the figure-eight strip at 2 x 500 x 100 triangles. Its count must not depend on
// the thread count; the times are printed for the record, never asserted.
TEST(CountIntersections, LargeStripIsThreadCountIndependent) {
  const mesh::PolyData strip = FigureEightStrip(500, 100);
  ASSERT_EQ(strip.triangles.size(), 100000u);
  auto timed = [&](int threads, double* ms) {
    const auto start = std::chrono::steady_clock::now();
    const IntersectionCounts c = Count({strip}, {.threads = threads});
    *ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return c.self;
  };
  double ms1 = 0, ms_all = 0;
  const int64_t one = timed(1, &ms1), all = timed(0, &ms_all);
  EXPECT_EQ(one, all);
  // The crossing line x = y = 0 runs through 100 rows of quads of both passes: each triangle
  // along it meets at least one of the other pass.
  EXPECT_GE(one, 200);
  std::cout << "100k-triangle strip: " << one << " self pairs, " << ms1 << " ms on 1 thread, "
            << ms_all << " ms on all\n";
}

}  // namespace
}  // namespace clearflow::seeding
