#include "common/seeding/tensor_line.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

namespace clearflow::seeding {
namespace {

SeedingPlane Plane(int size, double half_side) {
  SeedingPlane plane;
  plane.size = size;
  plane.half_side = half_side;
  return plane;
}

// A field with the tensor tensor_of(uv) at every node, all valid (TensorAt only reads the plane,
// the tensors and the valid flags).
SimilarityField FieldOf(const SeedingPlane& plane,
                        const std::function<Eigen::Matrix2d(const Eigen::Vector2d&)>& tensor_of) {
  SimilarityField field;
  field.plane = plane;
  field.tensor.resize(size_t(plane.NumNodes()));
  field.valid.assign(size_t(plane.NumNodes()), 1);
  for (int j = 0; j < plane.size; ++j)
    for (int i = 0; i < plane.size; ++i)
      field.tensor[size_t(plane.Index(i, j))] = tensor_of(plane.NodeUv(i, j));
  return field;
}

// lambda_max along angle `theta`, lambda_min across it.
Eigen::Matrix2d Rotated(double theta, double lambda_min, double lambda_max) {
  const Eigen::Vector2d e_max(std::cos(theta), std::sin(theta)), e_min(-e_max.y(), e_max.x());
  return lambda_max * e_max * e_max.transpose() + lambda_min * e_min * e_min.transpose();
}

double DistanceFromLine(const Eigen::Vector2d& p, const Eigen::Vector2d& origin,
                        const Eigen::Vector2d& direction) {
  const Eigen::Vector2d d = p - origin;
  return std::abs(d.x() * direction.y() - d.y() * direction.x());
}

TEST(TensorLine, ConstantFieldGivesAStraightLineOfTwiceTheHalfLength) {
  const double theta = 0.5;
  const SimilarityField field =
      FieldOf(Plane(11, 2.0), [&](const Eigen::Vector2d&) { return Rotated(theta, 1.0, 4.0); });
  const Eigen::Vector2d start(0.1, -0.05);
  for (Eigenvector which : {Eigenvector::kMin, Eigenvector::kMax}) {
    TensorLineParams params;
    params.eigenvector = which;
    params.half_length = 0.75;
    absl::StatusOr<TensorLine> line = TraceTensorLine(field, start, params);
    ASSERT_TRUE(line.ok()) << line.status();
    const Eigen::Vector2d e = which == Eigenvector::kMax
                                  ? Eigen::Vector2d(std::cos(theta), std::sin(theta))
                                  : Eigen::Vector2d(-std::sin(theta), std::cos(theta));
    EXPECT_EQ(line->backward_end, TensorLineEnd::kLength);
    EXPECT_EQ(line->forward_end, TensorLineEnd::kLength);
    EXPECT_NEAR(line->length, 1.5, 1e-12);
    EXPECT_EQ(line->points[size_t(line->start_index)], start);
    ASSERT_EQ(line->points.size(), line->metric_length.size());
    for (const Eigen::Vector2d& p : line->points) EXPECT_LE(DistanceFromLine(p, start, e), 1e-12);
    EXPECT_NEAR((line->points.back() - line->points.front()).norm(), 1.5, 1e-12);
    EXPECT_NEAR(std::abs((line->points.back() - line->points.front()).normalized().dot(e)), 1,
                1e-12);
    // Default step: a quarter of the spacing (0.4): 0.75 / 0.1 -> 8 steps each way.
    EXPECT_EQ(line->points.size(), size_t(2 * 8 + 1));
    // The dissimilarity travelled: sqrt(lambda) per unit length, cumulative from points[0].
    const double rate = std::sqrt(which == Eigenvector::kMax ? 4.0 : 1.0);
    EXPECT_EQ(line->metric_length.front(), 0);
    EXPECT_NEAR(line->metric_length.back(), rate * 1.5, 1e-12);
    EXPECT_NEAR(line->metric_length[size_t(line->start_index)], rate * 0.75, 1e-12);
    for (size_t i = 1; i < line->points.size(); ++i)
      EXPECT_NEAR(line->metric_length[i] - line->metric_length[i - 1],
                  rate * (line->points[i] - line->points[i - 1]).norm(), 1e-12);
  }
}

TEST(TensorLine, KeepsItsSenseWhereTheEigenvectorSignAlternates) {
  // e_max is nearly vertical and tilts left and right from one lattice row to the next, so
  // DecomposeTensor (e_max.x >= 0) returns it pointing up on one row and down on the next.
  const SeedingPlane plane = Plane(21, 1.0);
  const SimilarityField field = FieldOf(plane, [&](const Eigen::Vector2d& uv) {
    const int row = int(std::lround((uv.y() + 1.0) / plane.Spacing()));
    const double b = row % 2 ? 0.05 : -0.05;
    Eigen::Matrix2d t;
    t << 1, b, b, 4;
    return t;
  });
  int ups = 0, downs = 0;
  for (int j = 0; j < plane.size; ++j) {
    if (DecomposeTensor(field.tensor[size_t(plane.Index(3, j))]).e_max.y() > 0)
      ++ups;
    else
      ++downs;
  }
  ASSERT_GT(ups, 5);
  ASSERT_GT(downs, 5);
  TensorLineParams params;
  params.eigenvector = Eigenvector::kMax;
  params.half_length = 10;
  absl::StatusOr<TensorLine> line = TraceTensorLine(field, {0.03, 0.01}, params);
  ASSERT_TRUE(line.ok());
  EXPECT_EQ(line->backward_end, TensorLineEnd::kEdge);
  EXPECT_EQ(line->forward_end, TensorLineEnd::kEdge);
  // From one end to the other v moves one way only, edge to edge.
  const double sense = line->points.back().y() > line->points.front().y() ? 1 : -1;
  for (size_t i = 1; i < line->points.size(); ++i)
    EXPECT_GT(sense * (line->points[i].y() - line->points[i - 1].y()), 0) << i;
  EXPECT_EQ(std::abs(line->points.front().y()), 1.0);
  EXPECT_EQ(std::abs(line->points.back().y()), 1.0);
  EXPECT_GT(line->length, 2.0);
  EXPECT_LT(line->length, 2.01);
}

TEST(TensorLine, StopsExactlyOnTheEdge) {
  const double theta = 0.3;
  const SimilarityField field =
      FieldOf(Plane(9, 1.0), [&](const Eigen::Vector2d&) { return Rotated(theta, 0.5, 3.0); });
  const Eigen::Vector2d start(0.2, 0.1), e(std::cos(theta), std::sin(theta));
  TensorLineParams params;
  params.eigenvector = Eigenvector::kMax;
  params.half_length = 5;
  params.step = 0.07;
  absl::StatusOr<TensorLine> line = TraceTensorLine(field, start, params);
  ASSERT_TRUE(line.ok());
  EXPECT_EQ(line->forward_end, TensorLineEnd::kEdge);
  EXPECT_EQ(line->backward_end, TensorLineEnd::kEdge);
  // Forward it leaves through u = 1 (tan 0.3 * 0.8 < 0.9), backward through u = -1.
  EXPECT_EQ(line->points.back().x(), 1.0);
  EXPECT_EQ(line->points.front().x(), -1.0);
  EXPECT_LE(DistanceFromLine(line->points.back(), start, e), 1e-12);
  EXPECT_LE(DistanceFromLine(line->points.front(), start, e), 1e-12);
  EXPECT_NEAR(line->length, 2.0 / std::cos(theta), 1e-12);
  EXPECT_NEAR(line->metric_length.back(), std::sqrt(3.0) * line->length, 1e-12);
  for (const Eigen::Vector2d& p : line->points) EXPECT_TRUE(field.plane.Contains(p));
}

TEST(TensorLine, StopsAtADegenerateRegion) {
  // Anisotropic diag(4, 1) for u <= 0, isotropic 2 I from u >= 0.5: the anisotropy falls to
  // zero across the cell between, and the line along e_max = (1, 0) stops inside that cell.
  const SeedingPlane plane = Plane(9, 2.0);  // nodes every 0.5
  const SimilarityField field = FieldOf(plane, [](const Eigen::Vector2d& uv) {
    return uv.x() <= 0 ? Eigen::Matrix2d(Eigen::Vector2d(4, 1).asDiagonal())
                       : Eigen::Matrix2d(2 * Eigen::Matrix2d::Identity());
  });
  TensorLineParams params;
  params.eigenvector = Eigenvector::kMax;
  params.half_length = 10;
  params.step = 0.01;
  absl::StatusOr<TensorLine> line = TraceTensorLine(field, {-1.0, 0.3}, params);
  ASSERT_TRUE(line.ok());
  EXPECT_EQ(line->forward_end, TensorLineEnd::kDegenerate);
  EXPECT_EQ(line->backward_end, TensorLineEnd::kEdge);
  const double stop = line->points.back().x();
  EXPECT_GT(stop, 0.0);
  EXPECT_LT(stop, 0.5);
  // It went until the anisotropy fell below 1e-3 (within one step): tensor
  // (1 - s) diag(4, 1) + s 2I = diag(4 - 2s, 1 + s), anisotropy (3 - 3s) / (5 - s).
  const double s_limit = (3 - 5e-3) / (3 - 1e-3);  // anisotropy = 1e-3
  EXPECT_NEAR(stop, 0.5 * s_limit, 0.01 + 1e-12);
  // And starting in the isotropic region gives the start alone.
  absl::StatusOr<TensorLine> iso = TraceTensorLine(field, {1.5, 0}, params);
  ASSERT_TRUE(iso.ok());
  EXPECT_EQ(iso->points.size(), 1u);
  EXPECT_EQ(iso->forward_end, TensorLineEnd::kDegenerate);
  EXPECT_EQ(iso->backward_end, TensorLineEnd::kDegenerate);
  EXPECT_EQ(iso->length, 0);
}

TEST(TensorLine, StopsBeforeACellWithAMissingNode) {
  const SeedingPlane plane = Plane(9, 2.0);
  SimilarityField field =
      FieldOf(plane, [](const Eigen::Vector2d&) { return Rotated(0, 1.0, 5.0); });
  field.valid[size_t(plane.Index(6, 4))] = 0;  // u = 1, v = 0
  TensorLineParams params;
  params.eigenvector = Eigenvector::kMax;
  params.half_length = 10;
  absl::StatusOr<TensorLine> line = TraceTensorLine(field, {0.0, 0.2}, params);
  ASSERT_TRUE(line.ok());
  EXPECT_EQ(line->forward_end, TensorLineEnd::kInvalid);
  EXPECT_EQ(line->backward_end, TensorLineEnd::kEdge);
  EXPECT_LE(line->points.back().x(), 0.5);  // the cells from u = 0.5 touch the missing node
  EXPECT_GT(line->points.back().x(), 0.5 - 0.125 - 1e-12);
}

TEST(TensorLine, StopsAfterMaxSteps) {
  const SimilarityField field =
      FieldOf(Plane(5, 1.0), [](const Eigen::Vector2d&) { return Rotated(1.0, 1.0, 2.0); });
  TensorLineParams params;
  params.half_length = 1;
  params.step = 0.01;
  params.max_steps = 3;
  absl::StatusOr<TensorLine> line = TraceTensorLine(field, {0, 0}, params);
  ASSERT_TRUE(line.ok());
  EXPECT_EQ(line->forward_end, TensorLineEnd::kSteps);
  EXPECT_EQ(line->backward_end, TensorLineEnd::kSteps);
  EXPECT_EQ(line->points.size(), 7u);
  EXPECT_EQ(line->start_index, 3);
  EXPECT_NEAR(line->length, 0.06, 1e-15);
}

TEST(TensorLine, NamesItsEnds) {
  EXPECT_EQ(TensorLineEndName(TensorLineEnd::kEdge), "edge");
  EXPECT_EQ(TensorLineEndName(TensorLineEnd::kInvalid), "invalid");
  EXPECT_EQ(TensorLineEndName(TensorLineEnd::kDegenerate), "degenerate");
  EXPECT_EQ(TensorLineEndName(TensorLineEnd::kLength), "length");
  EXPECT_EQ(TensorLineEndName(TensorLineEnd::kSteps), "steps");
}

TEST(TensorLine, RejectsInvalidParameters) {
  const SimilarityField field =
      FieldOf(Plane(5, 1.0), [](const Eigen::Vector2d&) { return Rotated(1.0, 1.0, 2.0); });
  auto message = [&](const TensorLineParams& p, const Eigen::Vector2d& start) {
    absl::StatusOr<TensorLine> line = TraceTensorLine(field, start, p);
    EXPECT_EQ(line.status().code(), absl::StatusCode::kInvalidArgument);
    return std::string(line.status().message());
  };
  TensorLineParams p;
  EXPECT_NE(message(p, {0, 0}).find("half_length"), std::string::npos);
  p.half_length = 1;
  p.step = -1;
  EXPECT_NE(message(p, {0, 0}).find("step"), std::string::npos);
  p.step = 0;
  p.degenerate_anisotropy = 1;
  EXPECT_NE(message(p, {0, 0}).find("degenerate_anisotropy"), std::string::npos);
  p.degenerate_anisotropy = 1e-3;
  p.max_steps = 0;
  EXPECT_NE(message(p, {0, 0}).find("max_steps"), std::string::npos);
  p.max_steps = 10;
  EXPECT_NE(message(p, {1.5, 0}).find("start"), std::string::npos);
  EXPECT_NE(message(p, {std::nan(""), 0}).find("start"), std::string::npos);
}

}  // namespace
}  // namespace clearflow::seeding
