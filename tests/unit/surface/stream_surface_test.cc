#include "common/surface/stream_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/surface/mesh_quality.h"
#include "common/surface/surface_curves.h"
#include "tests/unit/integrate/test_fields.h"

namespace clearflow::surface {
namespace {

using integrate::SteadyVelocitySource;

SteadyVelocitySource Steady(std::shared_ptr<field::Snapshot> s) {
  return *SteadyVelocitySource::Make(std::move(s));
}

SeedingCurve Line(const Vec3& a, const Vec3& b, int samples) {
  return *SeedingCurve::FromPolyline({a, b}, samples);
}

// The largest "time" value, i.e. the last front's time as stored (float).
double LastTime(const mesh::PolyData& m) {
  const mesh::DataArray* t = m.FindPointArray("time");
  return *std::max_element(t->values.begin(), t->values.end());
}

// Every triangle is counter-clockwise in the (q, time) parameter plane, the mesh is
// manifold and consistently oriented, and each boundary edge lies on the parameter domain's
// boundary (q = 0, q = 1, the seeding curve or the last front): no cracks or T-junctions.
// (Fronts of equal arc length are not isochrones, so check_time_orientation is off for them.)
void ExpectWellFormed(const mesh::PolyData& m, double last_time, bool check_boundary = true,
                      bool check_time_orientation = true) {
  const mesh::DataArray* q = m.FindPointArray("q");
  const mesh::DataArray* t = m.FindPointArray("time");
  ASSERT_TRUE(q && t);
  int64_t flipped = 0;
  for (const auto& tri : m.triangles) {
    const double q0 = q->values[size_t(tri[0])], t0 = t->values[size_t(tri[0])];
    const double a = (q->values[size_t(tri[1])] - q0) * (t->values[size_t(tri[2])] - t0) -
                     (q->values[size_t(tri[2])] - q0) * (t->values[size_t(tri[1])] - t0);
    flipped += !(a > 0);
  }
  if (check_time_orientation) {
    EXPECT_EQ(flipped, 0);
  }
  const EdgeTopology topo = ComputeEdgeTopology(m);
  EXPECT_EQ(topo.nonmanifold, 0);
  EXPECT_EQ(topo.inconsistent, 0);
  EXPECT_GT(topo.interior, 0);
  if (!check_boundary) return;
  int64_t bad = 0;
  for (const auto& e : topo.boundary) {
    const float qa = q->values[size_t(e[0])], qb = q->values[size_t(e[1])];
    const float ta = t->values[size_t(e[0])], tb = t->values[size_t(e[1])];
    const bool on = (qa == 0 && qb == 0) || (qa == 1 && qb == 1) || (ta == 0 && tb == 0) ||
                    (std::abs(ta - last_time) < 1e-5 && std::abs(tb - last_time) < 1e-5);
    bad += !on;
  }
  EXPECT_EQ(bad, 0) << "boundary edges inside the parameter domain";
}

// The stream surface of a rigid rotation seeded on a radial segment [r0, r1] is, after one
// period, the annulus of area pi (r1^2 - r0^2).
TEST(StreamSurface, RotationGivesAnAnnulusOfExactArea) {
  const SteadyVelocitySource src = Steady(testing::RotationField());
  StreamSurfaceParams p;
  p.integrator.step_size = 0.01;
  p.front_step_time = 0.05;
  p.max_time = 2 * M_PI;
  p.max_edge_length = 0.05;
  absl::StatusOr<IntegralSurface> s = StreamSurface(src, Line({0.3, 0, 0}, {1, 0, 0}, 8), p);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->end, SurfaceEnd::kMaxTime);
  const MeshQuality q = ComputeQuality(s->mesh, p.max_edge_length);
  const double exact = M_PI * (1.0 - 0.09);
  EXPECT_NEAR(q.area, exact, 2e-3 * exact);
  EXPECT_EQ(q.degenerate, 0);
  // Front edges stay <= the target; diagonals of the ~square cells reach sqrt(2) of it.
  EXPECT_LE(q.max_edge_over_target, 1.5);
  EXPECT_GT(q.min_angle_deg, 10.0);
  ExpectWellFormed(s->mesh, float(2 * M_PI));
  // Every vertex stays at its seed radius: r = 0.3 + 0.7 q.
  const mesh::DataArray* qa = s->mesh.FindPointArray("q");
  for (size_t v = 0; v < s->mesh.points.size(); ++v)
    ASSERT_NEAR(s->mesh.points[v].head<2>().cast<double>().norm(), 0.3 + 0.7 * qa->values[v], 1e-5);
}

// u = (1, y, 0) stretches the front like exp(t): particles are inserted, the surface stays
// crack-free and its area is 0.2 (e^T - 1) for a seed segment y in [-0.1, 0.1].
TEST(StreamSurface, DivergingFlowInsertsParticlesWithoutCracks) {
  auto f = testing::SampleField({33, 33, 5}, {-2, -2, -0.25}, {0.125, 0.125, 0.125},
                                [](const Vec3& x) { return Vec3(1, x.y(), 0); });
  StreamSurfaceParams p;
  p.integrator.step_size = 0.01;
  p.front_step_time = 0.04;
  p.max_time = 2.0;
  p.max_edge_length = 0.04;
  absl::StatusOr<IntegralSurface> s =
      StreamSurface(Steady(f), Line({-1.5, -0.1, 0}, {-1.5, 0.1, 0}, 3), p);
  ASSERT_TRUE(s.ok()) << s.status();
  const MeshQuality q = ComputeQuality(s->mesh, p.max_edge_length);
  const double exact = 0.2 * (std::exp(2.0) - 1.0);
  EXPECT_NEAR(q.area, exact, 5e-3 * exact);
  EXPECT_LE(q.max_edge_over_target, 1.5);
  ExpectWellFormed(s->mesh, 2.0f);
  // The last front (a time line) is sampled at most max_edge_length apart.
  absl::StatusOr<std::vector<SurfaceCurve>> tl = ExtractTimeLine(s->mesh, LastTime(s->mesh));
  ASSERT_TRUE(tl.ok());
  ASSERT_EQ(tl->size(), 1u);
  EXPECT_NEAR((*tl)[0].points.front().y(), -0.1 * std::exp(2.0), 1e-4);
  EXPECT_NEAR((*tl)[0].points.back().y(), 0.1 * std::exp(2.0), 1e-4);
  for (size_t i = 1; i < (*tl)[0].points.size(); ++i)
    EXPECT_LE(((*tl)[0].points[i] - (*tl)[0].points[i - 1]).norm(), p.max_edge_length * 1.01);
}

// u = (1, -y, 0) contracts the front: particles are removed, still without cracks.
TEST(StreamSurface, ConvergingFlowRemovesParticles) {
  auto f = testing::SampleField({33, 33, 5}, {-2, -2, -0.25}, {0.125, 0.125, 0.125},
                                [](const Vec3& x) { return Vec3(1, -x.y(), 0); });
  StreamSurfaceParams p;
  p.integrator.step_size = 0.01;
  p.front_step_time = 0.04;
  p.max_time = 3.0;
  p.max_edge_length = 0.04;
  absl::StatusOr<IntegralSurface> s =
      StreamSurface(Steady(f), Line({-1.5, -1, 0}, {-1.5, 1, 0}, 51), p);
  ASSERT_TRUE(s.ok()) << s.status();
  ExpectWellFormed(s->mesh, 3.0f);
  const MeshQuality q = ComputeQuality(s->mesh, p.max_edge_length);
  EXPECT_NEAR(q.area, 2.0 * (1 - std::exp(-3.0)), 5e-3);
  absl::StatusOr<std::vector<SurfaceCurve>> tl = ExtractTimeLine(s->mesh, LastTime(s->mesh));
  ASSERT_EQ(tl->size(), 1u);
  // 51 seeds on a front now 0.1 wide: without removal all 51 would remain, 0.002 apart.
  // Removal keeps neighbours above ~coarsen_ratio * max_edge_length / 2 = 0.005 (less the
  // contraction of the last steps).
  EXPECT_LT((*tl)[0].points.size(), 35u);
  for (size_t i = 1; i < (*tl)[0].points.size(); ++i)
    EXPECT_GE(((*tl)[0].points[i] - (*tl)[0].points[i - 1]).norm(), 0.0035);
}

// Streamlines and time lines extracted from the mesh stay close to directly integrated ones.
TEST(StreamSurface, ExtractedCurvesMatchDirectIntegration) {
  const SteadyVelocitySource src = Steady(testing::AbcField(64));
  const SeedingCurve curve = Line({1, 2, M_PI}, {5, 2, M_PI}, 40);
  StreamSurfaceParams p;
  p.integrator.step_size = 0.01;
  p.front_step_time = 0.02;
  p.max_time = 1.2;
  p.max_edge_length = 0.05;
  absl::StatusOr<IntegralSurface> s = StreamSurface(src, curve, p);
  ASSERT_TRUE(s.ok()) << s.status();
  ExpectWellFormed(s->mesh, 1.2f, /*check_boundary=*/false);
  integrate::CurveParams cp;
  cp.integrator.step_size = 0.001;
  cp.integrator.max_steps = 100000;
  for (double q : {0.137, 0.5, 0.811}) {
    absl::StatusOr<std::vector<SurfaceCurve>> sl = ExtractStreamline(s->mesh, q);
    ASSERT_TRUE(sl.ok());
    ASSERT_GE(sl->size(), 1u);
    const SurfaceCurve& c = (*sl)[0];
    EXPECT_NEAR(c.order.front(), 0.0, 1e-6);
    absl::StatusOr<integrate::CurveSet> direct =
        integrate::TraceStreamlines(src, std::vector<Vec3>{curve.At(q)}, cp);
    const auto& dv = direct->curves[0].vertices;
    double worst = 0;
    for (size_t i = 0; i < c.points.size(); ++i) {
      const double t = c.order[i];
      const size_t k = std::min(dv.size() - 1, size_t(std::lround(t / 0.001)));
      if (std::abs(dv[k].time - t) > 1e-3) continue;  // the direct line ended earlier
      worst = std::max(worst, (dv[k].position - c.points[i]).norm());
    }
    EXPECT_LT(worst, 5e-3) << "q=" << q;
  }
  // The front at xi = 1.0 against particles advected straight from the seeding curve.
  absl::StatusOr<std::vector<SurfaceCurve>> tl = ExtractTimeLine(s->mesh, 1.0);
  ASSERT_TRUE(tl.ok());
  ASSERT_GE(tl->size(), 1u);
  cp.integrator.max_time = 1.0;
  int checked = 0;
  for (const SurfaceCurve& c : *tl)
    for (size_t i = 0; i < c.points.size(); i += 11) {
      absl::StatusOr<integrate::CurveSet> direct =
          integrate::TraceStreamlines(src, std::vector<Vec3>{curve.At(c.order[i])}, cp);
      const integrate::Curve& d = direct->curves[0];
      if (d.termination_forward != integrate::Termination::kMaxTime) continue;
      EXPECT_LT((d.vertices.back().position - c.points[i]).norm(), 5e-3);
      ++checked;
    }
  EXPECT_GT(checked, 5);
}

// An obstacle (masked points) tears the surface of a uniform flow into two sheets; leaving
// the domain ends the particles on the boundary.
TEST(StreamSurface, TearsAtInvalidRegionsAndEndsOnTheBoundary) {
  auto f = testing::SampleField({17, 17, 3}, {0, 0, -0.125}, {0.125, 0.125, 0.125},
                                [](const Vec3&) { return Vec3(1, 0, 0); });
  f->valid.assign(size_t(f->grid.NumPoints()), 1);
  for (int64_t k = 0; k < 3; ++k)
    for (int64_t j = 7; j <= 9; ++j)
      for (int64_t i = 6; i <= 8; ++i) f->valid[size_t(f->grid.Index(i, j, k))] = 0;
  StreamSurfaceParams p;
  p.integrator.step_size = 0.02;
  p.front_step_time = 0.05;
  p.max_time = 5.0;
  p.max_edge_length = 0.05;
  absl::StatusOr<IntegralSurface> s =
      StreamSurface(Steady(f), Line({0.2, 0.3, 0}, {0.2, 1.7, 0}, 10), p);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->end, SurfaceEnd::kAllTerminated);
  double max_x = 0;
  for (const auto& pt : s->mesh.points) {
    max_x = std::max(max_x, double(pt.x()));
    // Nothing inside cells that touch the obstacle (x in (0.625, 1.125), y in (0.75, 1.25)).
    EXPECT_FALSE(pt.x() > 0.626 && pt.x() < 1.124 && pt.y() > 0.751 && pt.y() < 1.249)
        << pt.transpose();
  }
  EXPECT_NEAR(max_x, 2.0, 1e-5);
  absl::StatusOr<std::vector<SurfaceCurve>> tl = ExtractTimeLine(s->mesh, 1.5);
  ASSERT_TRUE(tl.ok());
  EXPECT_EQ(tl->size(), 2u);  // two sheets behind the obstacle
  ExpectWellFormed(s->mesh, 5.0f, /*check_boundary=*/false);
}

