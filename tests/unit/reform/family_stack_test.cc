#include "common/reform/family_stack.h"

#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/LU>

#include <gtest/gtest.h>

#include "tests/unit/reform/map_jacobian_test_meshes.h"

namespace clearflow::reform {
namespace {

using testing::Rotation;


// An asymmetric flat member (an L-ish grid with a bump), so no rigid motion or reflection
// maps it onto itself.
mesh::PolyData Member() {
  mesh::PolyData m = testing::PlaneGrid(5, 3, 0.5f);
  m.points[7].x() += 0.25f;
  m.points[16].y() -= 0.125f;
  return m;
}

mesh::PolyData Moved(const mesh::PolyData& m, const Eigen::Matrix2d& a, const Eigen::Vector2d& t) {
  mesh::PolyData out = m;
  for (auto& p : out.points) {
    const Eigen::Vector2d q = a * p.head<2>().cast<double>() + t;
    p = math::Vec3f(float(q.x()), float(q.y()), 0.f);
  }
  return out;
}

double MaxPlaneGap(const mesh::PolyData& a, const mesh::PolyData& b) {
  double gap = 0;
  for (size_t i = 0; i < a.points.size(); ++i)
    gap = std::max(gap, double((a.points[i].head<2>() - b.points[i].head<2>()).norm()));
  return gap;
}

std::vector<Eigen::Vector2d> Uv(const mesh::PolyData& m) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : m.points) out.push_back(p.head<2>().cast<double>());
  return out;
}

TEST(FitRigid2D, RecoversARotationAndTranslation) {
  const std::vector<Eigen::Vector2d> fixed = Uv(Member());
  const Eigen::Matrix2d r = Rotation(37);
  const Eigen::Vector2d t(1.5, -2);
  std::vector<Eigen::Vector2d> moving;  // fixed = r moving + t
  for (const auto& f : fixed) moving.push_back(r.transpose() * (f - t));
  const RigidFit2D fit = FitRigid2D(moving, fixed);
  EXPECT_LT((fit.rotation - r).norm(), 1e-12);
  EXPECT_LT((fit.translation - t).norm(), 1e-12);
  EXPECT_LT(fit.rms, 1e-9);
  EXPECT_FALSE(fit.reflected);
  EXPECT_EQ(fit.used, int(fixed.size()));
}

TEST(FitRigid2D, MirroredLayoutsNeedTheReflection) {
  const std::vector<Eigen::Vector2d> fixed = Uv(Member());
  Eigen::Matrix2d mirror = Rotation(20) * Eigen::Vector2d(-1, 1).asDiagonal();
  std::vector<Eigen::Vector2d> moving;
  for (const auto& f : fixed) moving.push_back(mirror * f + Eigen::Vector2d(4, 1));
  const RigidFit2D rotation_only = FitRigid2D(moving, fixed);
  EXPECT_GT(rotation_only.rms, 0.3);  // a rotation cannot undo a mirror
  EXPECT_NEAR(rotation_only.rotation.determinant(), 1, 1e-12);
  const RigidFit2D fit = FitRigid2D(moving, fixed, {}, /*allow_reflection=*/true);
  EXPECT_TRUE(fit.reflected);
  EXPECT_NEAR(fit.rotation.determinant(), -1, 1e-12);
  EXPECT_LT(fit.rms, 1e-9);
}

TEST(FitRigid2D, UseMaskLeavesPairsOut) {
  const std::vector<Eigen::Vector2d> fixed = Uv(Member());
  std::vector<Eigen::Vector2d> moving = fixed;
  moving[3] += Eigen::Vector2d(100, 0);  // an outlier the mask removes
  std::vector<uint8_t> use(fixed.size(), 1);
  EXPECT_GT(FitRigid2D(moving, fixed, use).rms, 1);
  use[3] = 0;
  const RigidFit2D fit = FitRigid2D(moving, fixed, use);
  EXPECT_LT(fit.rms, 1e-12);
  EXPECT_EQ(fit.used, int(fixed.size()) - 1);
  EXPECT_TRUE(std::isnan(FitRigid2D(moving, fixed, std::vector<uint8_t>(fixed.size(), 0)).rms));
}

