#include "common/reform/map_jacobian.h"

#include <cmath>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "tests/unit/reform/map_jacobian_test_meshes.h"

namespace clearflow::reform {
namespace {

using testing::CylinderPatch;

TEST(TriangleMaps, ForwardProjectsOntoThePlaneAndInvertsTheInverse) {
  // A tilted triangle with a sheared, scaled layout: forward kills the normal, and
  // forward * inverse = I, inverse maps uv edges to the 3D edges.
  mesh::PolyData m;
  m.points = {{0, 0, 0}, {2, 0, 1}, {0, 3, 1}};
  m.triangles = {{0, 1, 2}};
  const std::vector<Eigen::Vector2d> uv = {{1, 1}, {4, 2}, {0.5, 3}};
  const TriangleMaps maps = ComputeTriangleMaps(m, uv);
  ASSERT_EQ(maps.valid.size(), 1u);
  ASSERT_TRUE(maps.valid[0]);
  const Eigen::Vector3d e1(2, 0, 1), e2(0, 3, 1);
  const Eigen::Vector3d normal = e1.cross(e2).normalized();
  EXPECT_LT((maps.forward[0] * normal).norm(), 1e-12);
  EXPECT_LT((maps.forward[0] * maps.inverse[0] - Eigen::Matrix2d::Identity()).norm(), 1e-12);
  EXPECT_LT((maps.inverse[0] * (uv[1] - uv[0]) - e1).norm(), 1e-12);
  EXPECT_LT((maps.inverse[0] * (uv[2] - uv[0]) - e2).norm(), 1e-12);
  EXPECT_LT((maps.forward[0] * e2 - (uv[2] - uv[0])).norm(), 1e-12);
}

TEST(TriangleMaps, DegenerateTrianglesAreSkippedAndTheirOnlyVertexIsNaN) {
  mesh::PolyData m;
  // 0-1-2 is fine; 1-3-4 is collinear in 3D; 0-2-5 collapses in uv; 6 is past uv's end.
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {3, 0, 0}, {-1, 1, 0}, {5, 5, 0}};
  m.triangles = {{0, 1, 2}, {1, 3, 4}, {0, 2, 5}, {0, 1, 6}};
  const std::vector<Eigen::Vector2d> uv = {{0, 0},   {1, 0}, {0, 1},
                                           {2, 0.5}, {3, 1}, {0, 2}};  // 5 on the line 0-2 in uv
  const TriangleMaps tri = ComputeTriangleMaps(m, uv);
  EXPECT_EQ(tri.valid, (std::vector<uint8_t>{1, 0, 0, 0}));
  EXPECT_TRUE(std::isnan(tri.forward[1](0, 0)));
  const PointMaps pts = ComputePointMaps(m, uv, tri);
  EXPECT_EQ(pts.valid, (std::vector<uint8_t>{1, 1, 1, 0, 0, 0, 0}));
  EXPECT_TRUE(std::isnan(pts.inverse[3](0, 0)));
  EXPECT_TRUE(std::isnan(pts.forward[4](1, 2)));
}

TEST(PointMaps, ExactUnrollingOfAPolygonalCylinderIsIsometricAtEveryVertex) {
  // Averaging the facets' maps without carrying them onto the vertex plane would shorten the
  // circumferential direction by cos(8 degrees) at the facet edges.
  const CylinderPatch c = testing::MakeCylinderPatch();
  const PointMaps maps = ComputePointMaps(c.surface, c.uv);
  for (size_t i = 0; i < c.uv.size(); ++i) {
    ASSERT_TRUE(maps.valid[i]) << i;
    const Eigen::Matrix2d g = maps.inverse[i].transpose() * maps.inverse[i];
    EXPECT_LT((g - Eigen::Matrix2d::Identity()).norm(), 1e-9) << i;
    EXPECT_LT((maps.forward[i] * maps.inverse[i] - Eigen::Matrix2d::Identity()).norm(), 1e-9);
    EXPECT_LT((maps.forward[i] * maps.normals[i]).norm(), 1e-9) << i;
    // v is the height: d x / d v = (0, 0, 1) everywhere.
    EXPECT_LT((maps.inverse[i].col(1) - Eigen::Vector3d::UnitZ()).norm(), 1e-9) << i;
  }
  // The middle column is symmetric: its interior vertices have the radial normal.
  for (int row : {1, 2}) {
    const int64_t i = CylinderPatch::Index(CylinderPatch::kMiddleColumn, row);
    EXPECT_LT((maps.normals[i] - Eigen::Vector3d::UnitX()).norm(), 1e-9);
    EXPECT_LT((maps.inverse[i].col(0) - Eigen::Vector3d::UnitY()).norm(), 1e-9);
  }
}

TEST(VertexNormals, FollowTheWindingAndAreNaNOffTheMesh) {
  mesh::PolyData m = testing::PlaneGrid(2, 2);
  m.points.emplace_back(9.f, 9.f, 9.f);  // no triangle
  const std::vector<Eigen::Vector3d> n = VertexNormals(m);
  for (size_t i = 0; i + 1 < n.size(); ++i)
    EXPECT_LT((n[i] - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_TRUE(std::isnan(n.back().x()));
}

}  // namespace
}  // namespace clearflow::reform
