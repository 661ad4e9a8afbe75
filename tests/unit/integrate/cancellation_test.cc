// OperationControl in the integral-curve and particle-family engines: a cancelled control
// stops them with CANCELLED (at once, or within a bounded amount of extra work when it is
// cancelled midway), progress never decreases and ends at 1, and a live control changes no
// bit of the results.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "common/integrate/integral_curves.h"
#include "common/integrate/particle_family.h"
#include "tests/unit/integrate/control_test_util.h"
#include "tests/unit/integrate/test_fields.h"

namespace clearflow::integrate {
namespace {

using math::Vec3;
using testing::CountingSource;
using testing::NonDecreasingToOne;
using testing::RecordingControl;

SteadyVelocitySource Rotation() { return *SteadyVelocitySource::Make(testing::RotationField()); }

// Seeds on radii 0.2..1.8 of the rotation: every circle stays inside, so every curve takes
// all its steps and the work per seed is known (max_steps RK4 steps of 4 samples).
std::vector<Vec3> RingSeeds(int n) {
  std::vector<Vec3> s;
  for (int i = 0; i < n; ++i) {
    const double r = 0.2 + 1.6 * double(i) / double(n - 1), a = 0.37 * i;
    s.emplace_back(r * std::cos(a), r * std::sin(a), 0.01 * (i % 7));
  }
  return s;
}

CurveParams Params(int threads) {
  CurveParams p;
  p.integrator.step_size = 0.02;
  p.integrator.max_steps = 100;
  p.num_threads = threads;
  return p;
}

bool SameBits(const void* a, const void* b, size_t n) { return std::memcmp(a, b, n) == 0; }

TEST(CurveCancellation, CancelledBeforeTheCallReturnsCancelled) {
  const SteadyVelocitySource src = Rotation();
  const std::vector<Vec3> seeds = RingSeeds(64);
  OperationControl control;
  control.Cancel();
  const CurveParams p = Params(2);
  absl::StatusOr<CurveSet> a = TraceStreamlines(src, seeds, p, {}, &control);
  EXPECT_EQ(a.status().code(), absl::StatusCode::kCancelled);
  EXPECT_NE(a.status().message().find("streamlines"), std::string::npos) << a.status();
  absl::StatusOr<CurveSet> b = TracePathlines(src, seeds, {}, p, {}, &control);
  EXPECT_EQ(b.status().code(), absl::StatusCode::kCancelled);
  EXPECT_NE(b.status().message().find("path lines"), std::string::npos) << b.status();
  EXPECT_EQ(TraceStreamlinesToPolyData(src, seeds, p, {}, &control).status().code(),
            absl::StatusCode::kCancelled);
  EXPECT_EQ(TracePathlinesToPolyData(src, seeds, {}, p, {}, &control).status().code(),
            absl::StatusCode::kCancelled);
  // A bad request is still answered as such.
  CurveParams bad = p;
  bad.integrator.step_size = -1;
  EXPECT_EQ(TraceStreamlines(src, seeds, bad, {}, &control).status().code(),
            absl::StatusCode::kInvalidArgument);
}

// Cancelled from the progress sink after a few reports: CANCELLED, and the samples taken
// after the cancellation are a small fraction of a full run (each thread finishes at most
// its current seed chunk or ~1000 lock-step rounds).
TEST(CurveCancellation, CancelledMidwayStopsPromptly) {
  const SteadyVelocitySource inner = Rotation();
  const std::vector<Vec3> seeds = RingSeeds(3000);
  CountingSource full(inner);
  ASSERT_TRUE(TraceStreamlines(full, seeds, Params(2)).ok());
  const int64_t full_samples = full.Samples();
  ASSERT_GE(full_samples, int64_t(seeds.size()) * 100 * 4);
  for (int threads : {1, 2}) {
    for (bool direct : {false, true}) {
      const CurveParams p = Params(threads);

      CountingSource counted(inner);
      RecordingControl control(3, &counted);
      const absl::Status s =
          direct ? TraceStreamlinesToPolyData(counted, seeds, p, {}, control.get()).status()
                 : TraceStreamlines(counted, seeds, p, {}, control.get()).status();
      EXPECT_EQ(s.code(), absl::StatusCode::kCancelled) << s;
      ASSERT_GE(control.SamplesAtCancel(), 0);
      const int64_t extra = counted.Samples() - control.SamplesAtCancel();
      EXPECT_LT(extra, full_samples / 20)
          << "threads " << threads << ": " << extra << " samples after the cancellation";
      EXPECT_LT(counted.Samples(), full_samples / 4);
    }
  }
}

TEST(CurveCancellation, ProgressRisesToOneAndResultsAreUnchanged) {
  const SteadyVelocitySource src = Rotation();
  const std::vector<Vec3> seeds = RingSeeds(400);
  for (int threads : {1, 2}) {
    CurveParams p = Params(threads);
    p.direction = Direction::kBoth;
    absl::StatusOr<CurveSet> plain = TraceStreamlines(src, seeds, p);
    RecordingControl control;
    absl::StatusOr<CurveSet> with = TraceStreamlines(src, seeds, p, {}, control.get());
    ASSERT_TRUE(plain.ok() && with.ok());
    EXPECT_TRUE(NonDecreasingToOne(control.Fractions()));
    EXPECT_GT(control.Fractions().size(), 10u);  // reports along the way, not only the end
    for (const std::string& stage : control.Stages()) EXPECT_EQ(stage, "streamlines");
    ASSERT_EQ(plain->curves.size(), with->curves.size());
    for (size_t i = 0; i < seeds.size(); ++i) {
      const Curve& a = plain->curves[i];
      const Curve& b = with->curves[i];
      ASSERT_EQ(a.vertices.size(), b.vertices.size()) << i;
      EXPECT_EQ(a.termination_forward, b.termination_forward);
      EXPECT_EQ(a.termination_backward, b.termination_backward);
      ASSERT_TRUE(SameBits(a.vertices.data(), b.vertices.data(),
                           a.vertices.size() * sizeof(CurveVertex)))
          << "seed " << i;
    }

    absl::StatusOr<mesh::PolyData> pd_plain = TracePathlinesToPolyData(src, seeds, {}, p);
    RecordingControl pd_control;
    absl::StatusOr<mesh::PolyData> pd_with =
        TracePathlinesToPolyData(src, seeds, {}, p, {}, pd_control.get());
    ASSERT_TRUE(pd_plain.ok() && pd_with.ok());
    EXPECT_TRUE(NonDecreasingToOne(pd_control.Fractions()));
    ASSERT_EQ(pd_plain->NumPoints(), pd_with->NumPoints());
    EXPECT_TRUE(SameBits(pd_plain->points.data(), pd_with->points.data(),
                         size_t(pd_plain->NumPoints()) * sizeof(math::Vec3f)));
    ASSERT_EQ(pd_plain->point_data.size(), pd_with->point_data.size());
    for (size_t a = 0; a < pd_plain->point_data.size(); ++a) {
      const auto& x = pd_plain->point_data[a].values;
      const auto& y = pd_with->point_data[a].values;
      ASSERT_EQ(x.size(), y.size());
      EXPECT_TRUE(SameBits(x.data(), y.data(), x.size() * sizeof(float)))
          << pd_plain->point_data[a].name;
    }
  }
}

FamilyParams Family(int outputs, int threads) {
  FamilyParams fp;
  fp.integrator.step_size = 0.01;
  fp.release_times = {0.0, 0.1, 0.2};
  for (int k = 1; k <= outputs; ++k) fp.output_times.push_back(0.1 * k);
  fp.num_threads = threads;
  return fp;
}

TEST(FamilyCancellation, CancelledBeforeTheCallReturnsCancelled) {
  const SteadyVelocitySource src = Rotation();
  const std::vector<Vec3> seeds = RingSeeds(100);
  OperationControl control;
  control.Cancel();
  const FamilyParams fp = Family(5, 2);
  absl::StatusOr<std::vector<FamilySnapshot>> f = AdvectFamily(src, seeds, fp, &control);
  EXPECT_EQ(f.status().code(), absl::StatusCode::kCancelled);
  EXPECT_NE(f.status().message().find(kFamilyStage), std::string::npos) << f.status();
  EXPECT_EQ(TimeLines(src, seeds, fp, &control).status().code(), absl::StatusCode::kCancelled);
  EXPECT_EQ(StreakLines(src, seeds, fp, &control).status().code(),
            absl::StatusCode::kCancelled);
}

TEST(FamilyCancellation, CancelledMidwayStopsPromptly) {
  const SteadyVelocitySource inner = Rotation();
  const std::vector<Vec3> seeds = RingSeeds(600);
  for (int threads : {1, 2}) {
    const FamilyParams fp = Family(20, threads);
    CountingSource full(inner);
    ASSERT_TRUE(AdvectFamily(full, seeds, fp).ok());
    CountingSource counted(inner);
    RecordingControl control(2, &counted);
    const absl::Status s = StreakLines(counted, seeds, fp, control.get()).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kCancelled) << s;
    ASSERT_GE(control.SamplesAtCancel(), 0);
    // Cancelled after the second of 20 output times: at most one more output interval's
    // particles are advanced (in 64-particle batches).
    EXPECT_LT(counted.Samples() - control.SamplesAtCancel(), full.Samples() / 10);
    EXPECT_LT(counted.Samples(), full.Samples() / 4);
  }
}

TEST(FamilyCancellation, ProgressRisesToOneAndResultsAreUnchanged) {
  const SteadyVelocitySource src = Rotation();
  const std::vector<Vec3> seeds = RingSeeds(300);
  for (int threads : {1, 2}) {
    const FamilyParams fp = Family(8, threads);
    absl::StatusOr<std::vector<FamilySnapshot>> plain = AdvectFamily(src, seeds, fp);
    RecordingControl control;
    absl::StatusOr<std::vector<FamilySnapshot>> with =
        AdvectFamily(src, seeds, fp, control.get());
    ASSERT_TRUE(plain.ok() && with.ok());
    EXPECT_TRUE(NonDecreasingToOne(control.Fractions()));
    EXPECT_EQ(control.Fractions().size(), fp.output_times.size());
    ASSERT_EQ(plain->size(), with->size());
    for (size_t k = 0; k < plain->size(); ++k) {
      const FamilySnapshot& a = (*plain)[k];
      const FamilySnapshot& b = (*with)[k];
      ASSERT_EQ(a.positions.size(), b.positions.size());
      EXPECT_TRUE(SameBits(a.positions.data(), b.positions.data(),
                           a.positions.size() * sizeof(Vec3)));
      EXPECT_TRUE(SameBits(a.velocities.data(), b.velocities.data(),
                           a.velocities.size() * sizeof(Vec3)));
      EXPECT_EQ(a.alive, b.alive);
    }
  }
}

}  // namespace
}  // namespace clearflow::integrate
