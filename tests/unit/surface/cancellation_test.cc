// OperationControl in the integral-surface builders: CANCELLED when cancelled before or
// during the computation (with bounded extra work), progress non-decreasing to 1, and the
// meshes bit-identical with and without a live control.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "common/surface/stream_surface.h"
#include "common/surface/time_surface.h"
#include "tests/unit/integrate/control_test_util.h"
#include "tests/unit/integrate/test_fields.h"

namespace clearflow::surface {
namespace {

using integrate::SteadyVelocitySource;
using testing::CountingSource;
using testing::NonDecreasingToOne;
using testing::RecordingControl;

SteadyVelocitySource Abc() { return *SteadyVelocitySource::Make(testing::AbcField(32)); }

SeedingCurve Line(const Vec3& a, const Vec3& b, int samples) {
  return *SeedingCurve::FromPolyline({a, b}, samples);
}

StreamSurfaceParams Params() {
  StreamSurfaceParams p;
  p.integrator.step_size = 0.02;
  p.front_step_time = 0.05;
  p.max_time = 4.0;  // 80 fronts
  p.max_edge_length = 0.1;
  p.num_threads = 2;
  return p;
}

const SeedingCurve& Curve() {
  static const SeedingCurve c = Line({1.0, 3.0, 2.0}, {1.0, 4.0, 2.5}, 20);
  return c;
}

bool SameMesh(const mesh::PolyData& a, const mesh::PolyData& b) {
  if (a.NumPoints() != b.NumPoints() || a.triangles != b.triangles ||
      a.point_data.size() != b.point_data.size())
    return false;
  if (std::memcmp(a.points.data(), b.points.data(), size_t(a.NumPoints()) * sizeof(math::Vec3f)))
    return false;
  for (size_t k = 0; k < a.point_data.size(); ++k) {
    const auto& x = a.point_data[k].values;
    const auto& y = b.point_data[k].values;
    if (x.size() != y.size() || std::memcmp(x.data(), y.data(), x.size() * sizeof(float)))
      return false;
  }
  return true;
}

TEST(SurfaceCancellation, CancelledBeforeTheCallReturnsCancelled) {
  const SteadyVelocitySource src = Abc();
  OperationControl control;
  control.Cancel();
  absl::StatusOr<IntegralSurface> s = StreamSurface(src, Curve(), Params(), {}, &control);
  EXPECT_EQ(s.status().code(), absl::StatusCode::kCancelled);
  EXPECT_NE(s.status().message().find("stream surface"), std::string::npos) << s.status();
  absl::StatusOr<IntegralSurface> ps = PathSurface(src, Curve(), Params(), {}, &control);
  EXPECT_EQ(ps.status().code(), absl::StatusCode::kCancelled);
  EXPECT_NE(ps.status().message().find("path surface"), std::string::npos) << ps.status();

  TimeSurfaceParams tp;
  tp.output_times = {0.5, 1.0};
  SeedingPatch patch{{1, 1, 1}, {1, 0, 0}, {0, 1, 0}, 10, 10};
  EXPECT_EQ(TimeSurfaces(src, patch, tp, &control).status().code(),
            absl::StatusCode::kCancelled);
  StreakSurfaceParams sp;
  sp.release_times = {0.0, 0.2};
  sp.output_times = {0.5, 1.0};
  EXPECT_EQ(StreakSurfaces(src, Curve(), sp, &control).status().code(),
            absl::StatusCode::kCancelled);
}

// Cancelled from the sink after 10 of ~80 front reports: at most the front in flight is
// finished, far less than the whole surface.
TEST(SurfaceCancellation, CancelledMidwayStopsPromptly) {
  const SteadyVelocitySource inner = Abc();
  CountingSource full(inner);
  absl::StatusOr<IntegralSurface> whole = StreamSurface(full, Curve(), Params());
  ASSERT_TRUE(whole.ok()) << whole.status();
  ASSERT_GT(whole->fronts, 40);
  CountingSource counted(inner);
  RecordingControl control(10, &counted);
  const absl::Status s = StreamSurface(counted, Curve(), Params(), {}, control.get()).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kCancelled) << s;
  ASSERT_GE(control.SamplesAtCancel(), 0);
  EXPECT_LT(counted.Samples() - control.SamplesAtCancel(), full.Samples() / 20);
  EXPECT_LT(counted.Samples(), full.Samples() / 2);
}

TEST(SurfaceCancellation, ProgressRisesToOneAndMeshesAreUnchanged) {
  const SteadyVelocitySource src = Abc();
  absl::StatusOr<IntegralSurface> plain = StreamSurface(src, Curve(), Params());
  RecordingControl control;
  absl::StatusOr<IntegralSurface> with = StreamSurface(src, Curve(), Params(), {}, control.get());
  ASSERT_TRUE(plain.ok() && with.ok());
  EXPECT_TRUE(NonDecreasingToOne(control.Fractions()));
  EXPECT_GT(control.Fractions().size(), 20u);
  EXPECT_EQ(plain->fronts, with->fronts);
  EXPECT_TRUE(SameMesh(plain->mesh, with->mesh));

  TimeSurfaceParams tp;
  tp.integrator.step_size = 0.02;
  tp.output_times = {0.25, 0.5, 0.75, 1.0};
  tp.num_threads = 2;
  SeedingPatch patch{{1, 1, 1}, {1, 0, 0}, {0, 1, 0}, 12, 9};
  absl::StatusOr<std::vector<mesh::PolyData>> a = TimeSurfaces(src, patch, tp);
  RecordingControl tcontrol;
  absl::StatusOr<std::vector<mesh::PolyData>> b = TimeSurfaces(src, patch, tp, tcontrol.get());
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(NonDecreasingToOne(tcontrol.Fractions()));
  ASSERT_EQ(a->size(), b->size());
  for (size_t k = 0; k < a->size(); ++k) EXPECT_TRUE(SameMesh((*a)[k], (*b)[k])) << k;
}

}  // namespace
}  // namespace clearflow::surface
