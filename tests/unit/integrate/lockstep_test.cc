// The many-seed paths (lock-step lanes, per-thread arenas, direct PolyData output) against
// the single-curve CurveTracer and against each other, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "common/integrate/integral_curves.h"
#include "tests/unit/integrate/test_fields.h"

namespace clearflow::integrate {
namespace {

using math::Vec3;

SteadyVelocitySource Steady(std::shared_ptr<field::Snapshot> s) {
  absl::StatusOr<SteadyVelocitySource> src = SteadyVelocitySource::Make(std::move(s));
  EXPECT_TRUE(src.ok()) << src.status();
  return *std::move(src);
}

// 203 seeds (not a multiple of the lane count or the seed chunk) in and around the ABC box
// [0, 2pi]^3 (48^3): curves leave the box (bisection), reach the length or step limits; some
// seeds lie outside and give empty curves.
std::vector<Vec3> Seeds() {
  std::vector<Vec3> s;
  for (int i = 0; i < 203; ++i)
    s.emplace_back(-0.2 + 0.0321 * i, 0.1 + 0.029 * i, 6.3 - 0.0277 * i);
  return s;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameVertex(const CurveVertex& a, const CurveVertex& b, size_t seed, size_t k) {
  for (int d = 0; d < 3; ++d) {
    ASSERT_TRUE(SameBits(a.position[d], b.position[d])) << "seed " << seed << " vertex " << k;
    ASSERT_TRUE(SameBits(a.velocity[d], b.velocity[d])) << "seed " << seed << " vertex " << k;
  }
  ASSERT_TRUE(SameBits(a.time, b.time)) << "seed " << seed << " vertex " << k;
  ASSERT_TRUE(SameBits(a.arc_length, b.arc_length)) << "seed " << seed << " vertex " << k;
}

CurveParams Params(Method m, Direction d) {
  CurveParams p;
  p.integrator.method = m;
  p.integrator.step_unit = StepUnit::kLength;
  p.integrator.step_size = 0.05;
  p.integrator.min_step_size = 1e-3;
  p.integrator.max_length = 3.0;
  p.integrator.max_steps = 45;  // some curves stop on steps, some on length or the boundary
  // ... and some on time: a length-unit step that passes it is redone to end on it.
  p.integrator.max_time = 1.1;
  p.direction = d;
  return p;
}

// Every curve of TraceStreamlines equals CurveTracer::Trace on its own seed (the reference
// loop): the lanes interleave curves but must not change one bit of any of them.
TEST(LockStep, CurvesEqualTheSingleCurveTracer) {
  const SteadyVelocitySource src = Steady(testing::AbcField(48));
  const std::vector<Vec3> seeds = Seeds();
  for (Method m : {Method::kRK4, Method::kRK45}) {
    for (Direction d : {Direction::kForward, Direction::kBackward, Direction::kBoth}) {
      SCOPED_TRACE(::testing::Message() << "method " << int(m) << " direction " << int(d));
      const CurveParams p = Params(m, d);
      absl::StatusOr<CurveSet> set = TraceStreamlines(src, seeds, p);
      ASSERT_TRUE(set.ok()) << set.status();
      const FrozenField<SteadyVelocitySource> field{src, 0.0};
      const CurveTracer<FrozenField<SteadyVelocitySource>> tracer(field, p.integrator);
      int64_t boundary = 0, empty = 0, timed = 0;
      for (size_t i = 0; i < seeds.size(); ++i) {
        std::vector<CurveVertex> ref;
        Termination fwd = Termination::kNone, bwd = Termination::kNone;
        if (d != Direction::kForward) {
          bwd = tracer.Trace(seeds[i], 0.0, -1.0, [&](const CurveVertex& v) { ref.push_back(v); });
          // kBoth: backward half reversed, then the forward one; kBackward: as traced.
          if (d == Direction::kBoth) std::reverse(ref.begin(), ref.end());
        }
        if (d != Direction::kBackward) {
          const bool skip = !ref.empty();
          size_t n = 0;
          fwd = tracer.Trace(seeds[i], 0.0, 1.0, [&](const CurveVertex& v) {
            if (!(skip && n++ == 0)) ref.push_back(v);
          });
        }
        const Curve& c = set->curves[i];
        ASSERT_EQ(c.termination_forward, fwd) << "seed " << i;
        ASSERT_EQ(c.termination_backward, bwd) << "seed " << i;
        ASSERT_EQ(c.vertices.size(), ref.size()) << "seed " << i;
        for (size_t k = 0; k < ref.size(); ++k) ExpectSameVertex(c.vertices[k], ref[k], i, k);
        boundary += fwd == Termination::kOutOfDomain || bwd == Termination::kOutOfDomain;
        empty += ref.empty();
        timed += fwd == Termination::kMaxTime || bwd == Termination::kMaxTime;
      }
      // The seeds exercise the bisection, the time limit and the empty curves.
      EXPECT_GT(boundary, 20);
      EXPECT_GT(timed, 20) << timed;
      EXPECT_GT(empty, 0);
    }
  }
}

void ExpectSamePolyData(const mesh::PolyData& a, const mesh::PolyData& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  ASSERT_EQ(0, std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(a.points[0])));
  ASSERT_EQ(a.line_offsets, b.line_offsets);
  ASSERT_EQ(a.line_connectivity, b.line_connectivity);
  for (const auto* arrays : {&a.point_data, &a.cell_data}) {
    const auto& other = arrays == &a.point_data ? b.point_data : b.cell_data;
    ASSERT_EQ(arrays->size(), other.size());
    for (size_t i = 0; i < arrays->size(); ++i) {
      const mesh::DataArray& x = (*arrays)[i];
      const mesh::DataArray& y = other[i];
      EXPECT_EQ(x.name, y.name);
      EXPECT_EQ(x.components, y.components);
      ASSERT_EQ(x.values.size(), y.values.size()) << x.name;
      // memcmp: the NaNs of attributes outside the domain compare equal too.
      EXPECT_EQ(0, std::memcmp(x.values.data(), y.values.data(), x.values.size() * 4)) << x.name;
    }
  }
}

// TraceStreamlinesToPolyData (no CurveSet) == ToPolyData(TraceStreamlines), for 1, 2 and 3
// threads, with a scalar and a vector attribute.
TEST(LockStep, DirectPolyDataEqualsCurveSetRouteForAnyThreadCount) {
  auto snap = testing::AbcField(48);
  field::PointArray f{"f", field::ArrayKind::kScalar, {}};
  for (int64_t id = 0; id < snap->grid.NumPoints(); ++id)
    f.values.push_back(float(0.001 * double(id)));
  const SteadyVelocitySource src = Steady(snap);
  const std::vector<AttributeSpec> attrs = {{"f", &f}, {"u_again", &snap->arrays[0]}};
  const std::vector<Vec3> seeds = Seeds();
  for (Direction d : {Direction::kForward, Direction::kBoth}) {
    CurveParams p = Params(Method::kRK4, d);
    p.num_threads = 1;
    absl::StatusOr<CurveSet> set = TraceStreamlines(src, seeds, p, attrs);
    ASSERT_TRUE(set.ok()) << set.status();
    const mesh::PolyData ref = ToPolyData(*set, 1);
    ASSERT_EQ(ref.point_data.size(), 7u);
    EXPECT_GT(ref.NumPoints(), 2000);
    for (int threads : {1, 2, 3}) {
      p.num_threads = threads;
      absl::StatusOr<mesh::PolyData> direct = TraceStreamlinesToPolyData(src, seeds, p, attrs);
      ASSERT_TRUE(direct.ok()) << direct.status();
      ExpectSamePolyData(*direct, ref);
      absl::StatusOr<CurveSet> again = TraceStreamlines(src, seeds, p, attrs);
      ASSERT_TRUE(again.ok());
      ExpectSamePolyData(ToPolyData(*again, threads), ref);
    }
    // Path lines on a steady source release every seed at its own time: the direct route
    // equals the CurveSet one there too.
    std::vector<double> times(seeds.size());
    for (size_t i = 0; i < times.size(); ++i) times[i] = 0.01 * double(i);
    p.num_threads = 2;
    absl::StatusOr<CurveSet> paths = TracePathlines(src, seeds, times, p, attrs);
    absl::StatusOr<mesh::PolyData> paths_direct =
        TracePathlinesToPolyData(src, seeds, times, p, attrs);
    ASSERT_TRUE(paths.ok() && paths_direct.ok());
    ExpectSamePolyData(*paths_direct, ToPolyData(*paths, 1));
  }
}

TEST(LockStep, DirectPolyDataRejectsBadInputLikeTraceStreamlines) {
  const SteadyVelocitySource src = Steady(testing::AbcField(16));
  CurveParams p;
  p.integrator.max_steps = 1000;
  p.max_total_vertices = 5000;
  const std::vector<Vec3> seeds(10, Vec3(1, 1, 1));
  absl::StatusOr<mesh::PolyData> pd = TraceStreamlinesToPolyData(src, seeds, p);
  EXPECT_EQ(pd.status().code(), absl::StatusCode::kResourceExhausted);
  field::PointArray wrong{"w", field::ArrayKind::kScalar, std::vector<float>(7, 0.0f)};
  const std::vector<AttributeSpec> attrs = {{"w", &wrong}};
  p.max_total_vertices = 100'000;
  pd = TraceStreamlinesToPolyData(src, seeds, p, attrs);
  EXPECT_EQ(pd.status().code(), absl::StatusCode::kInvalidArgument);
  const std::vector<double> bad_times = {0.0};
  pd = TracePathlinesToPolyData(src, seeds, bad_times, p);
  EXPECT_EQ(pd.status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace clearflow::integrate