// A slanted seed line in uniform flow: particles leave the domain (x = 2) after every
// possible fraction of a front step. A particle that dies within coarsen_ratio x
// max_edge_length of its front vertex adds no vertex there (it would form a needle with its
// neighbours), so no edge is shorter than that and no triangle is a sliver; the surface
// still ends within that distance of the boundary.
TEST(StreamSurface, NoNeedlesWhereTheSurfaceLeavesTheDomain) {
  auto f = testing::SampleField({17, 17, 3}, {0, 0, -0.125}, {0.125, 0.125, 0.125},
                                [](const Vec3&) { return Vec3(1, 0, 0); });
  StreamSurfaceParams p;
  p.integrator.step_size = 0.01;
  p.front_step_time = 0.05;
  p.max_time = 5.0;
  p.max_edge_length = 0.05;
  absl::StatusOr<IntegralSurface> s =
      StreamSurface(Steady(f), Line({0.2, 0.3, 0}, {0.537, 1.7, 0}, 30), p);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->end, SurfaceEnd::kAllTerminated);
  const MeshQuality q = ComputeQuality(s->mesh, p.max_edge_length);
  EXPECT_GT(q.min_angle_deg, 10.0);
  EXPECT_EQ(q.degenerate, 0);
  double max_x = 0;
  for (const auto& pt : s->mesh.points) max_x = std::max(max_x, double(pt.x()));
  EXPECT_GT(max_x, 2.0 - p.coarsen_ratio * p.max_edge_length);
  EXPECT_LE(max_x, 2.0 + 1e-6);
  ExpectWellFormed(s->mesh, 5.0f, /*check_boundary=*/false);
}

