#include "common/reform/point_statistics.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "tests/unit/reform/map_jacobian_test_meshes.h"

namespace clearflow::reform {
namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

// K members on a 2 x 1 grid (6 points) whose `s` at point i is value(k, i).
template <typename F>
std::vector<mesh::PolyData> Family(int k_members, F value) {
  std::vector<mesh::PolyData> members;
  for (int k = 0; k < k_members; ++k) {
    mesh::PolyData m = testing::PlaneGrid(2, 1);
    std::vector<float> s;
    for (size_t i = 0; i < m.points.size(); ++i) s.push_back(value(k, i));
    m.point_data.push_back({"s", 1, s});
    members.push_back(std::move(m));
  }
  return members;
}

TEST(ComputePointStatistics, IdenticalMembersHaveNoSpread) {
  const auto members = Family(4, [](int, size_t i) { return 0.5f * float(i) - 1.f; });
  const absl::StatusOr<PointStatistics> st = ComputePointStatistics(members, "s");
  ASSERT_TRUE(st.ok()) << st.status();
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(st->mean[i], 0.5 * double(i) - 1);
    EXPECT_DOUBLE_EQ(st->median[i], 0.5 * double(i) - 1);
    EXPECT_EQ(st->variance[i], 0);
    EXPECT_EQ(st->iqr[i], 0);
    EXPECT_EQ(st->count[i], 4);
  }
}

TEST(ComputePointStatistics, MemberIndexGivesTheTextbookFigures) {
  // Values 0..4 at every point: mean = median = 2, quartiles 1 and 3 (numpy linear), the
  // 1/n variance (4 + 1 + 0 + 1 + 4) / 5 = 2.
  const auto members = Family(5, [](int k, size_t) { return float(k); });
  const absl::StatusOr<PointStatistics> st = ComputePointStatistics(members, "s");
  ASSERT_TRUE(st.ok()) << st.status();
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(st->mean[i], 2);
    EXPECT_DOUBLE_EQ(st->median[i], 2);
    EXPECT_DOUBLE_EQ(st->q1[i], 1);
    EXPECT_DOUBLE_EQ(st->q3[i], 3);
    EXPECT_DOUBLE_EQ(st->iqr[i], 2);
    EXPECT_DOUBLE_EQ(st->variance[i], 2);
    EXPECT_EQ(st->count[i], 5);
  }
}

TEST(ComputePointStatistics, QuartilesInterpolateLikeNumpy) {
  // np.quantile([1, 2, 4, 7, 11, 16], [.25, .5, .75]) = [2.5, 5.5, 10.0], given unsorted.
  const float v[6] = {11, 2, 16, 1, 7, 4};
  const auto members = Family(6, [&](int k, size_t) { return v[k]; });
  const absl::StatusOr<PointStatistics> st = ComputePointStatistics(members, "s");
  ASSERT_TRUE(st.ok());
  EXPECT_DOUBLE_EQ(st->q1[0], 2.5);
  EXPECT_DOUBLE_EQ(st->median[0], 5.5);
  EXPECT_DOUBLE_EQ(st->q3[0], 10.0);
  EXPECT_DOUBLE_EQ(st->iqr[0], 7.5);
}

TEST(ComputePointStatistics, SkipsNaNAndDeadPathLines) {
  // Member 4 is NaN at point 0; member 3 is dead (alive = 0) at point 1.
  auto members = Family(5, [](int k, size_t i) { return k == 4 && i == 0 ? kNaNf : float(k); });
  for (size_t k = 0; k < members.size(); ++k) {
    std::vector<float> alive(6, 1.f);
    if (k == 3) alive[1] = 0;
    members[k].point_data.push_back({"alive", 1, alive});
  }
  const absl::StatusOr<PointStatistics> st = ComputePointStatistics(members, "s");
  ASSERT_TRUE(st.ok());
  // Point 0: 0, 1, 2, 3.
  EXPECT_EQ(st->count[0], 4);
  EXPECT_DOUBLE_EQ(st->mean[0], 1.5);
  EXPECT_DOUBLE_EQ(st->median[0], 1.5);
  EXPECT_DOUBLE_EQ(st->q1[0], 0.75);
  EXPECT_DOUBLE_EQ(st->q3[0], 2.25);
  EXPECT_DOUBLE_EQ(st->variance[0], 1.25);
  // Point 1: 0, 1, 2, 4.
  EXPECT_EQ(st->count[1], 4);
  EXPECT_DOUBLE_EQ(st->mean[1], 1.75);
  EXPECT_EQ(st->count[2], 5);

  // All NaN: count 0 and NaN figures.
  const auto empty = Family(3, [](int, size_t) { return kNaNf; });
  const absl::StatusOr<PointStatistics> none = ComputePointStatistics(empty, "s");
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none->count[0], 0);
  EXPECT_TRUE(std::isnan(none->median[0]));
}

