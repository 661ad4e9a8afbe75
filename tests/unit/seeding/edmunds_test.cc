// The Edmunds et al. baselines against analytic flows: the curvature vector of a solid-body
// rotation (towards the axis, 1 / r) and of a uniform flow (0); straight iso-lines at the asked
// values where u . n is linear on the plane; curvature curves orthogonal to the flow.
#include "common/seeding/edmunds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "Eigen/Geometry"
#include "tests/unit/integrate/test_fields.h"

namespace clearflow::seeding {
namespace {

using Vec3 = Eigen::Vector3d;

integrate::SteadyVelocitySource Source(std::shared_ptr<field::Snapshot> snapshot) {
  absl::StatusOr<integrate::SteadyVelocitySource> s =
      integrate::SteadyVelocitySource::Make(std::move(snapshot));
  EXPECT_TRUE(s.ok()) << s.status();
  return std::move(*s);
}

// u = (-y, x, 0) on [-2, 2]^2 x [-1, 1], spacing 1/8: linear, so trilinear interpolation and
// central differences are exact up to float32 storage.
integrate::SteadyVelocitySource Rotation() {
  return Source(testing::SampleField({33, 33, 17}, {-2, -2, -1}, {0.125, 0.125, 0.125},
                                     [](const Vec3& p) { return Vec3(-p.y(), p.x(), 0); }));
}

// u . n linear in x and y for any fixed n: u = (0.1, -0.05, 1 + 0.5 x + 0.25 y).
integrate::SteadyVelocitySource LinearNormalFlow() {
  return Source(testing::SampleField(
      {17, 17, 17}, {-1, -1, -1}, {0.125, 0.125, 0.125},
      [](const Vec3& p) { return Vec3(0.1, -0.05, 1 + 0.5 * p.x() + 0.25 * p.y()); }));
}

SeedingPlane PlaneAt(const integrate::VelocitySource& source, const Vec3& point, double half_side,
                     int size) {
  Vec3 u;
  EXPECT_EQ(source.Sample(point, 0, &u), field::SampleOutcome::kInside);
  absl::StatusOr<SeedingPlane> plane = MakeSeedingPlane(point, u, half_side, size);
  EXPECT_TRUE(plane.ok()) << plane.status();
  return *plane;
}

Vec3 VelocityAt(const integrate::VelocitySource& source, const Vec3& p) {
  Vec3 u = Vec3::Constant(NAN);
  EXPECT_EQ(source.Sample(p, 0, &u), field::SampleOutcome::kInside) << p.transpose();
  return u;
}

double ArcLength(const std::vector<Vec3>& curve) {
  double length = 0;
  for (size_t k = 1; k < curve.size(); ++k) length += (curve[k] - curve[k - 1]).norm();
  return length;
}

// Largest distance of a curve's points from the line through its ends.
double Straightness(const std::vector<Vec3>& curve) {
  const Vec3 a = curve.front(), d = (curve.back() - a).normalized();
  double worst = 0;
  for (const Vec3& p : curve) worst = std::max(worst, ((p - a) - (p - a).dot(d) * d).norm());
  return worst;
}

double DistanceTo(const std::vector<Vec3>& curve, const Vec3& q) {
  double best = HUGE_VAL;
  for (size_t k = 0; k + 1 < curve.size(); ++k) {
    const Vec3 a = curve[k], b = curve[k + 1];
    const double w = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + w * (b - a) - q).norm());
  }
  return best;
}

// Worst |cos| between the curve's tangent (central differences) and the velocity, over its
// interior points.
double WorstAlignmentWithFlow(const integrate::VelocitySource& source,
                              const std::vector<Vec3>& curve) {
  double worst = 0;
  for (size_t k = 1; k + 1 < curve.size(); ++k) {
    const Vec3 tangent = (curve[k + 1] - curve[k - 1]).normalized();
    worst = std::max(worst, std::abs(tangent.dot(VelocityAt(source, curve[k]).normalized())));
  }
  return worst;
}