// Radial expansion u = (x, y, 0) from a quarter circle of radius r0: the front at time t is
// the circle of radius r0 e^t, and inserted particles must land on it. From the chord of the
// previous front they would start r (1 - cos(dtheta / 2)) ~ 1e-3 r inside and stay there;
// interpolated in q through four neighbours they start within ~1e-6 r.
TEST(StreamSurface, InsertedParticlesStayOnCurvedFronts) {
  auto f = testing::SampleField({33, 33, 5}, {-2, -2, -0.25}, {0.125, 0.125, 0.125},
                                [](const Vec3& x) { return Vec3(x.x(), x.y(), 0.0); });
  const double r0 = 0.5;
  std::vector<Vec3> arc;
  for (int k = 0; k <= 4000; ++k) {
    const double a = 0.5 * M_PI * k / 4000;
    arc.emplace_back(r0 * std::cos(a), r0 * std::sin(a), 0.0);
  }
  StreamSurfaceParams p;
  p.integrator.step_size = 0.01;
  p.front_step_time = 0.05;
  p.max_time = 1.2;
  p.max_edge_length = 0.05;
  absl::StatusOr<IntegralSurface> s =
      StreamSurface(Steady(f), *SeedingCurve::FromPolyline(arc, 8), p);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->end, SurfaceEnd::kMaxTime);
  const mesh::DataArray* t = s->mesh.FindPointArray("time");
  const mesh::DataArray* q = s->mesh.FindPointArray("q");
  ASSERT_TRUE(t && q);
  double worst = 0;
  int64_t on_last_front = 0;
  for (size_t v = 0; v < s->mesh.points.size(); ++v) {
    const double r = s->mesh.points[v].cast<double>().head<2>().norm();
    const double exact = r0 * std::exp(double(t->values[v]));
    worst = std::max(worst, std::abs(r - exact) / exact);
    on_last_front += std::abs(t->values[v] - 1.2f) < 1e-5f;
  }
  EXPECT_LT(worst, 1e-4);
  // The last front (length ~2.6) is refined to max_edge_length: far more particles than the
  // 8 samples' initial refinement (~16).
  EXPECT_GT(on_last_front, 50);
  ExpectWellFormed(s->mesh, 1.2f);
}

