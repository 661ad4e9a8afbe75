#include "common/seeding/similarity_tensor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "Eigen/Eigenvalues"
#include "Eigen/Geometry"

namespace clearflow::seeding {
namespace {

SeedingPlane Plane(int size, double half_side) {
  SeedingPlane plane;
  plane.size = size;
  plane.half_side = half_side;
  plane.centre = {1, 2, 3};
  plane.axis_u = Eigen::Vector3d(1, 1, 0).normalized();
  plane.axis_v = Eigen::Vector3d(0, 0, 1);
  plane.normal = plane.axis_u.cross(plane.axis_v);
  return plane;
}

// Embedding rows of the linear map X = A (u, v) + b for the nodes that are not in `missing`,
// compacted (the embedding has rows only for existing curves, as MDS of the valid ones has).
struct LinearCase {
  Eigen::MatrixXd embedding;
  std::vector<int64_t> node_row;
};
LinearCase Linear(const SeedingPlane& plane, const Eigen::MatrixXd& a,
                  const std::vector<int64_t>& missing) {
  LinearCase out;
  out.node_row.assign(size_t(plane.NumNodes()), -1);
  std::vector<Eigen::VectorXd> rows;
  for (int j = 0; j < plane.size; ++j)
    for (int i = 0; i < plane.size; ++i) {
      const int64_t n = plane.Index(i, j);
      if (std::find(missing.begin(), missing.end(), n) != missing.end()) continue;
      out.node_row[size_t(n)] = int64_t(rows.size());
      rows.push_back(a * plane.NodeUv(i, j) + Eigen::VectorXd::Constant(a.rows(), 0.25));
    }
  out.embedding.resize(int64_t(rows.size()), a.rows());
  for (size_t r = 0; r < rows.size(); ++r) out.embedding.row(int64_t(r)) = rows[r].transpose();
  return out;
}

TEST(SimilarityField, LinearMapHasTheConstantTensorATransposeA) {
  const SeedingPlane plane = Plane(9, 2.0);
  Eigen::MatrixXd a(5, 2);
  a << 1, 2, -0.5, 0.3, 0.7, -1.1, 0, 0.4, 2, 0.1;
  const Eigen::Matrix2d expected = a.transpose() * a;
  // Missing nodes: a corner, an edge node, and an interior one with an interior neighbour, so
  // that one-sided differences are used next to them.
  const std::vector<int64_t> missing = {plane.Index(0, 0), plane.Index(4, 0), plane.Index(4, 4),
                                        plane.Index(5, 4), plane.Index(8, 6)};
  const LinearCase lin = Linear(plane, a, missing);
  absl::StatusOr<SimilarityField> field =
      ComputeSimilarityField(plane, lin.embedding, lin.node_row);
  ASSERT_TRUE(field.ok()) << field.status();
  int valid = 0;
  for (int64_t n = 0; n < plane.NumNodes(); ++n) {
    const bool is_missing = std::find(missing.begin(), missing.end(), n) != missing.end();
    EXPECT_EQ(field->valid[size_t(n)], is_missing ? 0 : 1) << n;
    if (is_missing) {
      EXPECT_EQ(field->tensor[size_t(n)], Eigen::Matrix2d::Zero());
      continue;
    }
    ++valid;
    EXPECT_LE((field->tensor[size_t(n)] - expected).cwiseAbs().maxCoeff(), 1e-12) << n;
  }
  EXPECT_EQ(valid, plane.NumNodes() - int64_t(missing.size()));
  // The eigen-decomposition of A^T A, everywhere.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> ref(expected);
  for (int64_t n = 0; n < plane.NumNodes(); ++n) {
    if (!field->valid[size_t(n)]) continue;
    EXPECT_NEAR(field->lambda_min[size_t(n)], ref.eigenvalues()[0], 1e-12);
    EXPECT_NEAR(field->lambda_max[size_t(n)], ref.eigenvalues()[1], 1e-12);
    EXPECT_NEAR(std::abs(field->e_min[size_t(n)].dot(ref.eigenvectors().col(0))), 1, 1e-12);
    EXPECT_NEAR(std::abs(field->e_max[size_t(n)].dot(ref.eigenvectors().col(1))), 1, 1e-12);
  }
  // Between nodes too, where all four corners exist.
  const std::optional<Eigen::Matrix2d> mid = TensorAt(*field, {0.3, -0.77});
  ASSERT_TRUE(mid.has_value());
  EXPECT_LE((*mid - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SimilarityField, NodeWithoutNeighboursAlongAnAxisIsInvalid) {
  const SeedingPlane plane = Plane(5, 1.0);
  Eigen::MatrixXd a(2, 2);
  a << 1, 0, 0, 3;
  // Node (2, 2) keeps its u neighbours but loses both v neighbours.
  const LinearCase lin = Linear(plane, a, {plane.Index(2, 1), plane.Index(2, 3)});
  absl::StatusOr<SimilarityField> field =
      ComputeSimilarityField(plane, lin.embedding, lin.node_row);
  ASSERT_TRUE(field.ok());
  EXPECT_EQ(field->valid[size_t(plane.Index(2, 2))], 0);
  EXPECT_EQ(field->valid[size_t(plane.Index(1, 2))], 1);
  // Every cell around (2, 2) has an invalid corner.
  EXPECT_FALSE(TensorAt(*field, plane.NodeUv(2, 2) + Eigen::Vector2d(0.1, 0.1)).has_value());
  EXPECT_FALSE(TensorAt(*field, plane.NodeUv(2, 2) - Eigen::Vector2d(0.1, 0.1)).has_value());
  EXPECT_TRUE(TensorAt(*field, plane.NodeUv(0, 0) + Eigen::Vector2d(0.1, 0.1)).has_value());
}

TEST(SimilarityField, DecompositionOrdersAndSignsTheEigenpairs) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, 3, 2> j;
    for (int r = 0; r < 3; ++r) j.row(r) << normal(rng), normal(rng);
    const Eigen::Matrix2d t = j.transpose() * j;
    const TensorEigen eig = DecomposeTensor(t);
    EXPECT_LE(eig.lambda_min, eig.lambda_max);
    EXPECT_NEAR(eig.e_min.norm(), 1, 1e-14);
    EXPECT_NEAR(eig.e_max.norm(), 1, 1e-14);
    EXPECT_GE(eig.e_max.x(), 0);
    EXPECT_NEAR(eig.e_min.dot(eig.e_max), 0, 1e-14);
    const double scale = t.norm();
    EXPECT_LE((t * eig.e_min - eig.lambda_min * eig.e_min).norm(), 1e-12 * scale);
    EXPECT_LE((t * eig.e_max - eig.lambda_max * eig.e_max).norm(), 1e-12 * scale);
  }
  const TensorEigen iso = DecomposeTensor(2 * Eigen::Matrix2d::Identity());
  EXPECT_EQ(iso.lambda_min, 2);
  EXPECT_EQ(iso.lambda_max, 2);
  EXPECT_EQ(iso.e_max, Eigen::Vector2d::UnitX());
  EXPECT_EQ(iso.e_min, Eigen::Vector2d::UnitY());
}

TEST(SimilarityField, TensorAtInterpolatesComponentsBilinearly) {
  const SeedingPlane plane = Plane(3, 1.0);  // nodes at -1, 0, 1
  SimilarityField field;
  field.plane = plane;
  field.tensor.resize(9);
  field.valid.assign(9, 1);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      Eigen::Matrix2d t;
      t << 1 + i, 0.5 * j, 0.5 * j, 2 + i * j;
      field.tensor[size_t(plane.Index(i, j))] = t;
    }
  const std::optional<Eigen::Matrix2d> t = TensorAt(field, {-0.25, 0.5});  // s = 0.75, t = 0.5
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR((*t)(0, 0), 1.75, 1e-15);
  EXPECT_NEAR((*t)(0, 1), 0.75, 1e-15);
  EXPECT_NEAR((*t)(1, 1), 2 + 0.75 * 1.5, 1e-15);
  // Nodes and the upper edges give the node values.
  EXPECT_EQ(*TensorAt(field, {1.0, 1.0}), field.tensor[8]);
  EXPECT_EQ(*TensorAt(field, {0.0, 0.0}), field.tensor[4]);
  EXPECT_FALSE(TensorAt(field, {1.0 + 1e-12, 0.0}).has_value());
  EXPECT_FALSE(TensorAt(field, {0.0, -1.5}).has_value());
  EXPECT_FALSE(TensorAt(field, {std::nan(""), 0.0}).has_value());
}

TEST(SimilarityField, PlaneToPolyDataHasTheArraysAndSkipsCellsWithMissingCorners) {
  const SeedingPlane plane = Plane(4, 1.5);
  Eigen::MatrixXd a(3, 2);
  a << 1, 0, 0, 2, 0.5, 0.5;
  const LinearCase lin = Linear(plane, a, {plane.Index(0, 0)});
  absl::StatusOr<SimilarityField> field =
      ComputeSimilarityField(plane, lin.embedding, lin.node_row);
  ASSERT_TRUE(field.ok());
  const mesh::PolyData poly = PlaneToPolyData(plane, *field);
  ASSERT_EQ(poly.NumPoints(), 16);
  EXPECT_EQ(poly.triangles.size(), size_t(2 * (9 - 1)));  // the corner cell has a missing node
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      EXPECT_LE((poly.points[size_t(plane.Index(i, j))].cast<double>() - plane.Node(i, j)).norm(),
                1e-6);
  for (const char* name : {"lambda_min", "lambda_max", "valid"}) {
    const mesh::DataArray* array = poly.FindPointArray(name);
    ASSERT_NE(array, nullptr) << name;
    EXPECT_EQ(array->components, 1);
    EXPECT_EQ(array->NumTuples(), 16);
  }
  const mesh::DataArray* e_min = poly.FindPointArray("e_min");
  ASSERT_NE(e_min, nullptr);
  ASSERT_EQ(e_min->components, 3);
  ASSERT_NE(poly.FindPointArray("e_max"), nullptr);
  EXPECT_EQ(poly.FindPointArray("valid")->values[0], 0.f);
  EXPECT_EQ(poly.FindPointArray("valid")->values[5], 1.f);
  // e_min in 3-D lies in the plane: orthogonal to the normal, unit, and maps back to e_min (u, v).
  const Eigen::Vector3d w(e_min->values[15], e_min->values[16], e_min->values[17]);  // node 5
  EXPECT_NEAR(w.dot(plane.normal), 0, 1e-6);
  EXPECT_NEAR(w.norm(), 1, 1e-6);
  EXPECT_NEAR(w.dot(plane.axis_u), field->e_min[5].x(), 1e-6);
  EXPECT_NEAR(w.dot(plane.axis_v), field->e_min[5].y(), 1e-6);
  EXPECT_FLOAT_EQ(poly.FindPointArray("lambda_max")->values[5], float(field->lambda_max[5]));
  // Triangles wind counter-clockwise around the plane's normal.
  const auto& tri = poly.triangles[0];
  const Eigen::Vector3d p0 = poly.points[size_t(tri[0])].cast<double>();
  const Eigen::Vector3d n = (poly.points[size_t(tri[1])].cast<double>() - p0)
                                .cross(poly.points[size_t(tri[2])].cast<double>() - p0);
  EXPECT_GT(n.dot(plane.normal), 0);
}

TEST(SimilarityField, RejectsInvalidInput) {
  const SeedingPlane plane = Plane(3, 1.0);
  const Eigen::MatrixXd embedding = Eigen::MatrixXd::Ones(9, 2);
  std::vector<int64_t> rows(9);
  for (int n = 0; n < 9; ++n) rows[size_t(n)] = n;
  auto message = [&](const Eigen::MatrixXd& e, const std::vector<int64_t>& r) {
    absl::StatusOr<SimilarityField> f = ComputeSimilarityField(plane, e, r);
    EXPECT_EQ(f.status().code(), absl::StatusCode::kInvalidArgument);
    return std::string(f.status().message());
  };
  EXPECT_NE(message(embedding, std::vector<int64_t>(8, 0)).find("node_row"), std::string::npos);
  std::vector<int64_t> bad = rows;
  bad[4] = 9;
  EXPECT_NE(message(embedding, bad).find("node_row[4]"), std::string::npos);
  bad[4] = -2;
  EXPECT_NE(message(embedding, bad).find("node_row[4]"), std::string::npos);
  Eigen::MatrixXd nan = embedding;
  nan(3, 1) = std::nan("");
  EXPECT_NE(message(nan, rows).find("embedding"), std::string::npos);
}

}  // namespace
}  // namespace clearflow::seeding
