#include "common/seeding/hausdorff.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace clearflow::seeding {
namespace {

// A smooth random walk like the anchor's generator (bench_hausdorff.py, polyline()): start uniform
// in the unit cube, unit direction diffusing on the sphere, length 1.5 over m points.
std::vector<Eigen::Vector3d> RandomWalk(std::mt19937_64& rng, int m) {
  std::uniform_real_distribution<double> uniform(0, 1);
  std::normal_distribution<double> normal(0, 1);
  const double h = m > 1 ? 1.5 / (m - 1) : 0;
  Eigen::Vector3d p(uniform(rng), uniform(rng), uniform(rng));
  Eigen::Vector3d d(normal(rng), normal(rng), normal(rng));
  d.normalize();
  std::vector<Eigen::Vector3d> pts{p};
  for (int k = 1; k < m; ++k) {
    d += 3.0 * std::sqrt(h) * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    d.normalize();
    p += h * d;
    pts.push_back(p);
  }
  return pts;
}

CurveSet RandomCurves(uint64_t seed, int n, int min_points, int max_points) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> count(min_points, max_points);
  CurveSet curves;
  for (int i = 0; i < n; ++i) curves.Add(RandomWalk(rng, count(rng)));
  return curves;
}

// Bitwise comparison (EXPECT_EQ on doubles would also pass for -0 vs +0).
bool SameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

void ExpectBitwiseEqual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  int64_t differing = 0;
  for (int64_t i = 0; i < a.rows(); ++i)
    for (int64_t j = 0; j < a.cols(); ++j)
      if (!SameBits(a(i, j), b(i, j))) {
        if (++differing <= 5) ADD_FAILURE() << "(" << i << ", " << j << "): " << a(i, j) << " vs " << b(i, j);
      }
  EXPECT_EQ(differing, 0);
}

// h(a -> b) by the definition, written independently of the library.
double NaiveDirected(std::span<const Eigen::Vector3d> a, std::span<const Eigen::Vector3d> b) {
  double h = 0;
  for (const Eigen::Vector3d& p : a) {
    double best = INFINITY;
    for (const Eigen::Vector3d& q : b) {
      const double dx = q.x() - p.x(), dy = q.y() - p.y(), dz = q.z() - p.z();
      best = std::min(best, dx * dx + dy * dy + dz * dz);
    }
    h = std::max(h, best);
  }
  return std::sqrt(h);
}

TEST(HausdorffMatrix, EqualsBruteForceBitwiseOnRandomCurves) {
  // Sizes around the block of 8 (padding), single points, and long curves.
  const int ranges[][2] = {{1, 1}, {1, 9}, {7, 17}, {50, 60}, {150, 400}};
  uint64_t seed = 1;
  for (const auto& r : ranges) {
    SCOPED_TRACE(::testing::Message() << "points per curve " << r[0] << " .. " << r[1]);
    const CurveSet curves = RandomCurves(seed++, 30, r[0], r[1]);
    const absl::StatusOr<Eigen::MatrixXd> brute = HausdorffMatrixBruteForce(curves, 1);
    ASSERT_TRUE(brute.ok()) << brute.status();
    for (int threads : {1, 2}) {
      const absl::StatusOr<Eigen::MatrixXd> fast = HausdorffMatrix(curves, threads);
      ASSERT_TRUE(fast.ok()) << fast.status();
      ExpectBitwiseEqual(*fast, *brute);
    }
    const absl::StatusOr<Eigen::MatrixXd> brute2 = HausdorffMatrixBruteForce(curves, 2);
    ASSERT_TRUE(brute2.ok());
    ExpectBitwiseEqual(*brute2, *brute);
  }
}

// Lattice points (many exactly equal distances, so every strict / non-strict comparison in the
// pruning is hit by ties), duplicates, and curves far from the origin (large coordinates, small
// differences), all against the brute force bit for bit.
TEST(HausdorffMatrix, EqualsBruteForceWithTiesDuplicatesAndLargeCoordinates) {
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int> cell(0, 4), count(1, 150);
  CurveSet curves;
  for (int i = 0; i < 25; ++i) {
    std::vector<Eigen::Vector3d> pts;
    const int m = count(rng);
    for (int k = 0; k < m; ++k) pts.emplace_back(cell(rng), cell(rng), cell(rng));
    curves.Add(pts);
  }
  curves.Add(std::vector<Eigen::Vector3d>(70, Eigen::Vector3d(2, 2, 2)));
  for (int i = 0; i < 10; ++i) {
    std::vector<Eigen::Vector3d> pts = RandomWalk(rng, 100 + 37 * i);
    for (Eigen::Vector3d& p : pts) p = p * 1e-3 + Eigen::Vector3d(1e6, -3e5, 7e4);
    curves.Add(pts);
  }
  const absl::StatusOr<Eigen::MatrixXd> brute = HausdorffMatrixBruteForce(curves, 2);
  const absl::StatusOr<Eigen::MatrixXd> fast = HausdorffMatrix(curves, 2);
  ASSERT_TRUE(brute.ok());
  ASSERT_TRUE(fast.ok());
  ExpectBitwiseEqual(*fast, *brute);
}

