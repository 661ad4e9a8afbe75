#include "common/reform/tensor_lines.h"

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "tests/unit/reform/map_jacobian_test_meshes.h"

namespace clearflow::reform {
namespace {

// A 10 x 10 square in 20 x 20 cells.
mesh::PolyData Square() { return testing::PlaneGrid(20, 20, 0.5f); }

std::vector<Eigen::Matrix2d> Constant(const mesh::PolyData& m, const Eigen::Matrix2d& g) {
  return std::vector<Eigen::Matrix2d>(m.points.size(), g);
}

Eigen::Vector2d Uv(const mesh::PolyData& lines, int64_t i) {
  return lines.points[size_t(i)].head<2>().cast<double>();
}

// Every polyline: successive segments turn by less than 90 degrees (no zig-zag).
void ExpectNoZigZag(const mesh::PolyData& lines) {
  for (int64_t l = 0; l < lines.NumLines(); ++l)
    for (int64_t k = lines.line_offsets[l] + 2; k < lines.line_offsets[l + 1]; ++k) {
      const Eigen::Vector2d a =
          Uv(lines, lines.line_connectivity[k - 1]) - Uv(lines, lines.line_connectivity[k - 2]);
      const Eigen::Vector2d b =
          Uv(lines, lines.line_connectivity[k]) - Uv(lines, lines.line_connectivity[k - 1]);
      EXPECT_GT(a.dot(b), 0) << "line " << l << " at " << k;
    }
}

TEST(MetricTensorLines, DiagonalMetricGivesStraightLinesAlongE0) {
  const mesh::PolyData square = Square();
  const absl::StatusOr<mesh::PolyData> lines =
      MetricTensorLines(square, Constant(square, Eigen::Vector2d(4, 1).asDiagonal()), 12);
  ASSERT_TRUE(lines.ok()) << lines.status();
  ASSERT_EQ(lines->NumLines(), 12);  // every seed is anisotropic and inside
  const mesh::DataArray* sqrt_l0 = lines->FindPointArray("sqrt_eigenvalue");
  const mesh::DataArray* id = lines->FindPointArray("line_id");
  ASSERT_TRUE(sqrt_l0 && id);
  for (int64_t l = 0; l < lines->NumLines(); ++l) {
    const int64_t first = lines->line_connectivity[lines->line_offsets[l]];
    const int64_t last = lines->line_connectivity[lines->line_offsets[l + 1] - 1];
    for (int64_t k = lines->line_offsets[l]; k < lines->line_offsets[l + 1]; ++k) {
      const int64_t p = lines->line_connectivity[k];
      EXPECT_NEAR(lines->points[p].y(), lines->points[first].y(), 1e-5);  // horizontal
      EXPECT_FLOAT_EQ(sqrt_l0->values[p], 2.f);
      EXPECT_EQ(id->values[p], float(l));
    }
    // Both directions run to the boundary (within the last halved step, h / 16).
    const double lo = std::min(lines->points[first].x(), lines->points[last].x());
    const double hi = std::max(lines->points[first].x(), lines->points[last].x());
    EXPECT_LT(lo, 0.02);
    EXPECT_GT(hi, 10 - 0.02);
  }
  ExpectNoZigZag(*lines);
}

TEST(MetricTensorLines, RotatedMetricGivesLinesAlongItsMajorAxis) {
  const mesh::PolyData square = Square();
  const double a = 30 * std::numbers::pi / 180;
  const Eigen::Vector2d e0(std::cos(a), std::sin(a)), e1(-e0.y(), e0.x());
  const Eigen::Matrix2d g = 3 * e0 * e0.transpose() + 0.5 * e1 * e1.transpose();
  const absl::StatusOr<mesh::PolyData> lines = MetricTensorLines(square, Constant(square, g), 8);
  ASSERT_TRUE(lines.ok()) << lines.status();
  ASSERT_EQ(lines->NumLines(), 8);
  for (int64_t l = 0; l < lines->NumLines(); ++l) {
    const Eigen::Vector2d p0 = Uv(*lines, lines->line_connectivity[lines->line_offsets[l]]);
    for (int64_t k = lines->line_offsets[l]; k < lines->line_offsets[l + 1]; ++k) {
      const Eigen::Vector2d d = Uv(*lines, lines->line_connectivity[k]) - p0;
      EXPECT_NEAR(d.x() * e0.y() - d.y() * e0.x(), 0, 1e-5);  // d parallel to e0
    }
  }
  ExpectNoZigZag(*lines);
}

TEST(MetricTensorLines, CircularMetricKeepsTheSignAcrossTheVerticalTangent) {
  // e0 is tangent to circles about (5, 5). DecomposeMetric's e0 has e0.x >= 0, which flips
  // where a circle's tangent turns vertical; without sign continuity a line would reverse
  // there and zig-zag.
  const mesh::PolyData square = Square();
  const Eigen::Vector2d centre(5, 5);
  std::vector<Eigen::Matrix2d> g;
  for (const auto& p : square.points) {
    const Eigen::Vector2d r = p.head<2>().cast<double>() - centre;
    const Eigen::Vector2d t =
        r.norm() > 0 ? Eigen::Vector2d(-r.y(), r.x()).normalized() : Eigen::Vector2d::Zero();
    g.push_back(Eigen::Matrix2d::Identity() + 3 * t * t.transpose());
  }
  TensorLineParams params;
  params.max_length = 12;
  const absl::StatusOr<mesh::PolyData> lines = MetricTensorLines(square, g, 10, params);
  ASSERT_TRUE(lines.ok()) << lines.status();
  ASSERT_GT(lines->NumLines(), 5);
  ExpectNoZigZag(*lines);
  int crossing_vertical = 0;
  for (int64_t l = 0; l < lines->NumLines(); ++l) {
    const int64_t begin = lines->line_offsets[l], end = lines->line_offsets[l + 1];
    const double r0 = (Uv(*lines, lines->line_connectivity[begin]) - centre).norm();
    bool below = false, above = false;
    for (int64_t k = begin; k < end; ++k) {
      const Eigen::Vector2d p = Uv(*lines, lines->line_connectivity[k]);
      // Linear interpolation of t t^T across a cell bends the line a little off the circle.
      EXPECT_NEAR((p - centre).norm(), r0, 0.05 * r0 + 0.05) << "line " << l;
      below = below || p.y() < centre.y() - 0.1;
      above = above || p.y() > centre.y() + 0.1;
    }
    crossing_vertical += below && above;  // passed a side of the circle, where t is vertical
  }
  EXPECT_GT(crossing_vertical, 0);
  // max_length bounds each direction.
  for (int64_t l = 0; l < lines->NumLines(); ++l) {
    double length = 0;
    for (int64_t k = lines->line_offsets[l] + 1; k < lines->line_offsets[l + 1]; ++k)
      length +=
          (Uv(*lines, lines->line_connectivity[k]) - Uv(*lines, lines->line_connectivity[k - 1]))
              .norm();
    EXPECT_LE(length, 2 * params.max_length + 1e-3);
  }
}

TEST(MetricTensorLines, IsotropicMetricHasNoLinesAndSeedsAreDeterministic) {
  const mesh::PolyData square = Square();
  const absl::StatusOr<mesh::PolyData> none =
      MetricTensorLines(square, Constant(square, Eigen::Matrix2d::Identity()), 20);
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none->NumLines(), 0);
  EXPECT_TRUE(none->points.empty());

