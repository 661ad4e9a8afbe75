// The parameterization of stream surfaces against directly traced streamlines: a vertex with
// q = c must lie on the streamline from curve.At(c), at the point where that streamline is at
// the vertex's "time". Checked on every vertex (the seed samples' q, the initial front's
// refinement, the particles inserted on the way), for fronts of equal time and of equal arc
// length.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "common/integrate/integral_curves.h"
#include "common/surface/stream_surface.h"
#include "tests/unit/integrate/test_fields.h"

namespace clearflow::surface {
namespace {

using integrate::CurveVertex;
using integrate::SteadyVelocitySource;

// The helical spiral u = (0.3 x - y, x + 0.3 y, 0.25): streamlines wind outwards (radius
// r0 e^(0.3 t)), so neighbouring particles separate and get inserted, and the speed grows
// along and across them, so on a front of equal arc length neighbours have different times.
// The field is linear and its samples at the 1/8-spaced points are exact in float32, so the
// grid's trilinear interpolant is the field itself: the surface and the reference see the
// same, smooth field.
SteadyVelocitySource SpiralSource() {
  auto s = testing::SampleField({33, 33, 15}, {-2, -2, -0.25}, {0.125, 0.125, 0.125},
                                [](const Vec3& x) {
                                  return Vec3(0.3 * x.x() - x.y(), x.x() + 0.3 * x.y(), 0.25);
                                });
  return *SteadyVelocitySource::Make(std::move(s));
}

// The streamline from one seed traced in time units by RK45 at a tolerance of 1e-12 with
// steps of at most 0.01, and X(t) between its vertices by cubic Hermite interpolation
// (positions and velocities): ~h^4 / 384 |x''''| < 1e-10 here, far below the checks.
class Reference {
 public:
  Reference(const SteadyVelocitySource& src, const Vec3& seed) {
    integrate::CurveParams cp;
    cp.integrator.method = integrate::Method::kRK45;
    cp.integrator.step_unit = integrate::StepUnit::kTime;
    cp.integrator.step_size = 1e-3;
    cp.integrator.min_step_size = 1e-7;
    cp.integrator.max_step_size = 0.01;
    cp.integrator.abs_tolerance = 1e-12;
    cp.integrator.rel_tolerance = 1e-12;
    cp.integrator.max_steps = 100'000;
    cp.integrator.max_time = 5.0;
    absl::StatusOr<integrate::CurveSet> set =
        integrate::TraceStreamlines(src, std::vector<Vec3>{seed}, cp);
    EXPECT_TRUE(set.ok()) << set.status();
    if (set.ok()) v_ = std::move(set->curves[0].vertices);
  }
  // X(t) and u(X(t)); false past the curve's end.
  bool At(double t, Vec3* x, Vec3* u) const {
    if (v_.size() < 2 || t < 0.0 || t > v_.back().time) return false;
    const auto it = std::upper_bound(v_.begin(), v_.end(), t,
                                     [](double tt, const CurveVertex& c) { return tt < c.time; });
    const size_t i = std::min(size_t(it - v_.begin()), v_.size() - 1) - 1;
    const CurveVertex& a = v_[i];
    const CurveVertex& b = v_[i + 1];
    const double h = b.time - a.time, s = (t - a.time) / h;
    const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
    const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
    *x = h00 * a.position + h10 * h * a.velocity + h01 * b.position + h11 * h * b.velocity;
    const double d00 = 6 * s * (s - 1) / h, d10 = (1 - s) * (1 - 3 * s);
    const double d01 = -d00, d11 = s * (3 * s - 2);
    *u = d00 * a.position + d10 * a.velocity + d01 * b.position + d11 * b.velocity;
    return true;
  }

