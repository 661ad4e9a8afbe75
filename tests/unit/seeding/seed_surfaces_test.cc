// Expressive seeding end to end on analytic flows: on the converging / diverging stream of thesis
// Fig. 4.11 two surfaces seeded near the boundary between the patterns each stay inside one
// pattern (Paper E's first guideline); the baselines give curves of the same shape; bad inputs
// name their field.
#include <gtest/gtest.h>

#include <cmath>

#include "common/analytic/analytic_flow.h"
#include "common/analytic/sampling.h"
#include "common/integrate/velocity_source.h"
#include "common/seeding/curve_surface.h"
#include "common/seeding/dense_streamlines.h"
#include "common/seeding/seed_surfaces.h"
#include "common/status/field_violation.h"

namespace clearflow::seeding {
namespace {

constexpr double kRho0 = 0.35;  // ConvergingDivergingFlow::kRho0: the separatrix cylinder

integrate::SteadyVelocitySource ConvergingDiverging() {
  const analytic::AnalyticFlow* flow = analytic::FindAnalyticFlow("converging_diverging");
  auto snapshot = std::make_shared<field::Snapshot>(analytic::SampleAnalyticFlow(*flow, flow->default_dims(), 0));
  return *integrate::SteadyVelocitySource::Make(std::move(snapshot));
}

double Rho(const Eigen::Vector3d& p) { return std::hypot(p.y(), p.z()); }

SeedSurfacesParams NearTheBoundary() {
  SeedSurfacesParams p;
  p.point = {-0.6, 0.3, 0.0};  // rho 0.3: inside the converging core, 0.05 from the separatrix
  p.count = 2;
  p.width = 0.3;
  p.length = 1.6;
  p.figure.views = 6;
  p.figure.width = p.figure.height = 48;
  return p;
}

TEST(SeedSurfaces, EachSurfaceStaysInsideOneMotionPattern) {
  const integrate::SteadyVelocitySource source = ConvergingDiverging();
  const absl::StatusOr<SeedSurfacesResult> r = SeedSurfaces(source, NearTheBoundary());
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->seed_curves.size(), 2u);
  ASSERT_EQ(r->surfaces.size(), 2u);
  EXPECT_GT(r->streamline_count, 200);
  bool inside_seen = false, outside_seen = false;
  for (size_t k = 0; k < 2; ++k) {
    const std::vector<Eigen::Vector3d>& curve = r->seed_curves[k];
    ASSERT_GE(curve.size(), 2u);
    const bool inside = Rho(curve.front()) < kRho0;
    (inside ? inside_seen : outside_seen) = true;
    double length = 0;
    for (size_t i = 0; i < curve.size(); ++i) {
      if (i) length += (curve[i] - curve[i - 1]).norm();
      EXPECT_EQ(Rho(curve[i]) < kRho0, inside) << "curve " << k << " point " << i << " rho " << Rho(curve[i]);
    }
    EXPECT_GT(length, 0.5 * 0.3) << "curve " << k << " is at least half the width long";
    // The separatrix is invariant: a surface whose curve keeps to one side keeps to it too (up
    // to the integration and the grid: 0.01 is a fifth of a grid spacing of 2 / 63).
    const mesh::PolyData& s = r->surfaces[k];
    ASSERT_GT(s.triangles.size(), 100u);
    for (const math::Vec3f& p : s.points) {
      const double rho = Rho(p.cast<double>());
      if (inside) {
        EXPECT_LT(rho, kRho0 + 0.01) << "surface " << k;
      } else {
        EXPECT_GT(rho, kRho0 - 0.01) << "surface " << k;
      }
      if (inside ? rho >= kRho0 + 0.01 : rho <= kRho0 - 0.01) break;
    }
  }
  EXPECT_TRUE(inside_seen && outside_seen) << "the second surface goes to the other pattern (the most dissimilar)";
  // The point of interest lies on the first curve (the tensor line through it).
  double nearest = HUGE_VAL;
  for (const Eigen::Vector3d& p : r->seed_curves[0]) nearest = std::min(nearest, (p - NearTheBoundary().point).norm());
  EXPECT_LT(nearest, 1e-9);
}

TEST(SeedSurfaces, ThePlaneCarriesTheTensorFieldAndTheFiguresAreMeasured) {
  const integrate::SteadyVelocitySource source = ConvergingDiverging();
  const absl::StatusOr<SeedSurfacesResult> r = SeedSurfaces(source, NearTheBoundary());
  ASSERT_TRUE(r.ok()) << r.status();
  for (const char* name : {"lambda_min", "lambda_max", "e_min", "e_max", "u_dot_n"})
    EXPECT_NE(r->plane_mesh.FindPointArray(name), nullptr) << name;
  EXPECT_NEAR(r->plane.normal.dot(Eigen::Vector3d::UnitX()), 1.0, 1e-3) << "normal along the velocity (~x)";
  EXPECT_GT(r->figures.visible_area_fraction, 0.0);
  EXPECT_LE(r->figures.visible_area_fraction, 1.0);
  EXPECT_GE(r->figures.depth_complexity_mean, 1.0);
  EXPECT_GT(r->figures.redundancy, 0.0) << "two surfaces in different patterns lie apart";
  EXPECT_EQ(r->figures.self_intersections, 0) << "stream surfaces of a smooth steady flow do not cross themselves";
}

TEST(SeedSurfaces, TheCacheAnswersACountChange) {
  const integrate::SteadyVelocitySource source = ConvergingDiverging();
  SeedingCache cache;
  SeedSurfacesParams p = NearTheBoundary();
  p.figures = false;
  const absl::StatusOr<SeedSurfacesResult> first = SeedSurfaces(source, p, &cache);
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_FALSE(first->reused_similarity);
  p.count = 3;
  const absl::StatusOr<SeedSurfacesResult> second = SeedSurfaces(source, p, &cache);
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_TRUE(second->reused_similarity);
  EXPECT_EQ(second->seed_curves.size(), 3u);
  EXPECT_EQ(second->seed_curves[0], first->seed_curves[0]) << "the same field gives the same first curve";
  p.width = 0.25;
  const absl::StatusOr<SeedSurfacesResult> third = SeedSurfaces(source, p, &cache);
  ASSERT_TRUE(third.ok()) << third.status();
  EXPECT_FALSE(third->reused_similarity) << "a new width is a new plane";
}

TEST(SeedSurfaces, TheBaselinesGiveCurvesThroughThePoint) {
  const integrate::SteadyVelocitySource source = ConvergingDiverging();
  for (const SeedingMethod m : {SeedingMethod::kEdmunds2011, SeedingMethod::kEdmunds2012}) {
    SeedSurfacesParams p = NearTheBoundary();
    p.method = m;
    p.figures = false;
    const absl::StatusOr<SeedSurfacesResult> r = SeedSurfaces(source, p);
    ASSERT_TRUE(r.ok()) << SeedingMethodName(m) << ": " << r.status();
    ASSERT_GE(r->seed_curves.size(), 1u) << SeedingMethodName(m);
    EXPECT_EQ(r->surfaces.size(), r->seed_curves.size());
    double nearest = HUGE_VAL;
    for (const Eigen::Vector3d& q : r->seed_curves[0]) nearest = std::min(nearest, (q - p.point).norm());
    EXPECT_LT(nearest, 0.02) << SeedingMethodName(m) << ": curve 0 passes by the point";
  }
}

TEST(SeedSurfaces, BadInputsNameTheirField) {
  const integrate::SteadyVelocitySource source = ConvergingDiverging();
  auto field_of = [&](SeedSurfacesParams p) {
    const absl::StatusOr<SeedSurfacesResult> r = SeedSurfaces(source, p);
    EXPECT_FALSE(r.ok());
    const auto violations = status::FieldViolationsOf(r.status());
    return std::pair{r.status().code(), violations.empty() ? std::string() : violations[0].field};
  };
  SeedSurfacesParams p = NearTheBoundary();
  p.point = {5, 0, 0};
  EXPECT_EQ(field_of(p), std::pair(absl::StatusCode::kInvalidArgument, std::string("point")));
  p = NearTheBoundary();
  p.count = 0;
  EXPECT_EQ(field_of(p), std::pair(absl::StatusCode::kInvalidArgument, std::string("count")));
  p.count = kMaxSeedSurfaces + 1;
  EXPECT_EQ(field_of(p), std::pair(absl::StatusCode::kInvalidArgument, std::string("count")));
  p = NearTheBoundary();
  p.width = 0;
  EXPECT_EQ(field_of(p), std::pair(absl::StatusCode::kInvalidArgument, std::string("width")));
  p.width = -1;
  EXPECT_EQ(field_of(p), std::pair(absl::StatusCode::kInvalidArgument, std::string("width")));
  p = NearTheBoundary();
  p.length = NAN;
  EXPECT_EQ(field_of(p), std::pair(absl::StatusCode::kInvalidArgument, std::string("length")));
  p = NearTheBoundary();
  p.grid = 2;
  EXPECT_EQ(field_of(p), std::pair(absl::StatusCode::kInvalidArgument, std::string("grid")));
}

TEST(SeedSurfaces, ZeroVelocityAtThePointIsAFailedPrecondition) {
  // u = (x, -y, 0): a saddle with a stagnation point at the origin.
  auto snapshot = std::make_shared<field::Snapshot>();
  snapshot->grid = field::UniformGrid::Make({9, 9, 9}, {-1, -1, -1}, {0.25, 0.25, 0.25});
  field::PointArray a{"velocity", field::ArrayKind::kVector, {}};
  for (int64_t k = 0; k < 9; ++k)
    for (int64_t j = 0; j < 9; ++j)
      for (int64_t i = 0; i < 9; ++i) {
        a.values.push_back(float(-1 + 0.25 * double(i)));
        a.values.push_back(float(1 - 0.25 * double(j)));
        a.values.push_back(0.0f);
      }
  snapshot->arrays.push_back(std::move(a));
  const integrate::SteadyVelocitySource source = *integrate::SteadyVelocitySource::Make(std::move(snapshot));
  SeedSurfacesParams p;
  p.point = {0, 0, 0};
  const absl::StatusOr<SeedSurfacesResult> r = SeedSurfaces(source, p);
  ASSERT_EQ(r.status().code(), absl::StatusCode::kFailedPrecondition) << r.status();
  EXPECT_NE(r.status().message().find("point"), std::string_view::npos) << r.status();
}

TEST(DenseStreamlines, ResamplingKeepsTheEndsAndSpacing) {
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {1, 2, 0}};
  const std::vector<Eigen::Vector3d> r = ResampleByArcLength(line, 0.5);
  ASSERT_EQ(r.size(), 7u) << "length 3 at spacing 0.5";
  EXPECT_EQ(r.front(), line.front());
  EXPECT_EQ(r.back(), line.back());
  for (size_t i = 1; i < r.size(); ++i) EXPECT_NEAR((r[i] - r[i - 1]).norm(), 0.5, 1e-12) << i;
  EXPECT_TRUE(ResampleByArcLength({line.data(), 1}, 0.5).empty());
}

