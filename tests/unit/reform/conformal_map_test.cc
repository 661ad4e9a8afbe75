#include "common/reform/conformal_map.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/reform/distortion.h"
#include "tests/unit/reform/arap_reformation_test_surfaces.h"

namespace clearflow::reform {
namespace {

using testing::Flat;
using testing::PolarMesh;

std::vector<Eigen::Vector2d> PlanarPositions(const mesh::PolyData& s) {
  std::vector<Eigen::Vector2d> xy;
  for (const auto& p : s.points) xy.emplace_back(p.x(), p.y());
  return xy;
}

TEST(ConformalMap, PlanarSurfaceComesBackRigidly) {
  // A flat disk: LSCM reproduces it up to a similarity, and the area normalisation removes
  // the scale, so what is left is a rigid motion (orientation kept: no reflection).
  const mesh::PolyData disk = PolarMesh(0, 8, 0.125, Flat);
  const auto uv = ConformalMap(disk);
  ASSERT_TRUE(uv.ok()) << uv.status();
  ASSERT_EQ(uv->size(), disk.points.size());
  const AlignmentError e = RigidAlignmentError(*uv, PlanarPositions(disk), false);
  EXPECT_LT(e.max, 1e-6);
}

TEST(ConformalMap, AnnulusWithItsHole) {
  // Two boundary loops: the area term runs over both, and the flat annulus comes back rigidly.
  const mesh::PolyData annulus = PolarMesh(3, 9, 0.1, Flat);
  const auto uv = ConformalMap(annulus);
  ASSERT_TRUE(uv.ok()) << uv.status();
  EXPECT_LT(RigidAlignmentError(*uv, PlanarPositions(annulus), false).max, 1e-6);
}

TEST(ConformalMap, DevelopablePatchesUnrollIsometrically) {
  // Conformal and developable: the map is a similarity of the unrolling, and with the area
  // normalisation an isometry.
  for (const auto& patch : {testing::CylinderPatch(30, 12, 1.0, 2.5, 1.5),
                            testing::ConePatch(30, 12, 0.5, 3.0, 0.5, 2.0)}) {
    const auto uv = ConformalMap(patch.surface);
    ASSERT_TRUE(uv.ok()) << uv.status();
    const DistortionFigures d = MeasureDistortion(patch.surface, *uv);
    EXPECT_NEAR(d.conformal_max, 1.0, 1e-5);
    EXPECT_NEAR(d.area_ratio_min, 1.0, 1e-5);
    EXPECT_NEAR(d.area_ratio_max, 1.0, 1e-5);
    EXPECT_LT(RigidAlignmentError(*uv, patch.unrolled, true).max, 1e-5);
  }
}

TEST(ConformalMap, TubeMapsWithoutFolding) {
  // A cylinder band all the way round: two boundary loops, and conformal onto a planar annulus
  // (exp(+w) or exp(-w), w = height + i r theta, and their near-conformal mixes, which fold:
  // the hole is closed for the solve to rule them out). Area must vary (by about exp(2 h / r)
  // between the rims for the symmetric map; the pins bend it), angles hardly: a row of flat
  // rectangles (circumference c, row height dz) maps to a ring of trapezoids tapering by
  // exp(2 pi dz / c), which no affine map per triangle does conformally; that taper is the
  // whole conformal distortion.
  const double r = 1.0, h = 1.0;
  const int around = 96, along = 31;
  const mesh::PolyData tube = testing::Tube(around, along, r, h);
  const auto uv = ConformalMap(tube);
  ASSERT_TRUE(uv.ok()) << uv.status();
  const DistortionFigures d = MeasureDistortion(tube, *uv);
  EXPECT_EQ(d.flips, 0);
  const double c = around * 2 * r * std::sin(testing::kPi / around), dz = h / (along - 1);
  const double taper = std::exp(2 * testing::kPi * dz / c) - 1;  // 0.034
  EXPECT_LT(d.conformal_mean - 1, 1.2 * taper);
  EXPECT_LT(d.conformal_max - 1, 2.5 * taper);
  EXPECT_GT(d.area_ratio_max / d.area_ratio_min, 0.5 * std::exp(2 * h / r));
}

TEST(ConformalMap, UnusedPointsStayAtTheOrigin) {
  mesh::PolyData disk = PolarMesh(0, 4, 0.25, Flat);
  disk.points.push_back({7, 7, 7});
  const auto uv = ConformalMap(disk);
  ASSERT_TRUE(uv.ok()) << uv.status();
  EXPECT_EQ(uv->back(), Eigen::Vector2d(0, 0));
}

TEST(ConformalMap, RefusesWhatCheckReformableRefuses) {
  mesh::PolyData s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  const auto uv = ConformalMap(s);
  EXPECT_EQ(uv.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(uv.status().message().find("surface is closed"), absl::string_view::npos);
}

}  // namespace
}  // namespace clearflow::reform