TEST(HausdorffMatrix, EqualsTheDefinition) {
  const CurveSet curves = RandomCurves(11, 12, 1, 90);
  const absl::StatusOr<Eigen::MatrixXd> fast = HausdorffMatrix(curves, 2);
  ASSERT_TRUE(fast.ok());
  for (int64_t i = 0; i < curves.size(); ++i)
    for (int64_t j = 0; j < curves.size(); ++j) {
      const double hij = NaiveDirected(curves.Curve(i), curves.Curve(j));
      const double hji = NaiveDirected(curves.Curve(j), curves.Curve(i));
      EXPECT_TRUE(SameBits((*fast)(i, j), std::max(hij, hji))) << i << ", " << j;
      const absl::StatusOr<double> directed = DirectedHausdorff(curves.Curve(i), curves.Curve(j));
      ASSERT_TRUE(directed.ok());
      EXPECT_TRUE(SameBits(*directed, hij)) << i << " -> " << j << ": " << *directed << " vs " << hij;
    }
}

TEST(HausdorffMatrix, SymmetricZeroDiagonalTriangleInequality) {
  const CurveSet curves = RandomCurves(5, 40, 20, 120);
  const absl::StatusOr<Eigen::MatrixXd> h = HausdorffMatrix(curves, 2);
  ASSERT_TRUE(h.ok());
  const int64_t n = curves.size();
  for (int64_t i = 0; i < n; ++i) {
    EXPECT_TRUE(SameBits((*h)(i, i), 0.0));
    for (int64_t j = 0; j < n; ++j) {
      EXPECT_TRUE(SameBits((*h)(i, j), (*h)(j, i)));
      if (i != j) {
        EXPECT_GT((*h)(i, j), 0);
      }
    }
  }
  // The Hausdorff distance is a metric on compact sets; rounding allows a few ulps.
  int64_t violations = 0;
  for (int64_t i = 0; i < n; ++i)
    for (int64_t j = 0; j < n; ++j)
      for (int64_t k = 0; k < n; ++k)
        if ((*h)(i, k) > ((*h)(i, j) + (*h)(j, k)) * (1 + 1e-14)) ++violations;
  EXPECT_EQ(violations, 0);
}

TEST(HausdorffMatrix, IdenticalCurvesAreAtZero) {
  std::mt19937_64 rng(3);
  const std::vector<Eigen::Vector3d> walk = RandomWalk(rng, 333);
  std::vector<Eigen::Vector3d> reversed(walk.rbegin(), walk.rend());  // same point set
  CurveSet curves;
  curves.Add(walk);
  curves.Add(walk);
  curves.Add(reversed);
  const absl::StatusOr<Eigen::MatrixXd> h = HausdorffMatrix(curves, 2);
  ASSERT_TRUE(h.ok());
  EXPECT_TRUE(h->isZero(0));
}

TEST(HausdorffMatrix, FarParallelSegmentsAndPoints) {
  // Two copies of a sampled segment, 10 apart in z: every point's nearest is its twin (distance
  // exactly 10), so H = 10; a single point against the segment sees its far end.
  CurveSet curves;
  std::vector<Eigen::Vector3d> low, high;
  for (int k = 0; k <= 100; ++k) {
    low.emplace_back(k * 0.25, 0, 0);
    high.emplace_back(k * 0.25, 0, 10);
  }
  curves.Add(low);
  curves.Add(high);
  const std::vector<Eigen::Vector3d> point{Eigen::Vector3d(-3, 4, 0)};
  curves.Add(point);
  const absl::StatusOr<Eigen::MatrixXd> h = HausdorffMatrix(curves, 1);
  ASSERT_TRUE(h.ok());
  EXPECT_EQ((*h)(0, 1), 10.0);
  // From the point: nearest is (0, 0, 0) at 5; from the segment: its end (25, 0, 0) at sqrt(28^2 + 16).
  EXPECT_EQ((*h)(0, 2), std::sqrt(28.0 * 28.0 + 16.0));
  EXPECT_EQ(*DirectedHausdorff(point, low), 5.0);
  EXPECT_EQ(*DirectedHausdorff(low, point), std::sqrt(28.0 * 28.0 + 16.0));
  EXPECT_EQ((*h)(1, 2), std::sqrt(28.0 * 28.0 + 16.0 + 100.0));
}