TEST(CurveSurface, TwoWaySurfaceCoversBothSidesOfTheCurve) {
  const integrate::SteadyVelocitySource source = ConvergingDiverging();
  // On the separatrix cylinder rho = 0.35 the cross flow vanishes: streamlines run straight along x.
  std::vector<Eigen::Vector3d> curve;
  for (const double angle : {0.0, 0.2, 0.4}) curve.emplace_back(0, 0.35 * std::cos(angle), 0.35 * std::sin(angle));
  CurveSurfaceParams p;
  p.half_length = 0.4;
  p.step = 0.03;
  const absl::StatusOr<mesh::PolyData> s = TwoWayStreamSurface(source, curve, p);
  ASSERT_TRUE(s.ok()) << s.status();
  float lo = HUGE_VALF, hi = -HUGE_VALF;
  for (const math::Vec3f& q : s->points) {
    lo = std::min(lo, q.x());
    hi = std::max(hi, q.x());
  }
  EXPECT_NEAR(lo, -0.4, 0.05) << "upstream half (u_x = 1)";
  EXPECT_NEAR(hi, 0.4, 0.05) << "downstream half";
  const mesh::DataArray* time = s->FindPointArray("time");
  ASSERT_NE(time, nullptr);
  const auto [tmin, tmax] = std::minmax_element(time->values.begin(), time->values.end());
  EXPECT_LT(*tmin, -0.3) << "the backward half's time is negative";
  EXPECT_GT(*tmax, 0.3);
}

}  // namespace
}  // namespace clearflow::seeding
