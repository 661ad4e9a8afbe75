#include "common/reform/metric_tensor.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "tests/unit/reform/map_jacobian_test_meshes.h"

namespace clearflow::reform {
namespace {

using testing::Rotation;


TEST(DecomposeMetric, SortsEigenvaluesAndFixesTheEigenvectorSign) {
  const MetricEigen d = DecomposeMetric(Eigen::Vector2d(1, 4).asDiagonal());
  EXPECT_DOUBLE_EQ(d.lambda0, 4);
  EXPECT_DOUBLE_EQ(d.lambda1, 1);
  EXPECT_NEAR(d.e0.x(), 0, 1e-15);
  EXPECT_DOUBLE_EQ(d.e0.y(), 1);  // vertical: (0, +1), not (0, -1)
  EXPECT_NEAR(d.e1.x(), -1, 1e-15);
  EXPECT_DOUBLE_EQ(d.area_change, 2);
  Eigen::Matrix2d negative_zero;
  negative_zero << 1, -0.0, -0.0, 4;  // as a product of maps can give
  EXPECT_DOUBLE_EQ(DecomposeMetric(negative_zero).e0.y(), 1);

  for (double deg : {-80.0, -30.0, 0.0, 25.0, 60.0, 89.0}) {
    const Eigen::Matrix2d r = Rotation(deg);
    const Eigen::Matrix2d g = r * Eigen::Vector2d(9, 0.25).asDiagonal() * r.transpose();
    const MetricEigen m = DecomposeMetric(g);
    EXPECT_NEAR(m.lambda0, 9, 1e-12);
    EXPECT_NEAR(m.lambda1, 0.25, 1e-12);
    EXPECT_LT((m.e0 - r.col(0)).norm(), 1e-12) << deg;  // |deg| < 90: e0.x > 0 already
    EXPECT_LT((g * m.e1 - 0.25 * m.e1).norm(), 1e-12);
    EXPECT_NEAR(m.e0.dot(m.e1), 0, 1e-15);
    EXPECT_NEAR(m.area_change, 1.5, 1e-12);
  }
}

TEST(MetricPerPoint, UniformScalingByTwoGivesAQuarter) {
  // Eq. 4.1 uses dx / dxbar: a layout that doubles lengths has g = I / 4, and
  // dA = dAbar sqrt(l0 l1) = dAbar / 4.
  const mesh::PolyData plane = testing::PlaneGrid(3, 2);
  const std::vector<Eigen::Vector2d> uv = testing::PlaneUv(plane, 2 * Eigen::Matrix2d::Identity());
  const std::vector<Eigen::Matrix2d> g = MetricPerPoint(ComputePointMaps(plane, uv));
  ASSERT_EQ(g.size(), plane.points.size());
  for (const Eigen::Matrix2d& gi : g) {
    EXPECT_LT((gi - 0.25 * Eigen::Matrix2d::Identity()).norm(), 1e-12);
    const MetricEigen m = DecomposeMetric(gi);
    EXPECT_NEAR(m.lambda0, 0.25, 1e-12);
    EXPECT_NEAR(m.lambda1, 0.25, 1e-12);
    EXPECT_NEAR(m.area_change, 0.25, 1e-12);
  }
}

TEST(MetricPerPoint, AnisotropicAffineLayoutHasTheExpectedAxes) {
  // uv = R(30) diag(3, 1) xy stretches the x direction 3 times: g = (A A^T)^-1 =
  // R diag(1/9, 1) R^T, so the major axis (l0 = 1: unit uv steps cover unit 3D length) is
  // R (0, 1), the minor one (l1 = 1/9) R (1, 0), and the area shrinks to 1/3.
  const mesh::PolyData plane = testing::PlaneGrid(3, 3);
  const Eigen::Matrix2d r = Rotation(30);
  const Eigen::Matrix2d a = r * Eigen::Vector2d(3, 1).asDiagonal();
  const std::vector<Eigen::Matrix2d> g =
      MetricPerPoint(ComputePointMaps(plane, testing::PlaneUv(plane, a)));
  for (const Eigen::Matrix2d& gi : g) {
    const MetricEigen m = DecomposeMetric(gi);
    EXPECT_NEAR(m.lambda0, 1, 1e-12);
    EXPECT_NEAR(m.lambda1, 1.0 / 9, 1e-12);
    EXPECT_NEAR(std::abs(m.e0.dot(r.col(1))), 1, 1e-12);
    EXPECT_NEAR(std::abs(m.e1.dot(r.col(0))), 1, 1e-12);
    EXPECT_NEAR(m.area_change, 1.0 / 3, 1e-12);
  }
}

TEST(MetricPerPoint, InvalidPointsGetNaN) {
  mesh::PolyData m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {4, 4, 0}};
  m.triangles = {{0, 1, 2}};
  const std::vector<Eigen::Vector2d> uv = {{0, 0}, {1, 0}, {0, 1}, {4, 4}};
  const std::vector<Eigen::Matrix2d> g = MetricPerPoint(ComputePointMaps(m, uv));
  EXPECT_LT((g[0] - Eigen::Matrix2d::Identity()).norm(), 1e-12);
  EXPECT_TRUE(std::isnan(g[3](0, 0)));
  EXPECT_TRUE(std::isnan(DecomposeMetric(g[3]).area_change));
}

}  // namespace
}  // namespace clearflow::reform