std::vector<std::vector<double>> ReadCsv(const std::string& path, bool header) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<std::vector<double>> rows;
  std::string line;
  if (header) std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// The anchor's n = 20 case (scipy's directed_hausdorff, values written with %.17g, which
// round-trips doubles): lengths 57 .. 278.
TEST(HausdorffMatrix, MatchesScipyReference) {
  const std::string dir = std::string(CLEARFLOW_SHARED_DIR) + "/anchors/algos/reference/";
  const auto points = ReadCsv(dir + "hausdorff_n20_points.csv", true);
  const auto matrix = ReadCsv(dir + "hausdorff_n20_matrix.csv", false);
  const auto directed = ReadCsv(dir + "hausdorff_n20_directed.csv", false);
  ASSERT_EQ(matrix.size(), 20u);
  ASSERT_EQ(directed.size(), 20u);
  CurveSet curves;
  for (size_t r = 0; r < points.size(); ++r) {
    ASSERT_EQ(points[r].size(), 5u);
    const int64_t id = int64_t(points[r][0]);
    if (id == curves.size()) curves.offsets.push_back(curves.offsets.back());
    ASSERT_EQ(id, curves.size() - 1) << "row " << r;
    curves.points.emplace_back(points[r][2], points[r][3], points[r][4]);
    ++curves.offsets.back();
  }
  ASSERT_EQ(curves.size(), 20);
  EXPECT_EQ(curves.Curve(17).size(), 57u);  // meta.json's lengths
  EXPECT_EQ(curves.Curve(6).size(), 278u);
  const absl::StatusOr<Eigen::MatrixXd> h = HausdorffMatrix(curves, 2);
  ASSERT_TRUE(h.ok()) << h.status();
  double worst = 0;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      ASSERT_EQ(matrix[i].size(), 20u);
      const double want = matrix[i][j];
      EXPECT_NEAR((*h)(i, j), want, 1e-15 * want) << i << ", " << j;
      worst = std::max(worst, std::abs((*h)(i, j) - want));
      const absl::StatusOr<double> d = DirectedHausdorff(curves.Curve(i), curves.Curve(j));
      ASSERT_TRUE(d.ok());
      EXPECT_NEAR(*d, directed[i][j], 1e-15 * directed[i][j]) << i << " -> " << j;
    }
  RecordProperty("max_abs_diff_vs_scipy", ::testing::PrintToString(worst));
}

TEST(HausdorffMatrix, RejectsBadCurves) {
  CurveSet empty_curve = RandomCurves(1, 3, 2, 5);
  empty_curve.offsets.push_back(empty_curve.offsets.back());  // curve 3 has no points
  absl::StatusOr<Eigen::MatrixXd> h = HausdorffMatrix(empty_curve);
  ASSERT_EQ(h.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(h.status().message().find("curve 3 is empty"), std::string::npos) << h.status();

  CurveSet nan_point = RandomCurves(1, 4, 2, 5);
  nan_point.points[nan_point.offsets[2] + 1].y() = NAN;
  h = HausdorffMatrixBruteForce(nan_point);
  ASSERT_EQ(h.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(h.status().message().find("curve 2: point 1 is not finite"), std::string::npos) << h.status();

  CurveSet inf_point = RandomCurves(1, 4, 2, 5);
  inf_point.points.back().x() = INFINITY;
  EXPECT_EQ(HausdorffMatrix(inf_point).status().code(), absl::StatusCode::kInvalidArgument);

  CurveSet bad_offsets = RandomCurves(1, 4, 2, 5);
  bad_offsets.offsets.back() += 1;
  h = HausdorffMatrix(bad_offsets);
  ASSERT_EQ(h.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(h.status().message().find("offsets"), std::string::npos) << h.status();

  CurveSet no_offsets;
  no_offsets.offsets.clear();
  EXPECT_EQ(HausdorffMatrix(no_offsets).status().code(), absl::StatusCode::kInvalidArgument);

  const std::vector<Eigen::Vector3d> one{Eigen::Vector3d::Zero()};
  const absl::StatusOr<double> d = DirectedHausdorff(one, {});
  ASSERT_EQ(d.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(d.status().message().find("curve 1 is empty"), std::string::npos) << d.status();
}

TEST(HausdorffMatrix, NoCurvesGiveAnEmptyMatrix) {
  const absl::StatusOr<Eigen::MatrixXd> h = HausdorffMatrix(CurveSet{});
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h->size(), 0);
}

}  // namespace
}  // namespace clearflow::seeding
