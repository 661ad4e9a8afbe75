// The search for where a curve leaves the grid's box (end_on_boundary): aimed probes reach
// the boundary tolerance in a few RK4 evaluations where bisection of the 0.05 step to 1e-6
// takes 16, for the single-curve tracer and the lock-step lanes alike.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/integrate/integral_curves.h"
#include "tests/unit/integrate/control_test_util.h"
#include "tests/unit/integrate/test_fields.h"

namespace clearflow::integrate {
namespace {

using math::Vec3;

TEST(BoundarySearch, FewProbesAndEndsOnTheFace) {
  const SteadyVelocitySource inner = *SteadyVelocitySource::Make(testing::AbcField(48));
  const Vec3 hi = inner.Grid().BoundsMax();
  CurveParams p;
  p.integrator.step_unit = StepUnit::kLength;
  p.integrator.step_size = 0.05;
  p.integrator.max_steps = 2000;
  p.num_threads = 1;
  int64_t total_search = 0, max_search = 0;
  for (int s = 0; s < 12; ++s) {
    const std::vector<Vec3> seed = {Vec3(0.4 + 0.45 * s, 1.0 + 0.3 * s, M_PI)};
    testing::CountingSource src(inner);
    absl::StatusOr<CurveSet> set = TraceStreamlines(src, seed, p);
    ASSERT_TRUE(set.ok());
    const Curve& c = set->curves[0];
    ASSERT_EQ(c.termination_forward, Termination::kOutOfDomain) << s;
    // Samples: the seed's, 4 per full step, at most 4 for the failed step, then the search.
    const int64_t full_steps = int64_t(c.vertices.size()) - 2;
    const int64_t search = src.Samples() - 1 - 4 * full_steps - 4;
    total_search += search;
    max_search = std::max(max_search, search);
    RecordProperty("search_samples_seed_" + std::to_string(s), std::to_string(search));
    const Vec3 e = c.vertices.back().position;
    const double to_face = std::min(e.minCoeff(), (hi - e).minCoeff());
    EXPECT_LT(std::abs(to_face), 2e-6) << "seed " << s;
    EXPECT_GE(to_face, -1e-9) << "seed " << s;
  }
  // Bisection alone: 16 probes of 3-4 samples each (47-59 samples a curve, 647 in all).
  EXPECT_LE(total_search, 12 * 25);  // aimed: 212 here
  EXPECT_LE(max_search, 48);
}

}  // namespace
}  // namespace clearflow::integrate