TEST(ComputePointStatistics, MagnitudeOfAVectorArray) {
  auto members = Family(2, [](int, size_t) { return 0.f; });
  testing::SetVectors(members[0], "velocity", std::vector<Eigen::Vector3d>(6, {3, 4, 0}));
  testing::SetVectors(members[1], "velocity", std::vector<Eigen::Vector3d>(6, {0, 0, -1}));
  const absl::StatusOr<PointStatistics> st = ComputePointStatistics(members, "velocity_magnitude");
  ASSERT_TRUE(st.ok()) << st.status();
  EXPECT_DOUBLE_EQ(st->mean[3], 3);
  EXPECT_DOUBLE_EQ(st->variance[3], 4);
  // The vector itself is not a scalar.
  EXPECT_EQ(ComputePointStatistics(members, "velocity").status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(ComputePointStatistics, RejectsMismatchedMembersAndMissingArrays) {
  auto members = Family(3, [](int k, size_t) { return float(k); });
  members[2].points.pop_back();
  members[2].point_data[0].values.pop_back();
  const absl::StatusOr<PointStatistics> st = ComputePointStatistics(members, "s");
  EXPECT_EQ(st.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(st.status().message().find("members[2]"), std::string::npos) << st.status();
  EXPECT_NE(st.status().message().find("5"), std::string::npos) << st.status();

  const auto ok = Family(3, [](int k, size_t) { return float(k); });
  EXPECT_EQ(ComputePointStatistics(ok, "pressure").status().code(), absl::StatusCode::kNotFound);
}

TEST(StatisticsGlyphSet, OneVertexPerStrideWithTheSurfaceNormal) {
  const auto members = Family(5, [](int k, size_t) { return float(k); });
  const absl::StatusOr<PointStatistics> st = ComputePointStatistics(members, "s");
  ASSERT_TRUE(st.ok());
  const absl::StatusOr<mesh::PolyData> glyphs = StatisticsGlyphSet(members[0], *st, 4);
  ASSERT_TRUE(glyphs.ok()) << glyphs.status();
  ASSERT_EQ(glyphs->points.size(), 2u);  // points 0 and 4 of 6
  EXPECT_EQ(glyphs->verts, (std::vector<int64_t>{0, 1}));
  EXPECT_EQ(glyphs->points[1], members[0].points[4]);
  const mesh::DataArray* id = glyphs->FindPointArray("point_id");
  const mesh::DataArray* sd = glyphs->FindPointArray("std_dev");
  const mesh::DataArray* normals = glyphs->FindPointArray("normals");
  ASSERT_TRUE(id && sd && normals);
  EXPECT_EQ(id->values, (std::vector<float>{0, 4}));
  EXPECT_FLOAT_EQ(sd->values[0], std::sqrt(2.f));
  EXPECT_EQ(normals->values, (std::vector<float>{0, 0, 1, 0, 0, 1}));
  for (const char* name : {"mean", "median", "variance", "q1", "q3", "iqr", "count"})
    EXPECT_NE(glyphs->FindPointArray(name), nullptr) << name;
  EXPECT_FLOAT_EQ(glyphs->FindPointArray("q3")->values[1], 3.f);

  EXPECT_EQ(StatisticsGlyphSet(members[0], *st, 0).status().code(),
            absl::StatusCode::kInvalidArgument);
  PointStatistics short_stats = *st;
  short_stats.mean.pop_back();
  EXPECT_EQ(StatisticsGlyphSet(members[0], short_stats, 1).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace clearflow::reform
