#include "common/surface/time_surface.h"

#include <gtest/gtest.h>

#include <vector>

#include "common/integrate/particle_family.h"
#include "common/surface/mesh_quality.h"
#include "common/surface/stream_surface.h"
#include "tests/unit/integrate/test_fields.h"

namespace clearflow::surface {
namespace {

using integrate::SteadyVelocitySource;

const Vec3 kU(1.0, 0.5, 0.25);

std::shared_ptr<field::Snapshot> UniformFlow() {
  return testing::SampleField({17, 17, 17}, {0, 0, 0}, {0.25, 0.25, 0.25},
                              [](const Vec3&) { return kU; });
}

// In a uniform flow each time surface is the seeding patch translated by (t - t0) u, with
// the same vertices in the same order and the same triangles.
TEST(TimeSurfaces, UniformFlowGivesTranslatedCopies) {
  const SteadyVelocitySource src = *SteadyVelocitySource::Make(UniformFlow());
  SeedingPatch patch;
  patch.origin = Vec3(0.5, 0.5, 0.5);
  patch.edge_p = Vec3(1.0, 0.0, 0.0);
  patch.edge_q = Vec3(0.0, 0.5, 1.0);
  patch.res_p = 11;
  patch.res_q = 7;
  TimeSurfaceParams p;
  p.integrator.step_size = 0.1;
  p.seed_time = 1.0;
  p.output_times = {1.0, 1.5, 3.0};
  absl::StatusOr<std::vector<mesh::PolyData>> fam = TimeSurfaces(src, patch, p);
  ASSERT_TRUE(fam.ok()) << fam.status();
  ASSERT_EQ(fam->size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    const mesh::PolyData& m = (*fam)[k];
    ASSERT_EQ(m.points.size(), 77u);
    EXPECT_EQ(m.triangles, (*fam)[0].triangles);
    EXPECT_EQ(m.triangles.size(), 2u * 10 * 6);
    const double dt = p.output_times[k] - 1.0;
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 11; ++i) {
        const Vec3 expect = patch.At(i / 10.0, j / 6.0) + dt * kU;
        ASSERT_LT((m.points[size_t(i + 11 * j)].cast<double>() - expect).norm(), 1e-6);
      }
    const EdgeTopology topo = ComputeEdgeTopology(m);
    EXPECT_EQ(topo.nonmanifold, 0);
    EXPECT_EQ(topo.inconsistent, 0);
    EXPECT_EQ(topo.boundary.size(), 2u * (10 + 6));
  }
  // Particles that leave the box stop ("alive" = 0) and their triangles go.
  p.output_times = {1.0, 4.0};
  fam = TimeSurfaces(src, patch, p);
  ASSERT_TRUE(fam.ok());
  const mesh::DataArray* alive = (*fam)[1].FindPointArray("alive");
  EXPECT_EQ(alive->values[0], 1.0f);     // (0.5, 0.5, 0.5) + 3 u stays inside
  EXPECT_EQ(alive->values[76], 0.0f);    // (1.5, 1.0, 1.5) + 3 u leaves (x = 4.5 > 4)
  EXPECT_LT((*fam)[1].triangles.size(), (*fam)[0].triangles.size());
}

TEST(TimeSurfaces, BadInput) {
  const SteadyVelocitySource src = *SteadyVelocitySource::Make(UniformFlow());
  SeedingPatch patch;
  patch.edge_q = patch.edge_p;  // parallel edges
  TimeSurfaceParams p;
  p.output_times = {0.0, 1.0};
  EXPECT_EQ(TimeSurfaces(src, patch, p).status().code(), absl::StatusCode::kInvalidArgument);
  patch = SeedingPatch();
  patch.res_p = 1;
  EXPECT_FALSE(TimeSurfaces(src, patch, p).ok());
  patch.res_p = 2;
  p.output_times = {1.0, 0.5};  // decreasing
  EXPECT_FALSE(TimeSurfaces(src, patch, p).ok());
  p.output_times = {-1.0};  // before the release
  EXPECT_FALSE(TimeSurfaces(src, patch, p).ok());
  p.output_times.assign(1, 1.0);
  patch.res_p = patch.res_q = 1000;
  integrate::FamilyParams fp;
  fp.release_times.resize(300);
  for (size_t i = 0; i < 300; ++i) fp.release_times[i] = double(i);
  fp.output_times = fp.release_times;
  EXPECT_EQ(fp.Validate(10000).code(), absl::StatusCode::kResourceExhausted);
}

// Streak lines of a steady uniform flow are straight: the particle released at r sits at
// seed + (t - r) u at time t.
TEST(StreakLines, UniformFlowGivesStraightStreaks) {
  const SteadyVelocitySource src = *SteadyVelocitySource::Make(UniformFlow());
  integrate::FamilyParams fp;
  fp.integrator.step_size = 0.05;
  fp.release_times = {0.0, 0.25, 0.5, 0.75, 1.0};
  fp.output_times = {0.5, 1.0};
  const std::vector<Vec3> seeds = {Vec3(0.5, 0.5, 0.5), Vec3(0.5, 2.0, 1.0)};
  absl::StatusOr<std::vector<mesh::PolyData>> streaks = integrate::StreakLines(src, seeds, fp);
  ASSERT_TRUE(streaks.ok()) << streaks.status();
  const mesh::PolyData& at1 = (*streaks)[1];
  ASSERT_EQ(at1.NumLines(), 2);
  ASSERT_EQ(at1.line_offsets[1], 5);  // five particles per seed by t = 1
  const mesh::DataArray* r = at1.FindPointArray("release_time");
  for (int64_t k = 0; k < at1.NumPoints(); ++k) {
    const Vec3 seed = seeds[size_t(k / 5)];
    const Vec3 expect = seed + (1.0 - r->values[size_t(k)]) * kU;
    EXPECT_LT((at1.points[size_t(k)].cast<double>() - expect).norm(), 1e-6);
  }
  EXPECT_EQ((*streaks)[0].line_offsets[1], 3);  // releases 0, 0.25, 0.5 by t = 0.5
  // Time lines: the seeding curve moves as a whole.
  absl::StatusOr<std::vector<mesh::PolyData>> tl = integrate::TimeLines(src, seeds, fp);
  ASSERT_TRUE(tl.ok());
  EXPECT_LT(((*tl)[1].points[1].cast<double>() - (seeds[1] + kU)).norm(), 1e-6);
}

TEST(StreakSurfaces, RowsFollowTheReleaseTimes) {
  const SteadyVelocitySource src = *SteadyVelocitySource::Make(UniformFlow());
  StreakSurfaceParams p;
  p.integrator.step_size = 0.05;
  p.release_times = {0.0, 0.2, 0.4, 0.6};
  p.output_times = {0.6};
  const SeedingCurve curve = *SeedingCurve::FromPolyline({Vec3(0.5, 1, 1), Vec3(0.5, 3, 1)}, 9);
  absl::StatusOr<std::vector<mesh::PolyData>> fam = StreakSurfaces(src, curve, p);
  ASSERT_TRUE(fam.ok()) << fam.status();
  const mesh::PolyData& m = (*fam)[0];
  ASSERT_EQ(m.points.size(), 36u);
  EXPECT_EQ(m.triangles.size(), 2u * 8 * 3);
  // Row k (released at 0.2 k) has moved by (0.6 - 0.2 k) u.
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 9; ++i) {
      const Vec3 expect = curve.At(i / 8.0) + (0.6 - 0.2 * k) * kU;
      EXPECT_LT((m.points[size_t(k * 9 + i)].cast<double>() - expect).norm(), 1e-6);
    }
}

