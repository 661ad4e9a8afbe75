// Landmark MDS and the Hausdorff columns it needs: the columns are the matrix's, bit for bit;
// for points of a Euclidean space spanned by the landmarks the embedding reproduces every
// distance, the non-landmarks' included.
#include <gtest/gtest.h>

#include <random>

#include "common/seeding/hausdorff.h"
#include "common/seeding/landmark_mds.h"

namespace clearflow::seeding {
namespace {

TEST(HausdorffColumns, AreTheMatrixColumnsBitForBit) {
  std::mt19937 rng(7);
  std::normal_distribution<double> step(0, 0.05);
  CurveSet curves;
  for (int c = 0; c < 40; ++c) {
    std::vector<Eigen::Vector3d> curve{{c * 0.02, 0, 0}};
    for (int k = 1; k < 30 + c % 7; ++k) curve.push_back(curve.back() + Eigen::Vector3d(0.03, step(rng), step(rng)));
    curves.Add(curve);
  }
  const Eigen::MatrixXd full = *HausdorffMatrix(curves);
  const std::vector<int64_t> columns = {0, 7, 39, 12};
  const absl::StatusOr<Eigen::MatrixXd> some = HausdorffColumns(curves, columns, 2);
  ASSERT_TRUE(some.ok()) << some.status();
  ASSERT_EQ(some->cols(), 4);
  for (int c = 0; c < 4; ++c)
    for (int64_t i = 0; i < curves.size(); ++i) EXPECT_EQ((*some)(i, c), full(i, columns[size_t(c)])) << i << " " << c;
  EXPECT_FALSE(HausdorffColumns(curves, std::vector<int64_t>{40}).ok());
}

TEST(LandmarkMds, ReproducesEuclideanDistancesOfEveryPoint) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = 300, dims = 4;
  Eigen::MatrixXd x(n, dims);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < dims; ++d) x(i, d) = u(rng);
  std::vector<int64_t> landmarks;
  for (int i = 0; i < n; i += 10) landmarks.push_back(i);
  Eigen::MatrixXd to(n, landmarks.size());
  for (int i = 0; i < n; ++i)
    for (size_t l = 0; l < landmarks.size(); ++l) to(i, Eigen::Index(l)) = (x.row(i) - x.row(landmarks[l])).norm();
  const absl::StatusOr<MdsResult> r = LandmarkMds(to, landmarks, 5);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->dimensions, dims) << "four-dimensional points keep four eigenvalues";
  ASSERT_EQ(r->coordinates.rows(), n);
  double worst = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      worst = std::max(worst, std::abs((r->coordinates.row(i) - r->coordinates.row(j)).norm() - (x.row(i) - x.row(j)).norm()));
  EXPECT_LT(worst, 1e-9) << "every pair, landmarks or not";
}

TEST(LandmarkMds, RejectsBadInput) {
  Eigen::MatrixXd to = Eigen::MatrixXd::Ones(5, 2);
  EXPECT_FALSE(LandmarkMds(to, std::vector<int64_t>{0}).ok()) << "one row per column";
  EXPECT_FALSE(LandmarkMds(to, std::vector<int64_t>{0, 7}).ok()) << "row out of range";
  to(1, 1) = -1;
  EXPECT_FALSE(LandmarkMds(to, std::vector<int64_t>{0, 1}).ok()) << "negative distance";
}

}  // namespace
}  // namespace clearflow::seeding
