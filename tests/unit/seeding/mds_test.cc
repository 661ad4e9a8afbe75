#include "common/seeding/mds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "Eigen/Eigenvalues"

namespace clearflow::seeding {
namespace {

Eigen::MatrixXd RandomPoints(int n, int dim, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  Eigen::MatrixXd p(n, dim);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < dim; ++c) p(i, c) = normal(rng) * (1.0 + c);  // distinct spreads
  return p;
}

// Pairwise Euclidean distances of the rows, exactly symmetric with a zero
// diagonal.
Eigen::MatrixXd Distances(const Eigen::MatrixXd &p) {
  const int64_t n = p.rows();
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (int64_t j = 0; j < n; ++j)
    for (int64_t i = j + 1; i < n; ++i) d(i, j) = d(j, i) = (p.row(i) - p.row(j)).norm();
  return d;
}

double MaxDistanceError(const Eigen::MatrixXd &x, const Eigen::MatrixXd &d) {
  return (Distances(x) - d).cwiseAbs().maxCoeff();
}

Eigen::MatrixXd ReadCsvMatrix(const std::string &path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    rows.emplace_back();
    while (std::getline(ss, cell, ',')) rows.back().push_back(std::stod(cell));
  }
  Eigen::MatrixXd m(int64_t(rows.size()), rows.empty() ? 0 : int64_t(rows[0].size()));
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < rows[i].size(); ++j) m(int64_t(i), int64_t(j)) = rows[i][j];
  return m;
}

// Points of R^dim embed exactly: dim eigenvalues kept, every distance
// reproduced, zero stress.
void ExpectExactEuclidean(int n, int dim, int k) {
  const Eigen::MatrixXd d = Distances(RandomPoints(n, dim, 7 + n + dim));
  absl::StatusOr<MdsResult> mds = ClassicalMds(d, k, 2);
  ASSERT_TRUE(mds.ok()) << mds.status();
  EXPECT_EQ(mds->dimensions, std::min(dim, k));
  EXPECT_EQ(mds->coordinates.rows(), n);
  EXPECT_EQ(mds->coordinates.cols(), mds->dimensions);
  EXPECT_EQ(mds->eigenvalues.size(), mds->dimensions);
  if (dim <= k) {
    EXPECT_LE(MaxDistanceError(mds->coordinates, d), 1e-9 * d.maxCoeff()) << n << " " << dim;
    EXPECT_LT(mds->stress_relative, 1e-10);
    EXPECT_NEAR(mds->captured_fraction, 1.0, 1e-10);
  } else {
    EXPECT_GT(mds->stress_relative, 1e-3);  // a projection: distances shrink
    EXPECT_LT(mds->captured_fraction, 1.0);
  }
  for (int c = 1; c < mds->dimensions; ++c) EXPECT_GE(mds->eigenvalues[c - 1], mds->eigenvalues[c]);
}

TEST(ClassicalMds, EuclideanPointsEmbedExactlyOnTheLanczosPath) {
  ExpectExactEuclidean(300, 3, 5);  // fewer dimensions than asked: 3 kept
  ExpectExactEuclidean(300, 5, 5);
  ExpectExactEuclidean(200, 2, 1);  // a projection onto the main axis
}

TEST(ClassicalMds, EuclideanPointsEmbedExactlyOnTheDensePath) {
  ExpectExactEuclidean(40, 3, 5);
  ExpectExactEuclidean(kMdsDenseMaxSize, 5, 5);
  ExpectExactEuclidean(6, 5, 5);  // n < k + 2: Lanczos could not run
}

TEST(ClassicalMds, ProjectionKeepsTheLeadingAxesOfThePoints) {
  // Points with spreads 1, 2, 3 along x, y, z, embedded in 2 dimensions: the
  // two eigenvalues are those of B itself, and the projection's distances are
  // those of the (z, y) plane up to the sampling's small covariance; compare
  // with the dense decomposition instead.
  const Eigen::MatrixXd d = Distances(RandomPoints(150, 3, 11));
  absl::StatusOr<MdsResult> mds = ClassicalMds(d, 2, 1);
  ASSERT_TRUE(mds.ok());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(DoubleCentre(d));
  const Eigen::VectorXd all = dense.eigenvalues().reverse();
  ASSERT_EQ(mds->dimensions, 2);
  EXPECT_NEAR(mds->eigenvalues[0], all[0], 1e-9 * all[0]);
  EXPECT_NEAR(mds->eigenvalues[1], all[1], 1e-9 * all[0]);
  const Eigen::MatrixXd v = dense.eigenvectors().rightCols(2).rowwise().reverse();
  for (int c = 0; c < 2; ++c) {
    const double cosine =
        std::abs(v.col(c).dot(mds->coordinates.col(c))) / mds->coordinates.col(c).norm();
    EXPECT_NEAR(cosine, 1.0, 1e-9);
  }
}

