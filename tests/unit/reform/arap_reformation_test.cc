#include "common/reform/arap_reformation.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "common/io/vtp_reader.h"
#include "common/reform/distortion.h"
#include "tests/unit/reform/arap_reformation_test_surfaces.h"

namespace clearflow::reform {
namespace {

using testing::kPi;

Reformation Reform(const mesh::PolyData& s, ReformParams params = {}) {
  auto r = ReformPlanar(s, params);
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? *std::move(r) : Reformation{};
}

bool AllFinite(const std::vector<Eigen::Vector2d>& uv) {
  for (const auto& p : uv)
    if (!p.allFinite()) return false;
  return true;
}

std::string Refusal(const mesh::PolyData& s, const ReformParams& params) {
  const auto r = ReformPlanar(s, params);
  if (r.ok()) return "accepted";
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  return std::string(r.status().message());
}

TEST(ReformPlanar, ValidatesParams) {
  const mesh::PolyData disk = testing::PolarMesh(0, 3, 0.3, testing::Flat);
  ReformParams p;
  p.max_iterations = 0;
  EXPECT_EQ(Refusal(disk, p), "params.max_iterations must be in [1, 10000], got 0");
  p.max_iterations = 10001;
  EXPECT_EQ(Refusal(disk, p), "params.max_iterations must be in [1, 10000], got 10001");
  p = {};
  p.tolerance = 1;
  EXPECT_EQ(Refusal(disk, p), "params.tolerance must be finite and in [0, 1), got 1");
  p.tolerance = -1e-3;
  EXPECT_EQ(Refusal(disk, p), "params.tolerance must be finite and in [0, 1), got -0.001");
  p.tolerance = std::nan("");
  EXPECT_EQ(Refusal(disk, p), "params.tolerance must be finite and in [0, 1), got nan");
  p = {};
  p.num_threads = -2;
  EXPECT_EQ(Refusal(disk, p), "params.num_threads must be >= 0 (0: OpenMP's default), got -2");
}

TEST(ReformPlanar, RefusesWhatCheckReformableRefuses) {
  mesh::PolyData octahedron;
  octahedron.points = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int64_t x : {0, 1})
    for (int64_t y : {2, 3})
      for (int64_t z : {4, 5}) {
        const bool ccw = ((x == 0) == (y == 2)) == (z == 4);
        octahedron.triangles.push_back(ccw ? std::array<int64_t, 3>{x, y, z}
                                           : std::array<int64_t, 3>{x, z, y});
      }
  EXPECT_EQ(Refusal(octahedron, {}),
            "surface is closed (no boundary edge): it cannot be laid flat without a cut");
  EXPECT_EQ(Refusal(mesh::PolyData{}, {}), "surface has no triangles");
}

TEST(ReformPlanar, DevelopablePatchesUnrollToTheirExactFlattening) {
  for (const auto& patch : {testing::CylinderPatch(40, 15, 1.0, 4.0, 2.0),
                            testing::ConePatch(40, 15, 0.4, 5.0, 0.5, 2.5)}) {
    const Reformation r = Reform(patch.surface);
    EXPECT_TRUE(r.converged);
    const DistortionFigures d = MeasureDistortion(patch.surface, r.uv);
    EXPECT_NEAR(d.area_ratio_min, 1.0, 1e-5);
    EXPECT_NEAR(d.area_ratio_max, 1.0, 1e-5);
    EXPECT_NEAR(d.conformal_max, 1.0, 1e-5);
    EXPECT_EQ(d.flips, 0);
    EXPECT_LT(RigidAlignmentError(r.uv, patch.unrolled, true).max, 1e-5);
    EXPECT_LT(r.energy, 1e-10);
  }
}

TEST(ReformPlanar, ScrollUnrollsLikeItsExactUnrolling) {
  // The anchor's developable scroll (3 turns); CGAL's ARAP reaches RMS 0.0017 / max 0.0059
  // against the exact (arc-length) unrolling, which the triangulation's chords fall short of
  // by ~0.006 over the length: the discrete isometry is as close as any map gets.
  auto scroll = io::ReadVtp(testing::SharedMesh("scroll.vtp"));
  ASSERT_TRUE(scroll.ok()) << scroll.status();
  const std::vector<Eigen::Vector2d> ideal =
      testing::ReadUvText(testing::SharedMesh("scroll_ideal_uv.txt"));
  ASSERT_EQ(ideal.size(), scroll->points.size());
  const Reformation r = Reform(*scroll);
  const DistortionFigures d = MeasureDistortion(*scroll, r.uv);
  EXPECT_NEAR(d.area_ratio_min, 1.0, 1e-3);
  EXPECT_NEAR(d.area_ratio_max, 1.0, 1e-3);
  EXPECT_NEAR(d.conformal_max, 1.0, 1e-3);
  EXPECT_EQ(d.flips, 0);
  const AlignmentError e = RigidAlignmentError(r.uv, ideal, true);
  EXPECT_LE(e.rms, 0.0017);
  EXPECT_LE(e.max, 0.0059);
}

TEST(ReformPlanar, WavySurfaceMatchesCgalsRow) {
  // RESULTS.md: CGAL ARAP on wavy100: area sym. 1.0464 / 1.1515, conformal 1.0497 / 1.1365,
  // 0 flips, energy 0.0544. The same optimum, so equal within rounding of the last digit.
  auto wavy = io::ReadVtp(testing::SharedMesh("wavy100.vtp"));
  ASSERT_TRUE(wavy.ok()) << wavy.status();
  const Reformation r = Reform(*wavy);
  EXPECT_TRUE(r.converged);
  const DistortionFigures d = MeasureDistortion(*wavy, r.uv);
  EXPECT_LE(d.area_symmetric_mean, 1.0464 + 2e-4);
  EXPECT_LE(d.area_symmetric_max, 1.1515 + 2e-4);
  EXPECT_LE(d.conformal_mean, 1.0497 + 2e-4);
  EXPECT_LE(d.conformal_max, 1.1365 + 2e-4);
  EXPECT_EQ(d.flips, 0);
  EXPECT_LE(r.energy, 0.0544 * 1.001);
  EXPECT_GT(r.energy, 0.05);  // a curved surface: no isometry
}

TEST(ReformPlanar, EnergyIsTheSingularValuesDistanceFromRotations) {
  // E = 1/2 sum_t sum_e cot_e |du - R dx|^2 = sum_t A_t ((s1 - 1)^2 + (s2 - 1)^2) for the best
  // rotation of an unflipped triangle (uv unscaled: ARAP fixes the scale itself).
  const mesh::PolyData cap = testing::SphereCap(40 * kPi / 180, 10);
  const Reformation r = Reform(cap);
  double energy = 0;
  for (const auto& tri : cap.triangles) {
    const Eigen::Vector3d p0 = cap.points[size_t(tri[0])].cast<double>();
    const Eigen::Vector3d e1 = cap.points[size_t(tri[1])].cast<double>() - p0;
    const Eigen::Vector3d e2 = cap.points[size_t(tri[2])].cast<double>() - p0;
    const Eigen::Vector3d xh = e1.normalized(), yh = e1.cross(e2).normalized().cross(xh);
    Eigen::Matrix2d q, p;
    q << e1.norm(), e2.dot(xh), 0, e2.dot(yh);
    const Eigen::Vector2d u1 = r.uv[size_t(tri[1])] - r.uv[size_t(tri[0])];
    const Eigen::Vector2d u2 = r.uv[size_t(tri[2])] - r.uv[size_t(tri[0])];
    p << u1.x(), u2.x(), u1.y(), u2.y();
    const Eigen::Vector2d s = Eigen::JacobiSVD<Eigen::Matrix2d>(p * q.inverse()).singularValues();
    energy += 0.5 * e1.cross(e2).norm() * ((s(0) - 1) * (s(0) - 1) + (s(1) - 1) * (s(1) - 1));
  }
  EXPECT_NEAR(r.energy, energy, 1e-9 * energy);
}

// 4 pi A / P^2 of the cap's triangles (area A) and rim polygon (length P).
double IsoperimetricRatio(const mesh::PolyData& cap, int rings) {
  double area = 0, rim = 0;
  for (const auto& tri : cap.triangles) {
    const Eigen::Vector3d p0 = cap.points[size_t(tri[0])].cast<double>();
    area += 0.5 * (cap.points[size_t(tri[1])].cast<double>() - p0)
                      .cross(cap.points[size_t(tri[2])].cast<double>() - p0)
                      .norm();
  }
  const int64_t n = 6 * rings, first = cap.NumPoints() - n;  // the last ring is the rim
  for (int64_t k = 0; k < n; ++k)
    rim += (cap.points[size_t(first + k)] - cap.points[size_t(first + (k + 1) % n)])
               .cast<double>()
               .norm();
  return 4 * kPi * area / (rim * rim);
}

TEST(ReformPlanar, SphereCapsDistortAsTheirCurvatureForces) {
  // Why a cap cannot flatten: after the global scaling the uv area equals the cap's area A,
  // the rim's image is at most max(s1) times the rim's length P, and the isoperimetric
  // inequality bounds the enclosed (uv) area by that length squared over 4 pi. So
  // max(s1)^2 >= 4 pi A / P^2 = 2 / (1 + cos(alpha)) on a cap of polar angle alpha (1.333 at
  // 60 deg, 1.0077 at 10 deg), and s1^2 = (area ratio) (conformal) <= their two maxima.
  for (const double degrees : {10.0, 60.0}) {
    const int rings = 10;
    const double alpha = degrees * kPi / 180;
    const mesh::PolyData cap = testing::SphereCap(alpha, rings);
    const Reformation r = Reform(cap);
    const DistortionFigures d = MeasureDistortion(cap, r.uv);
    const double bound = IsoperimetricRatio(cap, rings);
    EXPECT_NEAR(bound, 2 / (1 + std::cos(alpha)), 5e-3 * bound);  // the polygonal cap
    EXPECT_GE(d.area_ratio_max * d.conformal_max, bound) << degrees;
    EXPECT_EQ(d.flips, 0);
    if (degrees == 10) {
      EXPECT_NEAR(d.area_ratio_min, 1.0, 1e-2);
      EXPECT_NEAR(d.area_ratio_max, 1.0, 1e-2);
      EXPECT_LT(d.conformal_max, 1.01);
    } else {
      EXPECT_GT(d.area_ratio_max / d.area_ratio_min, 1.05);
      EXPECT_GT(d.area_symmetric_max, 1.01);
      // The azimuthal equidistant map (radii kept, circles stretched by alpha / sin(alpha)) is
      // one flattening; ARAP spreads its excess, and does no worse.
      EXPECT_LT(d.area_symmetric_max, alpha / std::sin(alpha));
    }
  }
}

TEST(ReformPlanar, SurfacesWithHolesLieFlatWithoutFlips) {
  // A flat annulus comes back as itself (rotated and moved, not mirrored).
  const mesh::PolyData annulus = testing::PolarMesh(3, 10, 0.1, testing::Flat);
  const Reformation flat = Reform(annulus);
  std::vector<Eigen::Vector2d> xy;
  for (const auto& p : annulus.points) xy.emplace_back(p.x(), p.y());
  EXPECT_LT(RigidAlignmentError(flat.uv, xy, false).max, 1e-5);
  EXPECT_EQ(flat.topology.boundary_loops, 2);
  // A spherical zone (a cap with a hole at its pole) and a tube all the way round.
  for (const mesh::PolyData& s :
       {testing::PolarMesh(3, 12, 0.08, testing::OnUnitSphere), testing::Tube(64, 21, 1.0, 1.0)}) {
    const Reformation r = Reform(s);
    EXPECT_EQ(MeasureDistortion(s, r.uv).flips, 0);
    EXPECT_EQ(r.topology.boundary_loops, 2);
  }
}

TEST(ReformPlanar, DegenerateTrianglesAndSliversGiveFiniteLayouts) {
  mesh::PolyData s = testing::Grid(
      8, 8, [](int i, int j) { return Eigen::Vector3d(i, j, 0.2 * std::sin(i) * std::cos(j)); });
  s.points[0] = {1.0f, 0.5f, 0.0f};  // triangle {0, 8, 9} flat: (1, 0), (1, 1) and between
  s.points[8].z() = 0.0f;
  s.points[9].z() = 0.0f;
  s.points[20] = s.points[19];  // the two triangles on edge {19, 20} lose their area
  s.points[44] = s.points[43] + Eigen::Vector3f(1e-5f, 0, 0);  // needles: cot ~1e5, scaled
  const Reformation r = Reform(s);
  EXPECT_EQ(r.topology.degenerate_triangles, 3);
  EXPECT_TRUE(AllFinite(r.uv));
  EXPECT_TRUE(std::isfinite(r.energy));
  const DistortionFigures d = MeasureDistortion(s, r.uv);
  EXPECT_TRUE(std::isfinite(d.area_symmetric_mean) && std::isfinite(d.conformal_mean));
}

TEST(ReformPlanar, UnusedPointsStayAtTheOriginAndAreCounted) {
  mesh::PolyData cap = testing::SphereCap(0.5, 5);
  cap.points.push_back({3, 3, 3});
  const Reformation r = Reform(cap);
  EXPECT_EQ(r.topology.unused_vertices, 1);
  EXPECT_EQ(r.uv.back(), Eigen::Vector2d(0, 0));
}

TEST(ReformPlanar, SameBitsForAnyThreadCount) {
  const mesh::PolyData cap = testing::SphereCap(1.0, 8);
  ReformParams one, two;
  one.num_threads = 1;
  two.num_threads = 2;
  const Reformation a = Reform(cap, one), b = Reform(cap, two), c = Reform(cap, two);
  ASSERT_EQ(a.uv.size(), b.uv.size());
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.energy, b.energy);
  for (size_t i = 0; i < a.uv.size(); ++i) {
    EXPECT_EQ(a.uv[i], b.uv[i]) << i;
    EXPECT_EQ(b.uv[i], c.uv[i]) << i;
  }
}

TEST(ReformPlanar, IterationCapAndTolerance) {
  const mesh::PolyData cap = testing::SphereCap(1.0, 12);
  ReformParams p;
  p.max_iterations = 1;
  const Reformation once = Reform(cap, p);
  EXPECT_EQ(once.iterations, 1);
  EXPECT_FALSE(once.converged);
  p.max_iterations = 7;
  p.tolerance = 0;  // never met: runs every iteration
  const Reformation seven = Reform(cap, p);
  EXPECT_EQ(seven.iterations, 7);
  EXPECT_FALSE(seven.converged);
  // Each local and each global step lowers the energy.
  EXPECT_LE(seven.energy, once.energy);
  const Reformation converged = Reform(cap);
  EXPECT_TRUE(converged.converged);
  EXPECT_LE(converged.energy, seven.energy);
  EXPECT_GE(converged.seconds_conformal, 0);
  EXPECT_GE(converged.seconds_factorization, 0);
  EXPECT_GE(converged.seconds_iterations, 0);
}

}  // namespace
}  // namespace clearflow::reform