TEST(CurvatureVector, RotationPointsToTheAxisWithOneOverR) {
  const integrate::SteadyVelocitySource source = Rotation();
  for (double r : {0.3, 0.8, 1.0, 1.7})
    for (double theta : {0.0, 0.7, 2.0, 4.1}) {
      const Vec3 p(r * std::cos(theta), r * std::sin(theta), 0.37);
      absl::StatusOr<Vec3> kappa = CurvatureVector(source, p, 0);
      ASSERT_TRUE(kappa.ok()) << kappa.status();
      const Vec3 expected = -Vec3(p.x(), p.y(), 0) / (r * r);
      EXPECT_NEAR((*kappa - expected).norm(), 0, 1e-5 / r) << "r " << r << " theta " << theta;
    }
  // At the boundary the differences are one-sided, still exact for a linear field.
  absl::StatusOr<Vec3> edge = CurvatureVector(source, Vec3(2, 0, 1), 0);
  ASSERT_TRUE(edge.ok()) << edge.status();
  EXPECT_NEAR((*edge - Vec3(-0.5, 0, 0)).norm(), 0, 1e-5);
  absl::StatusOr<Eigen::Matrix3d> grad = VelocityGradient(source, Vec3(0.4, -0.9, 0), 0);
  ASSERT_TRUE(grad.ok());
  Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
  expected(0, 1) = -1, expected(1, 0) = 1;
  EXPECT_LT((*grad - expected).norm(), 1e-5);
}

TEST(CurvatureVector, UniformFlowHasNone) {
  const integrate::SteadyVelocitySource source = Source(testing::SampleField(
      {9, 9, 9}, {0, 0, 0}, {0.125, 0.125, 0.125}, [](const Vec3&) { return Vec3(1, 0.5, 0.25); }));
  absl::StatusOr<Vec3> kappa = CurvatureVector(source, Vec3(0.3, 0.61, 0.5), 0);
  ASSERT_TRUE(kappa.ok()) << kappa.status();
  EXPECT_LT(kappa->norm(), 1e-9);
  // Nothing to integrate: every placement is dropped, and said so.
  BaselineParams params{.count = 3, .width = 0.4};
  absl::StatusOr<SeedCurves> curves =
      Edmunds2012Curves(source, PlaneAt(source, Vec3(0.5, 0.5, 0.5), 0.2, 5), params);
  ASSERT_TRUE(curves.ok()) << curves.status();
  EXPECT_TRUE(curves->curves.empty());
  EXPECT_EQ(curves->dropped, 3);
  EXPECT_FALSE(CurvatureVector(source, Vec3(3, 0, 0), 0).ok());  // outside the domain
}

TEST(Edmunds2011, LinearNormalVelocityGivesStraightIsoLinesAtTheLevel) {
  const integrate::SteadyVelocitySource source = LinearNormalFlow();
  const Vec3 point(0.05, 0.03, 0.0);
  const SeedingPlane plane = PlaneAt(source, point, 0.5, 21);
  const double s0 = VelocityAt(source, point).dot(plane.normal);
  absl::StatusOr<SeedCurves> one = Edmunds2011Curves(source, plane, {.count = 1, .width = 0.6});
  ASSERT_TRUE(one.ok()) << one.status();
  ASSERT_EQ(one->curves.size(), 1u);
  EXPECT_EQ(one->slots[0], 0);
  EXPECT_DOUBLE_EQ(one->iso_values[0], s0);
  const std::vector<Vec3>& c = one->curves[0];
  EXPECT_LT(Straightness(c), 1e-6);
  EXPECT_LT(DistanceTo(c, point), 1e-6);  // the level of s(point) passes through the point
  EXPECT_NEAR(ArcLength(c), 0.6, 1e-9);
  // Centred: width / 2 of it on either side of the point.
  EXPECT_NEAR((c.front() - one->centres[0]).norm(), 0.3, 1e-9);
  EXPECT_NEAR((c.back() - one->centres[0]).norm(), 0.3, 1e-9);
  for (const Vec3& p : c) {
    EXPECT_NEAR(VelocityAt(source, p).dot(plane.normal), s0, 1e-6);
    EXPECT_NEAR((p - plane.centre).dot(plane.normal), 0, 1e-12);  // on the plane
  }
}