TEST(StackFamily, RigidlyMovedCopiesLandOnMemberZero) {
  const mesh::PolyData m0 = Member();
  // A quarter turn and a dyadic shift are exact in float, so the fit is exact too.
  const mesh::PolyData m1 = Moved(m0, Rotation(90), {3, -2});
  const mesh::PolyData m2 = Moved(m0, Rotation(-41), {-0.7, 5.3});  // float-rounded
  const std::vector<mesh::PolyData> members = {m0, m1, m2};
  const absl::StatusOr<StackedFamily> stack = StackFamily(members, {}, {});
  ASSERT_TRUE(stack.ok()) << stack.status();
  ASSERT_EQ(stack->members.size(), 3u);
  EXPECT_EQ(stack->alignment_rms[0], 0);
  EXPECT_LT(stack->alignment_rms[1], 1e-9);
  EXPECT_LT(stack->alignment_rms[2], 1e-5);
  EXPECT_LT(MaxPlaneGap(stack->members[1], m0), 1e-6);
  EXPECT_LT(MaxPlaneGap(stack->members[2], m0), 1e-5);
  EXPECT_EQ(stack->mirrored, (std::vector<uint8_t>{0, 0, 0}));
  // Default spacing: a quarter of the largest placed extent (all coincide with m0, 2.5 wide;
  // m2's own bounding box, turned by 41 degrees, is wider but does not count).
  const double spacing = 0.25 * 2.5;
  ASSERT_EQ(stack->heights.size(), 3u);
  EXPECT_DOUBLE_EQ(stack->heights[0], 0);
  EXPECT_NEAR(stack->heights[1], spacing, 1e-6);
  EXPECT_NEAR(stack->heights[2], 2 * spacing, 1e-6);
  for (size_t n = 0; n < 3; ++n)
    for (const auto& p : stack->members[n].points) EXPECT_FLOAT_EQ(p.z(), float(stack->heights[n]));
  EXPECT_EQ(stack->members[1].triangles, m0.triangles);
}

TEST(StackFamily, MirroredMemberIsMirroredBack) {
  const mesh::PolyData m0 = Member();
  const mesh::PolyData m1 = Moved(m0, Rotation(90) * Eigen::Vector2d(-1, 1).asDiagonal(), {1, 1});
  // A slightly deformed but not mirrored member is left unmirrored.
  mesh::PolyData m2 = Moved(m0, Rotation(10), {0, 0});
  m2.points[5].x() += 0.05f;
  const std::vector<mesh::PolyData> members = {m0, m1, m2};
  const absl::StatusOr<StackedFamily> stack = StackFamily(members, {}, {});
  ASSERT_TRUE(stack.ok()) << stack.status();
  EXPECT_EQ(stack->mirrored, (std::vector<uint8_t>{0, 1, 0}));
  EXPECT_LT(stack->alignment_rms[1], 1e-6);
  EXPECT_LT(MaxPlaneGap(stack->members[1], m0), 1e-6);
  EXPECT_GT(stack->alignment_rms[2], 1e-4);
  EXPECT_LT(stack->alignment_rms[2], 0.05);
}

TEST(StackFamily, HeightsFollowSpacingOrTime) {
  const mesh::PolyData m = Member();
  const std::vector<mesh::PolyData> members = {m, m, m};
  StackParams fixed;
  fixed.spacing = 2;
  absl::StatusOr<StackedFamily> stack = StackFamily(members, {}, fixed);
  ASSERT_TRUE(stack.ok());
  EXPECT_EQ(stack->heights, (std::vector<double>{0, 2, 4}));

  StackParams timed;
  timed.spacing = 2;  // ignored: spacing_per_time wins
  timed.spacing_per_time = 0.5;
  const std::vector<double> times = {0, 1, 3};
  stack = StackFamily(members, times, timed);
  ASSERT_TRUE(stack.ok());
  EXPECT_EQ(stack->heights, (std::vector<double>{0, 0.5, 1.5}));
  const std::vector<double> backwards = {0, -1, -3};  // traced backwards: still upwards
  stack = StackFamily(members, backwards, timed);
  ASSERT_TRUE(stack.ok());
  EXPECT_EQ(stack->heights, (std::vector<double>{0, 0.5, 1.5}));
  EXPECT_FLOAT_EQ(stack->members[2].points[0].z(), 1.5f);
}

