// Families of time surfaces (eq 3.15) from a seeding patch and streak surfaces (eq 3.14) from
// a seeding curve, built on integrate::AdvectFamily. Every member of a family has the same
// vertices in the same order (one-to-one correspondence); a triangle is dropped once one of
// its particles has terminated ("alive" says which).
#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "common/integrate/particle_family.h"
#include "common/integrate/velocity_source.h"
#include "common/mesh/poly_data.h"
#include "common/status/operation_control.h"
#include "common/surface/seeding.h"

namespace clearflow::surface {

struct TimeSurfaceParams {
  integrate::IntegratorParams integrator;
  double seed_time = 0.0;
  std::vector<double> output_times;  // increasing, >= seed_time
  int num_threads = 0;
};

// One mesh per output time; point arrays "p", "q" (seed parameters), "time", "alive",
// "velocity", "normals". Vertex (i, j) of the res_p x res_q patch is index i + res_p * j.
// `control` (may be null) as in integrate::AdvectFamily (stage "particle family"), also
// polled per output mesh.
absl::StatusOr<std::vector<mesh::PolyData>> TimeSurfaces(const integrate::VelocitySource& source,
                                                         const SeedingPatch& patch,
                                                         const TimeSurfaceParams& params,
                                                         const OperationControl* control = nullptr);

struct StreakSurfaceParams {
  integrate::IntegratorParams integrator;
  std::vector<double> release_times;  // increasing: a row of particles leaves the curve at each
  std::vector<double> output_times;   // increasing
  int num_threads = 0;
};

// One mesh per output time over the released rows; point arrays "q", "release_time",
// "time", "alive", "velocity", "normals". Vertex (row k, sample i) is k * samples + i.
absl::StatusOr<std::vector<mesh::PolyData>> StreakSurfaces(
    const integrate::VelocitySource& source, const SeedingCurve& curve,
    const StreakSurfaceParams& params, const OperationControl* control = nullptr);

}  // namespace clearflow::surface