TEST(Edmunds2011, FiveLevelsSpreadOverTheRange) {
  const integrate::SteadyVelocitySource source = LinearNormalFlow();
  const Vec3 point(0.05, 0.03, 0.0);
  const SeedingPlane plane = PlaneAt(source, point, 0.5, 21);
  absl::StatusOr<SeedCurves> five = Edmunds2011Curves(source, plane, {.count = 5, .width = 0.3});
  ASSERT_TRUE(five.ok()) << five.status();
  ASSERT_EQ(five->curves.size(), 5u);
  EXPECT_EQ(five->dropped, 0);
  EXPECT_EQ(five->slots, (std::vector<int>{0, 1, 2, 3, 4}));
  // The levels s0 + k delta in the order 0, +1, -1, +2, -2, delta = range / 6.
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const Vec3& p : plane.Nodes()) {
    const double s = VelocityAt(source, p).dot(plane.normal);
    lo = std::min(lo, s), hi = std::max(hi, s);
  }
  const double delta = (hi - lo) / 6, s0 = five->iso_values[0];
  const int k[] = {0, 1, -1, 2, -2};
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(five->iso_values[i], s0 + k[i] * delta, 1e-12);
    EXPECT_LT(Straightness(five->curves[i]), 1e-6);
    EXPECT_NEAR(ArcLength(five->curves[i]), 0.3, 1e-9);
    for (const Vec3& p : five->curves[i])
      EXPECT_NEAR(VelocityAt(source, p).dot(plane.normal), five->iso_values[i], 1e-6);
  }
  // Parallel lines at distinct levels are disjoint: their centres are apart.
  for (size_t i = 0; i < 5; ++i)
    for (size_t j = i + 1; j < 5; ++j)
      EXPECT_GT(DistanceTo(five->curves[j], five->centres[i]), 1e-3);
  EXPECT_LT(DistanceTo(five->curves[0], point), 1e-6);
}

TEST(Edmunds2011, MissingNodesLeaveTheLevelsIntact) {
  // In the rotation u . n = x n_y - y n_x, linear again; the plane (half side 1.2 along z)
  // reaches past the domain's z in [-1, 1], so its outer rows of nodes have no velocity.
  const integrate::SteadyVelocitySource source = Rotation();
  const Vec3 point(1.0, 0.2, 0.1);
  const SeedingPlane plane = PlaneAt(source, point, 1.2, 33);
  absl::StatusOr<SeedCurves> three = Edmunds2011Curves(source, plane, {.count = 3, .width = 1});
  ASSERT_TRUE(three.ok()) << three.status();
  ASSERT_FALSE(three->curves.empty());
  EXPECT_EQ(three->slots[0], 0);
  EXPECT_LT(DistanceTo(three->curves[0], point), 0.01);
  for (size_t i = 0; i < three->curves.size(); ++i) EXPECT_LT(Straightness(three->curves[i]), 1e-5);
  for (size_t i = 0; i < three->curves.size(); ++i)
    for (const Vec3& p : three->curves[i])
      EXPECT_NEAR(VelocityAt(source, p).dot(plane.normal), three->iso_values[i], 1e-5);
}

TEST(Edmunds2012, RotationCurveIsRadialThroughThePoint) {
  const integrate::SteadyVelocitySource source = Rotation();
  const Vec3 point(1.0, 0.0, 0.1);
  const SeedingPlane plane = PlaneAt(source, point, 0.3, 9);
  absl::StatusOr<SeedCurves> one = Edmunds2012Curves(source, plane, {.count = 1, .width = 1});
  ASSERT_TRUE(one.ok()) << one.status();
  ASSERT_EQ(one->curves.size(), 1u);
  const std::vector<Vec3>& c = one->curves[0];
  EXPECT_EQ(one->centres[0], point);
  EXPECT_LT(DistanceTo(c, point), 1e-12);
  EXPECT_NEAR(ArcLength(c), 1.0, 1e-9);
  EXPECT_LT(WorstAlignmentWithFlow(source, c), 1e-5);
  // The curvature of a rotation is radial: the curve is the ray from the axis, r in [0.5, 1.5].
  for (const Vec3& p : c) {
    EXPECT_NEAR(p.y(), 0, 1e-5);
    EXPECT_NEAR(p.z(), 0.1, 1e-9);
  }
  EXPECT_NEAR(std::min(c.front().x(), c.back().x()), 0.5, 1e-5);
  EXPECT_NEAR(std::max(c.front().x(), c.back().x()), 1.5, 1e-5);
}