// The saddle u = (x, -y, 0) stretches a patch along x by e^t and squeezes it along y.
std::shared_ptr<field::Snapshot> Saddle() {
  return testing::SampleField({33, 33, 5}, {-2, -2, -0.25}, {0.125, 0.125, 0.125},
                              [](const Vec3& x) { return Vec3(x.x(), -x.y(), 0.0); });
}

// Grid edges along p (i to i + 1) longer than `max` between living particles.
int64_t LongPEdges(const mesh::PolyData& m, int64_t n_p, int64_t rows_q, double max) {
  const mesh::DataArray* alive = m.FindPointArray("alive");
  int64_t n = 0;
  for (int64_t j = 0; j < rows_q; ++j)
    for (int64_t i = 0; i + 1 < n_p; ++i) {
      const size_t a = size_t(i + n_p * j);
      n += alive->values[a] && alive->values[a + 1] &&
           (m.points[a + 1] - m.points[a]).norm() > max;
    }
  return n;
}

// Uniform stretching along p splits every p interval each round, so the refined family is
// the unrefined one at res_p = 4 x 4 + 1 (dyadic parameters: the same seeds bit for bit):
// every member has the same vertices and triangles, and no p edge exceeds the limit. The
// q edges shrink and are never split.
TEST(TimeSurfaces, RefinementInsertsGridLinesInEveryMember) {
  const SteadyVelocitySource src = *SteadyVelocitySource::Make(Saddle());
  SeedingPatch patch{{0.1, 0.5, 0.0}, {0.3, 0.0, 0.0}, {0.0, 0.1, 0.0}, 5, 3};
  TimeSurfaceParams p;
  p.integrator.step_size = 0.02;
  p.output_times = {0.5, 1.0};
  p.refinement.max_edge_length = 0.06;
  absl::StatusOr<std::vector<mesh::PolyData>> refined = TimeSurfaces(src, patch, p);
  ASSERT_TRUE(refined.ok()) << refined.status();
  ASSERT_EQ(refined->size(), 2u);
  for (const mesh::PolyData& m : *refined) {
    ASSERT_EQ(m.points.size(), 17u * 3);
    EXPECT_EQ(m.triangles, (*refined)[0].triangles);
    EXPECT_EQ(LongPEdges(m, 17, 3, 0.06), 0);
  }
  patch.res_p = 17;
  p.refinement.max_edge_length = 0.0;
  absl::StatusOr<std::vector<mesh::PolyData>> direct = TimeSurfaces(src, patch, p);
  ASSERT_TRUE(direct.ok());
  EXPECT_GT(LongPEdges((*direct)[1], 17, 3, 0.05), 0);  // the limit mattered
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ((*refined)[k].points, (*direct)[k].points);
    EXPECT_EQ((*refined)[k].triangles, (*direct)[k].triangles);
    EXPECT_EQ((*refined)[k].FindPointArray("p")->values, (*direct)[k].FindPointArray("p")->values);
  }
  // Refinement stops at the seed budget.
  patch.res_p = 5;
  p.refinement.max_edge_length = 0.06;
  p.refinement.max_seeds = 30;  // 9 x 3 fits, 17 x 3 does not
  refined = TimeSurfaces(src, patch, p);
  ASSERT_TRUE(refined.ok());
  EXPECT_EQ((*refined)[0].points.size(), 9u * 3);
  p.refinement.max_seeds = 2;
  EXPECT_EQ(TimeSurfaces(src, patch, p).status().code(), absl::StatusCode::kInvalidArgument);
}

