// The integration time of length-unit steps (StepUnit::kLength) against analytic times:
// integrated with the position (LengthModeTime::kQuadrature, the default) it has the method's
// order; VTK's start-speed rule (kVtkStartSpeed) stays available, first order; and a curve
// with a time limit ends on it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/integrate/curve_tracer.h"
#include "common/integrate/integral_curves.h"
#include "tests/unit/integrate/test_fields.h"

namespace clearflow::integrate {
namespace {

using math::Vec3;

// u = (1 + x, 0, 0) on x in [0, 2]: the speed triples along the line. A particle from x0 is at
// x(t) = (1 + x0) e^t - 1, so the time at x is ln((1 + x) / (1 + x0)). Linear, with values
// exact in float32 at the 1/8-spaced points: the grid's trilinear interpolant is the field.
SteadyVelocitySource Stretch() {
  auto s = testing::SampleField({17, 3, 3}, {0, -0.125, -0.125}, {0.125, 0.125, 0.125},
                                [](const Vec3& x) { return Vec3(1 + x.x(), 0, 0); });
  return *SteadyVelocitySource::Make(std::move(s));
}

double ExactTime(double x, double x0) { return std::log((1 + x) / (1 + x0)); }

CurveParams LengthParams(Method m) {
  CurveParams p;
  p.integrator.method = m;
  p.integrator.step_unit = StepUnit::kLength;
  p.integrator.step_size = 0.01;
  p.integrator.min_step_size = 1e-4;
  p.integrator.max_step_size = 0.01;
  p.integrator.max_steps = 10'000;
  return p;
}

// The largest |time - exact time| over a curve's vertices.
double WorstTimeError(const Curve& c, double x0) {
  double worst = 0.0;
  for (const CurveVertex& v : c.vertices)
    worst = std::max(worst, std::abs(v.time - ExactTime(v.position.x(), x0)));
  return worst;
}

// dt/ds = 1 / (1 + x) is integrated by RK4's stages as Simpson's rule: per step
// h^5 / 2880 |f''''| <= 1e-13 at h = 0.01, ~1e-11 over the 170 steps to the boundary (the
// last one a bisection probe). VTK's rule, h / |u(x_n)|, errs by h^2 / 2 |f'| per step:
// ~4e-3 by the boundary.
TEST(LengthModeTime, QuadratureHasTheMethodsOrder) {
  const SteadyVelocitySource src = Stretch();
  const double x0 = 0.1;
  for (Method m : {Method::kRK4, Method::kRK45}) {
    SCOPED_TRACE(::testing::Message() << "method " << int(m));
    for (Direction d : {Direction::kForward, Direction::kBackward}) {
      const Vec3 seed = d == Direction::kForward ? Vec3(x0, 0, 0) : Vec3(1.9, 0, 0);
      CurveParams p = LengthParams(m);
      p.direction = d;
      absl::StatusOr<CurveSet> set = TraceStreamlines(src, std::vector<Vec3>{seed}, p);
      ASSERT_TRUE(set.ok()) << set.status();
      const Curve& c = set->curves[0];
      EXPECT_EQ(d == Direction::kForward ? c.termination_forward : c.termination_backward,
                Termination::kOutOfDomain);
      ASSERT_GT(c.vertices.size(), 150u);
      // The curve runs to the face it leaves by: x = 2 forward, x = 0 backward.
      EXPECT_NEAR(c.vertices.back().position.x(), d == Direction::kForward ? 2.0 : 0.0, 1e-6);
      EXPECT_LT(WorstTimeError(c, seed.x()), 1e-9);
    }
  }
}

TEST(LengthModeTime, VtkStartSpeedRuleIsKeptOnRequest) {
  const SteadyVelocitySource src = Stretch();
  const double x0 = 0.1;
  CurveParams p = LengthParams(Method::kRK4);
  p.integrator.length_time = LengthModeTime::kVtkStartSpeed;
  p.integrator.end_on_boundary = false;  // every step a full one
  absl::StatusOr<CurveSet> set = TraceStreamlines(src, std::vector<Vec3>{{x0, 0, 0}}, p);
  ASSERT_TRUE(set.ok()) << set.status();
  const std::vector<CurveVertex>& v = set->curves[0].vertices;
  ASSERT_GT(v.size(), 150u);
  // Each step adds h / |u| at its start, exactly as vtkStreamTracer does.
  for (size_t i = 1; i < v.size(); ++i)
    ASSERT_NEAR(v[i].time - v[i - 1].time, 0.01 / v[i - 1].velocity.norm(), 1e-15) << i;
  // First order: the drift from the particle's time is three orders above the quadrature's
  // bound, growing with the distance travelled.
  const double drift = WorstTimeError(set->curves[0], x0);
  EXPECT_GT(drift, 1e-3);
  EXPECT_LT(drift, 1e-2);
  // The positions do not depend on how the time is obtained (a steady field).
  p.integrator.length_time = LengthModeTime::kQuadrature;
  absl::StatusOr<CurveSet> quad = TraceStreamlines(src, std::vector<Vec3>{{x0, 0, 0}}, p);
  ASSERT_TRUE(quad.ok());
  ASSERT_EQ(quad->curves[0].vertices.size(), v.size());
  for (size_t i = 0; i < v.size(); ++i)
    ASSERT_EQ(quad->curves[0].vertices[i].position, v[i].position) << i;
}

// A curve whose time limit falls inside a step: the step is redone to end on the limit, so
// the last vertex is where the particle is at that time (not only labelled so), and no
// vertex reports a time past it.
TEST(LengthModeTime, CurvesEndOnTheirTimeLimit) {
  const SteadyVelocitySource src = Stretch();
  const double x0 = 0.1;
  for (Method m : {Method::kRK4, Method::kRK45}) {
    SCOPED_TRACE(::testing::Message() << "method " << int(m));
    for (double limit : {0.5, 0.123456789}) {
      CurveParams p = LengthParams(m);
      p.integrator.max_time = limit;
      absl::StatusOr<CurveSet> set = TraceStreamlines(src, std::vector<Vec3>{{x0, 0, 0}}, p);
      ASSERT_TRUE(set.ok()) << set.status();
      const Curve& c = set->curves[0];
      EXPECT_EQ(c.termination_forward, Termination::kMaxTime);
      for (const CurveVertex& v : c.vertices) EXPECT_LE(v.time, limit);
      EXPECT_NEAR(c.vertices.back().time, limit, 1e-14);
      EXPECT_NEAR(c.vertices.back().position.x(), (1 + x0) * std::exp(limit) - 1, 1e-9);
      EXPECT_LT(WorstTimeError(c, x0), 1e-9);
    }
  }
}

// u = (1 + t, 0, 0), time-dependent: a length-unit curve has x = x0 + s and dt/ds = 1 / (1 + t),
// so t(s) = sqrt(1 + 2 s) - 1. Every stage must sample the field at its own time (its share
// of the integrated time): stage times at the start speed's rate would leave an O(h^2) error
// per step in the speed the stages see.
struct LinearInTime {
  SampleOutcome operator()(const Vec3&, double t, Vec3* u) const {
    *u = Vec3(1 + t, 0, 0);
    return SampleOutcome::kInside;
  }
};

TEST(LengthModeTime, TimeDependentFieldsAreSampledAtEachStagesTime) {
  const LinearInTime field;
  for (Method m : {Method::kRK4, Method::kRK45}) {
    SCOPED_TRACE(::testing::Message() << "method " << int(m));
    IntegratorParams ip = LengthParams(m).integrator;
    ip.max_length = 2.0;
    const CurveTracer<LinearInTime> tracer(field, ip);
    std::vector<CurveVertex> v;
    const Termination why =
        tracer.Trace(Vec3(0.5, 0, 0), 0.0, 1.0, [&](const CurveVertex& x) { v.push_back(x); });
    EXPECT_EQ(why, Termination::kMaxLength);
    ASSERT_GT(v.size(), 150u);
    double worst = 0.0;
    for (const CurveVertex& x : v) {
      EXPECT_NEAR(x.position.x() - 0.5, x.arc_length, 1e-12);
      worst = std::max(worst, std::abs(x.time - (std::sqrt(1 + 2 * x.arc_length) - 1)));
    }
    EXPECT_LT(worst, 1e-10);
    EXPECT_NEAR(v.back().time, std::sqrt(5.0) - 1, 1e-10);
  }
}

}  // namespace
}  // namespace clearflow::integrate