TEST(Edmunds2012, FurtherCurvesStartAlongTheBinormal) {
  const integrate::SteadyVelocitySource source = Rotation();
  const Vec3 point(1.0, 0.0, 0.1);
  const SeedingPlane plane = PlaneAt(source, point, 0.3, 9);
  absl::StatusOr<SeedCurves> three = Edmunds2012Curves(source, plane, {.count = 3, .width = 1});
  ASSERT_TRUE(three.ok()) << three.status();
  ASSERT_EQ(three->curves.size(), 3u);
  EXPECT_EQ(three->slots, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(three->centres[0], point);
  // b = normalize(u x kappa) is the rotation axis: seeds 2 half_side / 3 = 0.2 up and down.
  std::set<double> heights;
  for (size_t i = 0; i < 3; ++i) {
    const Vec3 seed = three->centres[i];
    EXPECT_NEAR(seed.x(), 1, 1e-6);
    EXPECT_NEAR(seed.y(), 0, 1e-6);
    heights.insert(std::round(seed.z() * 1e6) / 1e6);
    EXPECT_LT(WorstAlignmentWithFlow(source, three->curves[i]), 1e-5);
    EXPECT_LT(DistanceTo(three->curves[i], seed), 1e-12);
  }
  EXPECT_EQ(heights, (std::set<double>{-0.1, 0.1, 0.3}));
  // A spacing that runs off the top of the domain (z = 1) takes the seeds from below instead.
  absl::StatusOr<SeedCurves> low =
      Edmunds2012Curves(source, plane, {.count = 4, .width = 1, .spacing = 0.5});
  ASSERT_TRUE(low.ok()) << low.status();
  ASSERT_EQ(low->curves.size(), 4u);
  EXPECT_EQ(low->slots, (std::vector<int>{0, 1, 2, 4}));
  EXPECT_NEAR(low->centres[1].z(), 0.6, 1e-6);
  EXPECT_NEAR(low->centres[2].z(), -0.4, 1e-6);
  EXPECT_NEAR(low->centres[3].z(), -0.9, 1e-6);
}

TEST(Edmunds2012, AbcCurvesAreOrthogonalToTheFlow) {
  const integrate::SteadyVelocitySource source = Source(testing::AbcField(64));
  const Vec3 point(3.1, 2.2, 1.3);
  const SeedingPlane plane = PlaneAt(source, point, 0.5, 9);
  absl::StatusOr<SeedCurves> five = Edmunds2012Curves(source, plane, {.count = 5, .width = 1});
  ASSERT_TRUE(five.ok()) << five.status();
  ASSERT_EQ(five->curves.size(), 5u);
  EXPECT_EQ(five->slots[0], 0);
  EXPECT_LT(DistanceTo(five->curves[0], point), 1e-12);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_GT(ArcLength(five->curves[i]), 0.5);
    // kappa is orthogonal to u by construction; what is left is the step and trilinear error.
    EXPECT_LT(WorstAlignmentWithFlow(source, five->curves[i]), 0.025) << i;  // 0.014 measured
    for (size_t j = 0; j < i; ++j)
      EXPECT_GT((five->centres[i] - five->centres[j]).norm(), 0.1) << i << " " << j;
  }
}

TEST(Baselines, RefuseBadParametersNamingTheField) {
  const integrate::SteadyVelocitySource source = Rotation();
  const SeedingPlane plane = PlaneAt(source, Vec3(1, 0, 0), 0.3, 9);
  for (auto run : {&Edmunds2011Curves, &Edmunds2012Curves}) {
    auto message = [&](const BaselineParams& p) {
      absl::StatusOr<SeedCurves> r = run(source, plane, p);
      EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << r.status();
      return std::string(r.status().message());
    };
    EXPECT_NE(message({.count = 0, .width = 1}).find("count"), std::string::npos);
    EXPECT_NE(message({.count = 65, .width = 1}).find("count"), std::string::npos);
    EXPECT_NE(message({.count = 2, .width = 0}).find("width"), std::string::npos);
    EXPECT_NE(message({.count = 2, .width = NAN}).find("width"), std::string::npos);
    EXPECT_NE(message({.count = 2, .width = 1, .step = -1}).find("step"), std::string::npos);
    SeedingPlane outside = plane;
    outside.centre = Vec3(5, 0, 0);
    absl::StatusOr<SeedCurves> r = run(source, outside, {.count = 1, .width = 1});
    EXPECT_EQ(r.status().code(), absl::StatusCode::kFailedPrecondition);
    EXPECT_NE(r.status().message().find("point"), std::string::npos) << r.status();
  }
}

}  // namespace
}  // namespace clearflow::seeding