 private:
  std::vector<CurveVertex> v_;
};

// How far the surface's vertices are from where their (q, time) says they are, split into
// the distance off the streamline (normal to the flow) and the time error (the offset along
// the flow over the speed).
struct Deviation {
  double normal = 0.0;
  double time = 0.0;
  int64_t vertices = 0;
};

struct ParameterizationReport {
  std::map<float, Deviation> by_q;  // per distinct q (as stored: float)
  int64_t unreferenced = 0;         // vertices past their reference's end (none expected)
};

ParameterizationReport Check(const SteadyVelocitySource& src, const SeedingCurve& curve,
                             const mesh::PolyData& m) {
  const mesh::DataArray* q = m.FindPointArray("q");
  const mesh::DataArray* t = m.FindPointArray("time");
  ParameterizationReport r;
  std::map<float, Reference> refs;
  for (size_t v = 0; v < m.points.size(); ++v) {
    const float qv = q->values[v];
    auto it = refs.find(qv);
    if (it == refs.end()) it = refs.emplace(qv, Reference(src, curve.At(double(qv)))).first;
    Vec3 x, u;
    if (!it->second.At(double(t->values[v]), &x, &u)) {
      ++r.unreferenced;
      continue;
    }
    const Vec3 e = m.points[v].cast<double>() - x;
    const Vec3 along = u.normalized();
    Deviation& d = r.by_q[qv];
    d.normal = std::max(d.normal, (e - e.dot(along) * along).norm());
    d.time = std::max(d.time, std::abs(e.dot(along)) / u.norm());
    ++d.vertices;
  }
  return r;
}

// The seeding segment from r = 0.3 to 0.8 on the x axis, 5 samples: q = 0, 1/4, 1/2, 3/4, 1
// are particles from the start; the initial front refines each 0.125 gap into 3 (q = k/12),
// and insertions add q = (2k+1)/24 (0.125, 0.375, ...) and finer.
SeedingCurve Seeds() { return *SeedingCurve::FromPolyline({{0.3, 0, 0}, {0.8, 0, 0}}, 5); }

StreamSurfaceParams Params(FrontAdvance advance) {
  StreamSurfaceParams p;
  p.integrator.method = integrate::Method::kRK4;
  p.integrator.step_size = 0.01;
  p.front_advance = advance;
  p.max_edge_length = 0.05;
  if (advance == FrontAdvance::kTime) {
    p.front_step_time = 0.05;
    p.max_time = 2.5;
  } else {
    // As the service sets up arc-length fronts: length-unit sub-steps.
    p.integrator.step_unit = integrate::StepUnit::kLength;
    p.front_step_length = 0.05;
    p.max_length = 2.0;
  }
  return p;
}

// Whether q lies on the initial front (k / 12): such particles were never interpolated.
bool OnInitialFront(float q) {
  const double twelfths = double(q) * 12.0;
  return std::abs(twelfths - std::round(twelfths)) < 1e-4;
}

// Tolerances, in length (distance off the streamline) and in time.
// kExact, for every vertex of a time-front surface and the initial front's particles of an
// arc-length one: the vertices are stored in float32 (coordinates <= 2, time <= 3.5:
// rounding <= 2.4e-7 and 4.2e-7) and RK4 at 0.01 on this smooth field errs by < 1e-9
// (measured: <= 1.4e-7 in both). VTK's first-order step times err by ~1e-2 by t = 2 here.
// kInserted, for particles inserted on an arc-length front: they start where one cubic in q
// through up to four neighbours puts their position and time, O(dq^4) (O(dq^3) at the ends of
// the front, where the stencil has three particles). Near the inner edge (r0 = 0.3) the times
// along the front vary fast (a particle there needs ln(1 + 0.58 / r0) / 0.3 to travel 2), so
// that is where the interpolation errs most: measured 5.6e-5 off the streamline and 1.8e-4
// in time at q = 1/48. The tolerances, 1e-4 of the domain's size (4) and of the longest time
// x 1.5, allow for that; a particle that took its neighbour's time instead (the rule this
// replaced) is off by ~(dt/dq) dq / 2 ~ 0.1.
constexpr double kExactLength = 1e-6, kExactTime = 1e-6;
constexpr double kInsertedLength = 4e-4, kInsertedTime = 5e-4;

std::string Sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2e", v);
  return buf;
}

void ExpectExactParameterization(FrontAdvance advance) {
  const SteadyVelocitySource src = SpiralSource();
  const SeedingCurve curve = Seeds();
  const StreamSurfaceParams p = Params(advance);
  absl::StatusOr<IntegralSurface> s = StreamSurface(src, curve, p);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->end, SurfaceEnd::kMaxTime);
  const ParameterizationReport r = Check(src, curve, s->mesh);
  EXPECT_EQ(r.unreferenced, 0);
  // The seed samples' q, and insertions (q off the initial front's k / 12).
  for (float c : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}) {
    ASSERT_TRUE(r.by_q.count(c)) << "q = " << c;
    EXPECT_GT(r.by_q.at(c).vertices, 30) << "q = " << c;
  }
  int64_t inserted = 0;
  for (const auto& [c, d] : r.by_q) inserted += !OnInitialFront(c);
  EXPECT_GE(inserted, 12) << "the test needs insertions";
  for (float c : {0.125f, 0.375f}) EXPECT_TRUE(r.by_q.count(c)) << "inserted q = " << c;
  double worst[2][2] = {{0, 0}, {0, 0}};  // [initial, inserted][length, time]
  for (const auto& [c, d] : r.by_q) {
    const bool interpolated = !OnInitialFront(c) && advance == FrontAdvance::kArcLength;
    EXPECT_LT(d.normal, interpolated ? kInsertedLength : kExactLength)
        << "q = " << c << " (" << d.vertices << " vertices)";
    EXPECT_LT(d.time, interpolated ? kInsertedTime : kExactTime)
        << "q = " << c << " (" << d.vertices << " vertices)";
    double* w = worst[OnInitialFront(c) ? 0 : 1];
    w[0] = std::max(w[0], d.normal);
    w[1] = std::max(w[1], d.time);
  }
  ::testing::Test::RecordProperty("initial_off_streamline", Sci(worst[0][0]));
  ::testing::Test::RecordProperty("initial_time_error", Sci(worst[0][1]));
  ::testing::Test::RecordProperty("inserted_off_streamline", Sci(worst[1][0]));
  ::testing::Test::RecordProperty("inserted_time_error", Sci(worst[1][1]));
  ::testing::Test::RecordProperty("distinct_q", std::to_string(r.by_q.size()));
}

TEST(SurfaceParameterization, TimeFrontsLieOnTheirStreamlinesAtTheirTimes) {
  ExpectExactParameterization(FrontAdvance::kTime);
}

TEST(SurfaceParameterization, ArcLengthFrontsLieOnTheirStreamlinesAtTheirTimes) {
  ExpectExactParameterization(FrontAdvance::kArcLength);
}

}  // namespace
}  // namespace clearflow::surface