// The anchor's swiss-roll geodesic matrix (not Euclidean: B has negative
// eigenvalues), n = 200.
TEST(ClassicalMds, MatchesTheAnchorReferenceOnANonEuclideanMatrix) {
  const std::string dir = std::string(CLEARFLOW_SHARED_DIR) + "/anchors/algos/reference/";
  const Eigen::MatrixXd d = ReadCsvMatrix(dir + "mds_n200_D.csv");
  const Eigen::MatrixXd eigenvalues = ReadCsvMatrix(dir + "mds_n200_B_eigenvalues.csv");
  const Eigen::MatrixXd embedded = ReadCsvMatrix(dir + "mds_n200_classical_k3_embD.csv");
  ASSERT_EQ(d.rows(), 200);
  ASSERT_EQ(eigenvalues.rows(), 200);
  ASSERT_EQ(embedded.rows(), 200);
  EXPECT_LT(eigenvalues(199, 0), 0);  // indeed not Euclidean

  absl::StatusOr<MdsResult> mds = ClassicalMds(d, 3, 2);
  ASSERT_TRUE(mds.ok()) << mds.status();
  ASSERT_EQ(mds->dimensions, 3);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(mds->eigenvalues[c], eigenvalues(c, 0), 1e-10 * eigenvalues(0, 0)) << c;
  EXPECT_LE((Distances(mds->coordinates) - embedded).cwiseAbs().maxCoeff(), 1e-9 * d.maxCoeff());
  // Kruskal stress-1 of the anchor (meta.json: kruskal_stress1_classical_k3).
  EXPECT_NEAR(mds->stress_relative, 0.12460743867570012, 1e-9);

  absl::StatusOr<MdsResult> five = ClassicalMds(d, 5, 2);
  ASSERT_TRUE(five.ok());
  for (int c = 0; c < 5; ++c)
    EXPECT_NEAR(five->eigenvalues[c], eigenvalues(c, 0), 1e-10 * eigenvalues(0, 0)) << c;
  // Its first three columns are the k = 3 embedding (same eigenvectors, same
  // signs).
  EXPECT_LE((five->coordinates.leftCols(3) - mds->coordinates).cwiseAbs().maxCoeff(),
            1e-9 * mds->coordinates.cwiseAbs().maxCoeff());
  // The share of B kept grows with k (not the stress: classical MDS does not
  // minimise it, and on this non-Euclidean matrix 5 dimensions have the larger
  // stress-1, 0.148).
  EXPECT_GT(five->captured_fraction, mds->captured_fraction);
  const double b_norm2 = DoubleCentre(d).squaredNorm();
  EXPECT_NEAR(mds->captured_fraction, mds->eigenvalues.squaredNorm() / b_norm2, 1e-12);
}

TEST(ClassicalMds, EigenvaluesMatchTheDenseSolverOfB) {
  // Noisy distances: Euclidean in R^4 plus a symmetric perturbation, so B is
  // indefinite.
  Eigen::MatrixXd d = Distances(RandomPoints(250, 4, 3));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(0, 0.3);
  for (int j = 0; j < d.cols(); ++j)
    for (int i = j + 1; i < d.rows(); ++i) d(i, j) = d(j, i) = d(i, j) + jitter(rng);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(DoubleCentre(d));
  const Eigen::VectorXd all = dense.eigenvalues().reverse();
  EXPECT_LT(all[all.size() - 1], 0);
  for (int k : {1, 4, 7}) {
    absl::StatusOr<MdsResult> mds = ClassicalMds(d, k, 2);
    ASSERT_TRUE(mds.ok());
    ASSERT_EQ(mds->dimensions, k);
    for (int c = 0; c < k; ++c) EXPECT_NEAR(mds->eigenvalues[c], all[c], 1e-10 * all[0]) << k;
    // Each coordinate column is B's eigenvector scaled by sqrt(lambda): B x =
    // lambda x.
    const Eigen::MatrixXd b = DoubleCentre(d);
    for (int c = 0; c < k; ++c) {
      const Eigen::VectorXd x = mds->coordinates.col(c);
      EXPECT_LE((b * x - mds->eigenvalues[c] * x).norm(), 1e-9 * all[0] * x.norm()) << c;
    }
  }
}

