// Stream surfaces (eq 3.12) and path surfaces (eq 3.13) from a seeding curve, by an advancing
// front (Hultquist 1992, with the insertion/removal and tearing rules of Garth et al. 2004).
//
// Each front is the previous one advanced by the same amount xi per particle: the same
// integration time (FrontAdvance::kTime: the fronts are time lines) or the same arc length
// (kArcLength). After each advance, a particle is inserted between neighbours farther apart
// than max_edge_length (started at its q on the previous front, position and time
// interpolated by one cubic in q through the neighbours: curvature-aware, not on the chord), a
// particle is removed where its neighbours came closer than coarsen_ratio * max_edge_length,
// and a particle that leaves the domain or enters an invalid region ends the front segment
// there (the front tears into segments). Consecutive fronts are stitched with the
// shortest-diagonal rule, which gives triangles whose (q, xi) orientation is always positive.
//
// The point arrays "q" and "time" parameterize the surface: a vertex with q = c lies on the
// integral curve from curve.At(c), where that curve is at integration time "time".
//   kTime: every particle of a front, inserted ones included, gets the front's time (the sum
//     of the front steps; path surfaces: seed_time plus or minus it) exactly; its position
//     carries the integrator's error.
//   kArcLength: each vertex's time is its particle's integrated time. With a StepUnit::kLength
//     integrator (what the service uses) the time is integrated with the position
//     (LengthModeTime::kQuadrature: the method's order, e.g. 1e-11 after 190 RK4 steps of
//     0.01 in u = (1 + x, 0, 0); kVtkStartSpeed would give VTK's first-order times, 3e-3
//     there); with kTime sub-steps it is exact per step. A particle inserted on a front takes
//     the time interpolated in q like its position: O(dq^4) from its own curve's time there
//     (O(dq^3) next to a segment's ends).
// Sub-steps that end on a time limit (kTime fronts, the data's end for path surfaces) land on
// it in either step unit (see CurveTracer's LandOnTimeLimit for kLength).
// Both "time" and "q" are stored as float32 (7 digits).
#pragma once

#include <cstdint>
#include <span>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/integrate/integral_curves.h"
#include "common/integrate/integrator_params.h"
#include "common/integrate/velocity_source.h"
#include "common/mesh/poly_data.h"
#include "common/status/operation_control.h"
#include "common/surface/seeding.h"

namespace clearflow::surface {

inline constexpr int64_t kMaxFronts = 1'000'000;
inline constexpr int64_t kMaxSurfaceVertices = 100'000'000;

// How far each front step carries every particle. kTime: the same integration time, so the
// fronts are time lines (exact "time" isolines). kArcLength: the same arc length (Garth et
// al. 2004): in sheared flows isochrone fronts tilt towards the flow and the strips between
// them degenerate into slivers, equal-arc-length fronts do not; "time" is then each vertex's
// integrated time (see the file comment for its accuracy).
enum class FrontAdvance { kTime, kArcLength };

struct StreamSurfaceParams {
  // The sub-steps that carry particles from one front to the next (its max_time and
  // max_length are not used; max_steps bounds the sub-steps per front step).
  integrate::IntegratorParams integrator;
  integrate::Direction direction = integrate::Direction::kForward;  // not kBoth
  double seed_time = 0.0;          // stream surface: the field's instant; path surface: release
  FrontAdvance front_advance = FrontAdvance::kTime;
  double front_step_time = 0.05;   // kTime: xi between fronts (time units)
  double max_time = 10.0;          // the last front is at xi = max_time (time units)
  double front_step_length = 0.05; // kArcLength: arc length between fronts (length units)
  double max_length = 20.0;        // kArcLength: the last front (length units)
  double max_edge_length = 0.05;   // length units
  double coarsen_ratio = 0.25;     // of max_edge_length, in (0, 0.5]
  int max_refinement_rounds = 10;  // insertion rounds per front step
  int64_t max_vertices = 5'000'000;  // growth stops here (SurfaceEnd::kVertexBudget)
  int num_threads = 0;

  // InvalidArgument naming the member (and the limits kMaxFronts / kMaxSurfaceVertices).
  absl::Status Validate() const;
};

enum class SurfaceEnd { kMaxTime, kAllTerminated, kVertexBudget };

struct IntegralSurface {
  // Triangles; point arrays "q", "time" (xi for stream surfaces, absolute time for path
  // surfaces), "velocity", "speed", "normals" and any requested attributes.
  mesh::PolyData mesh;
  int64_t fronts = 0;
  SurfaceEnd end = SurfaceEnd::kMaxTime;
};

// `control` (may be null) is polled once per front: Cancelled "cancelled during stream
// surface" ("... path surface"); progress is the front's xi / the last front's, ending at 1.
absl::StatusOr<IntegralSurface> StreamSurface(
    const integrate::VelocitySource& source, const SeedingCurve& curve,
    const StreamSurfaceParams& params,
    std::span<const integrate::AttributeSpec> attributes = {},
    const OperationControl* control = nullptr);

// The same front, advected through the time-dependent field from seed_time on.
absl::StatusOr<IntegralSurface> PathSurface(
    const integrate::VelocitySource& source, const SeedingCurve& curve,
    const StreamSurfaceParams& params,
    std::span<const integrate::AttributeSpec> attributes = {},
    const OperationControl* control = nullptr);

}  // namespace clearflow::surface