TEST(StackFamily, DeadPathLinesDoNotPullTheFit) {
  const mesh::PolyData m0 = Member();
  mesh::PolyData m1 = Moved(m0, Rotation(90), {3, -2});
  m1.points[4] = math::Vec3f(50, 50, 0);  // a path line that left the domain
  const std::vector<mesh::PolyData> without_alive = {m0, m1};
  absl::StatusOr<StackedFamily> stack = StackFamily(without_alive, {}, {});
  ASSERT_TRUE(stack.ok());
  EXPECT_GT(stack->alignment_rms[1], 1);

  std::vector<float> alive(m1.points.size(), 1.f);
  alive[4] = 0;
  m1.point_data.push_back({"alive", 1, alive});
  const std::vector<mesh::PolyData> with_alive = {m0, m1};
  stack = StackFamily(with_alive, {}, {});
  ASSERT_TRUE(stack.ok());
  EXPECT_LT(stack->alignment_rms[1], 1e-9);

  // Dead in the earlier member only: the pair is left out all the same.
  mesh::PolyData dead_before = m0;
  dead_before.point_data.push_back({"alive", 1, alive});
  m1.point_data.pop_back();
  const std::vector<mesh::PolyData> dead_first = {dead_before, m1};
  stack = StackFamily(dead_first, {}, {});
  ASSERT_TRUE(stack.ok());
  EXPECT_LT(stack->alignment_rms[1], 1e-9);
}

TEST(StackFamily, InPlaneArraysTurnWithTheMember) {
  mesh::PolyData m0 = Member();
  const size_t n = m0.points.size();
  testing::SetVectors(m0, "velocity_reformed", std::vector<Eigen::Vector3d>(n, {1, 0, 0}));
  m0.point_data.push_back({"strain_rate_reformed", 4, {}});
  for (size_t i = 0; i < n; ++i)
    m0.point_data.back().values.insert(m0.point_data.back().values.end(), {1, 2, 2, 5});
  m0.point_data.push_back({"pressure", 1, std::vector<float>(n, 3.f)});
  // Member 1 is member 0 turned a quarter, its in-plane arrays with it.
  mesh::PolyData m1 = Moved(m0, Rotation(90), {3, -2});
  m1.point_data[0] = {"velocity_reformed", 3, {}};
  for (size_t i = 0; i < n; ++i)
    m1.point_data[0].values.insert(m1.point_data[0].values.end(), {0, 1, 0});
  m1.point_data[1] = {"strain_rate_reformed", 4, {}};
  const Eigen::Matrix2d r = Rotation(90);
  Eigen::Matrix2d s;
  s << 1, 2, 2, 5;
  const Eigen::Matrix2d s1 = r * s * r.transpose();
  for (size_t i = 0; i < n; ++i)
    m1.point_data[1].values.insert(
        m1.point_data[1].values.end(),
        {float(s1(0, 0)), float(s1(0, 1)), float(s1(1, 0)), float(s1(1, 1))});
  const std::vector<mesh::PolyData> members = {m0, m1};
  const absl::StatusOr<StackedFamily> stack = StackFamily(members, {}, {});
  ASSERT_TRUE(stack.ok());
  const mesh::PolyData& placed = stack->members[1];
  const mesh::DataArray* v = placed.FindPointArray("velocity_reformed");
  const mesh::DataArray* t = placed.FindPointArray("strain_rate_reformed");
  ASSERT_TRUE(v && t);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(v->values[3 * i], 1, 1e-6);
    EXPECT_NEAR(v->values[3 * i + 1], 0, 1e-6);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(t->values[4 * i + k], s(k / 2, k % 2), 1e-5);
  }
  EXPECT_EQ(placed.FindPointArray("pressure")->values, std::vector<float>(n, 3.f));
}

TEST(StackFamily, RejectsMismatchedMembersAndBadSpacing) {
  const mesh::PolyData m = Member();
  mesh::PolyData fewer = m;
  fewer.points.pop_back();
  const std::vector<mesh::PolyData> mismatched = {m, m, fewer};
  absl::StatusOr<StackedFamily> r = StackFamily(mismatched, {}, {});
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  const std::string msg(r.status().message());
  EXPECT_NE(msg.find("members[2]"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::to_string(m.points.size() - 1)), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::to_string(m.points.size())), std::string::npos) << msg;

  const std::vector<mesh::PolyData> members = {m, m};
  StackParams negative;
  negative.spacing = -1;
  EXPECT_EQ(StackFamily(members, {}, negative).status().code(), absl::StatusCode::kInvalidArgument);
  const std::vector<double> three_times = {0, 1, 2};
  EXPECT_EQ(StackFamily(members, three_times, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  StackParams timed;
  timed.spacing_per_time = 1;
  EXPECT_EQ(StackFamily(members, {}, timed).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace clearflow::reform