TEST(StreamSurface, ThreadCountDoesNotChangeTheMesh) {
  const SteadyVelocitySource src = Steady(testing::AbcField(48));
  StreamSurfaceParams p;
  p.integrator.step_size = 0.02;
  p.front_step_time = 0.04;
  p.max_time = 1.0;
  p.max_edge_length = 0.08;
  const SeedingCurve curve = Line({1, 2, M_PI}, {5, 2, M_PI}, 30);
  p.num_threads = 1;
  absl::StatusOr<IntegralSurface> a = StreamSurface(src, curve, p);
  p.num_threads = 2;
  absl::StatusOr<IntegralSurface> b = StreamSurface(src, curve, p);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->mesh.points, b->mesh.points);
  EXPECT_EQ(a->mesh.triangles, b->mesh.triangles);
}

// In the sheared ABC flow isochrone fronts tilt towards the flow and the strips between them
// flatten; equal-arc-length fronts keep the triangles far better shaped, still well formed.
TEST(StreamSurface, ArcLengthFrontsAvoidSliversInShear) {
  const SteadyVelocitySource src = Steady(testing::AbcField(48));
  const SeedingCurve curve = Line({1, 2, M_PI}, {5, 2, M_PI}, 40);
  StreamSurfaceParams p;
  p.integrator.step_size = 0.02;
  p.front_step_time = 0.025;
  p.max_time = 2.5;
  p.max_edge_length = 0.05;
  absl::StatusOr<IntegralSurface> by_time = StreamSurface(src, curve, p);
  p.front_advance = FrontAdvance::kArcLength;
  p.front_step_length = 0.05;
  p.max_length = 5.0;
  absl::StatusOr<IntegralSurface> by_length = StreamSurface(src, curve, p);
  ASSERT_TRUE(by_time.ok() && by_length.ok());
  const MeshQuality qt = ComputeQuality(by_time->mesh, p.max_edge_length);
  const MeshQuality ql = ComputeQuality(by_length->mesh, p.max_edge_length);
  EXPECT_GT(ql.angle_median_deg, 2 * qt.angle_median_deg);
  EXPECT_GT(ql.angle_median_deg, 20.0);
  ExpectWellFormed(by_length->mesh, 0, /*check_boundary=*/false,
                   /*check_time_orientation=*/false);
  // Each vertex's time is its own: along the q = 0.5 streamline it matches direct tracing.
  absl::StatusOr<std::vector<SurfaceCurve>> sl = ExtractStreamline(by_length->mesh, 0.5);
  ASSERT_TRUE(sl.ok() && !sl->empty());
  integrate::CurveParams cp;
  cp.integrator.step_size = 0.001;
  cp.integrator.max_steps = 100000;
  absl::StatusOr<integrate::CurveSet> direct =
      integrate::TraceStreamlines(src, std::vector<Vec3>{curve.At(0.5)}, cp);
  const auto& dv = direct->curves[0].vertices;
  const SurfaceCurve& c = (*sl)[0];
  for (size_t i = 0; i < c.points.size(); i += 5) {
    const size_t k = std::min(dv.size() - 1, size_t(std::lround(c.order[i] / 0.001)));
    if (std::abs(dv[k].time - c.order[i]) > 1e-3) continue;
    EXPECT_LT((dv[k].position - c.points[i]).norm(), 1e-2) << "t=" << c.order[i];
  }
}