// Streak surfaces refine along the seeding curve: a seed added at q_mid releases a particle
// at every release time, in every member; equal to the unrefined family at that resolution.
TEST(StreakSurfaces, RefinementAddsSeedsToEveryRow) {
  const SteadyVelocitySource src = *SteadyVelocitySource::Make(Saddle());
  StreakSurfaceParams p;
  p.integrator.step_size = 0.02;
  p.release_times = {0.0, 0.25, 0.5};
  p.output_times = {0.5, 1.0};
  p.refinement.max_edge_length = 0.06;
  const std::vector<Vec3> line = {Vec3(0.1, 0.5, 0), Vec3(0.4, 0.5, 0)};
  absl::StatusOr<std::vector<mesh::PolyData>> refined =
      StreakSurfaces(src, *SeedingCurve::FromPolyline(line, 5), p);
  ASSERT_TRUE(refined.ok()) << refined.status();
  p.refinement.max_edge_length = 0.0;
  absl::StatusOr<std::vector<mesh::PolyData>> direct =
      StreakSurfaces(src, *SeedingCurve::FromPolyline(line, 17), p);
  ASSERT_TRUE(direct.ok());
  for (size_t k = 0; k < 2; ++k) {
    const mesh::PolyData& m = (*refined)[k];
    EXPECT_EQ(m.points, (*direct)[k].points);
    EXPECT_EQ(m.triangles, (*direct)[k].triangles);
    EXPECT_EQ(m.FindPointArray("q")->values, (*direct)[k].FindPointArray("q")->values);
    EXPECT_EQ(LongPEdges(m, 17, int64_t(m.points.size() / 17), 0.06), 0);
  }
}

// A path surface through a steady field is the stream surface (times offset by seed_time).
TEST(PathSurface, SteadyFieldGivesTheStreamSurface) {
  const SteadyVelocitySource src = *SteadyVelocitySource::Make(testing::RotationField());
  StreamSurfaceParams p;
  p.integrator.step_size = 0.01;
  p.max_time = 1.0;
  const SeedingCurve curve = *SeedingCurve::FromPolyline({Vec3(0.3, 0, 0), Vec3(1, 0, 0)}, 8);
  absl::StatusOr<IntegralSurface> a = StreamSurface(src, curve, p);
  absl::StatusOr<IntegralSurface> b = PathSurface(src, curve, p);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->mesh.points, b->mesh.points);
  EXPECT_EQ(a->mesh.triangles, b->mesh.triangles);
}

}  // namespace
}  // namespace clearflow::surface