  const std::vector<Eigen::Matrix2d> g = Constant(square, Eigen::Vector2d(1, 2).asDiagonal());
  const absl::StatusOr<mesh::PolyData> a = MetricTensorLines(square, g, 7);
  const absl::StatusOr<mesh::PolyData> b = MetricTensorLines(square, g, 7);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->points, b->points);
  EXPECT_EQ(a->line_offsets, b->line_offsets);
  const absl::StatusOr<mesh::PolyData> zero = MetricTensorLines(square, g, 0);
  ASSERT_TRUE(zero.ok());
  EXPECT_EQ(zero->NumLines(), 0);
}

TEST(MetricTensorLines, ValidatesItsArguments) {
  const mesh::PolyData square = Square();
  const std::vector<Eigen::Matrix2d> g = Constant(square, Eigen::Vector2d(1, 2).asDiagonal());
  for (int n : {-1, 10001}) {
    const absl::StatusOr<mesh::PolyData> r = MetricTensorLines(square, g, n);
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find("tensor_lines"), std::string::npos) << r.status();
    EXPECT_NE(r.status().message().find("10000"), std::string::npos) << r.status();
  }
  const std::vector<Eigen::Matrix2d> short_g(g.begin(), g.end() - 1);
  EXPECT_EQ(MetricTensorLines(square, short_g, 3).status().code(),
            absl::StatusCode::kInvalidArgument);
  TensorLineParams bad;
  bad.step_fraction = 0;
  EXPECT_EQ(MetricTensorLines(square, g, 3, bad).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace clearflow::reform