TEST(StreamSurface, BadInput) {
  EXPECT_EQ(SeedingCurve::FromPolyline({Vec3(1, 1, 1), Vec3(1, 1, 1)}, 10).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(SeedingCurve::FromPolyline({Vec3(0, 0, 0)}, 10).ok());
  EXPECT_FALSE(SeedingCurve::FromPolyline({Vec3(0, 0, 0), Vec3(NAN, 0, 0)}, 10).ok());
  EXPECT_FALSE(SeedingCurve::FromPolyline({Vec3(0, 0, 0), Vec3(1, 0, 0)}, 1).ok());
  StreamSurfaceParams p;
  p.front_step_time = 0;
  EXPECT_EQ(p.Validate().code(), absl::StatusCode::kInvalidArgument);
  p.front_step_time = 1e-9;
  p.max_time = 100;
  EXPECT_NE(p.Validate().message().find("1000000"), std::string::npos);
  p = StreamSurfaceParams();
  p.max_vertices = int64_t(1) << 40;
  EXPECT_EQ(p.Validate().code(), absl::StatusCode::kInvalidArgument);
  p = StreamSurfaceParams();
  p.direction = integrate::Direction::kBoth;
  EXPECT_FALSE(p.Validate().ok());
  // A seeding curve entirely outside the domain gives an empty surface, not an error.
  const SteadyVelocitySource src = Steady(testing::RotationField());
  absl::StatusOr<IntegralSurface> s =
      StreamSurface(src, Line({5, 5, 5}, {6, 5, 5}, 4), StreamSurfaceParams());
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->mesh.triangles.empty());
  EXPECT_EQ(s->end, SurfaceEnd::kAllTerminated);
}

}  // namespace
}  // namespace clearflow::surface