TEST(ClassicalMds, ResultDoesNotDependOnTheThreadCount) {
  const Eigen::MatrixXd d = Distances(RandomPoints(400, 6, 21));
  absl::StatusOr<MdsResult> one = ClassicalMds(d, 5, 1);
  ASSERT_TRUE(one.ok());
  for (int threads : {2, 3, 0}) {
    absl::StatusOr<MdsResult> other = ClassicalMds(d, 5, threads);
    ASSERT_TRUE(other.ok());
    EXPECT_EQ(other->coordinates, one->coordinates) << threads;  // bitwise
    EXPECT_EQ(other->eigenvalues, one->eigenvalues);
    EXPECT_EQ(other->stress_relative, one->stress_relative);
  }
}

TEST(ClassicalMds, SignConventionIsDeterministic) {
  const Eigen::MatrixXd d = Distances(RandomPoints(120, 3, 4));
  absl::StatusOr<MdsResult> mds = ClassicalMds(d, 3, 1);
  ASSERT_TRUE(mds.ok());
  for (int c = 0; c < mds->dimensions; ++c) {
    Eigen::Index arg = 0;
    mds->coordinates.col(c).cwiseAbs().maxCoeff(&arg);
    EXPECT_GT(mds->coordinates(arg, c), 0);
    EXPECT_NEAR(mds->coordinates.col(c).sum(), 0,
                1e-9 * mds->coordinates.col(c).norm());  // centred
  }
}

TEST(ClassicalMds, AllZeroDistancesHaveNoDimension) {
  for (int n : {1, 10, 100}) {
    absl::StatusOr<MdsResult> mds = ClassicalMds(Eigen::MatrixXd::Zero(n, n), 5);
    ASSERT_TRUE(mds.ok()) << n;
    EXPECT_EQ(mds->dimensions, 0);
    EXPECT_EQ(mds->coordinates.rows(), n);
    EXPECT_EQ(mds->coordinates.cols(), 0);
    EXPECT_EQ(mds->stress_relative, 0);
  }
}

TEST(ClassicalMds, RejectsInvalidInput) {
  const Eigen::MatrixXd good = Distances(RandomPoints(10, 2, 1));
  auto expect_invalid = [](const Eigen::MatrixXd &d, int k, const std::string &field) {
    absl::StatusOr<MdsResult> mds = ClassicalMds(d, k);
    ASSERT_FALSE(mds.ok());
    EXPECT_EQ(mds.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(mds.status().message().find(field), std::string::npos) << mds.status();
  };
  expect_invalid(good, 0, "k");
  expect_invalid(good, kMaxMdsDimensions + 1, "k");
  expect_invalid(Eigen::MatrixXd(), 2, "distances");
  expect_invalid(Eigen::MatrixXd::Zero(3, 4), 2, "distances");
  Eigen::MatrixXd bad = good;
  bad(2, 3) = std::nan("");
  expect_invalid(bad, 2, "distances(2, 3)");
  bad = good;
  bad(4, 1) = bad(1, 4) = -1;
  expect_invalid(bad, 2, "distances(");
  bad = good;
  bad(5, 2) += 1e-6 * good.maxCoeff();  // asymmetric beyond 1e-9
  expect_invalid(bad, 2, "symmetric");
  bad = good;
  bad(3, 3) = 0.5;
  expect_invalid(bad, 2, "diagonal");
  bad = good;
  bad(0, 1) = std::numeric_limits<double>::infinity();
  expect_invalid(bad, 2, "finite");
  // Asymmetric within 1e-9 of the largest entry is accepted.
  bad = good;
  bad(5, 2) += 1e-12 * good.maxCoeff();
  EXPECT_TRUE(ClassicalMds(bad, 2).ok());
}

}  // namespace
}  // namespace clearflow::seeding
