// Families of time surfaces (eq 3.15) from a seeding patch and streak surfaces (eq 3.14) from
// a seeding curve, built on integrate::AdvectFamily. Every member of a family has the same
// vertices in the same order (one-to-one correspondence); a triangle is dropped once one of
// its particles has terminated ("alive" says which).
//
// Refinement (max_edge_length > 0): where two neighbouring particles end up farther apart
// than max_edge_length in any member, a whole grid line of particles is inserted at the
// parameter midpoint at seed time (a column p_mid or a row q_mid of the patch; a seed
// q_mid of the curve, released at every release time), advected, and added to EVERY member,
// so the correspondence holds and the grid stays structured. Each particle's path depends
// only on its seed and the family's times, so the result equals advecting the final grid
// at once.
#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "common/integrate/particle_family.h"
#include "common/integrate/velocity_source.h"
#include "common/mesh/poly_data.h"
#include "common/status/operation_control.h"
#include "common/surface/seeding.h"

namespace clearflow::surface {

// Parameter-space refinement shared by both families (see above).
struct FamilyRefinement {
  double max_edge_length = 0.0;  // length units; 0 = no refinement
  int max_rounds = 4;            // insertion rounds, each at most doubling a grid axis
  int64_t max_seeds = 250'000;   // grid size after which refinement stops
  // InvalidArgument naming the member.
  absl::Status Validate() const;
};

struct TimeSurfaceParams {
  integrate::IntegratorParams integrator;
  double seed_time = 0.0;
  std::vector<double> output_times;  // increasing, >= seed_time
  int num_threads = 0;
  FamilyRefinement refinement;
};

// One mesh per output time; point arrays "p", "q" (seed parameters), "time", "alive",
// "velocity", "normals". Vertex (i, j) of the n_p x n_q grid is index i + n_p * j, with
// n_p = res_p and n_q = res_q unless refinement inserted grid lines ("p" / "q" give each
// vertex's parameters).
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
  FamilyRefinement refinement;  // inserts seeds along the curve (q), never release times
};

// One mesh per output time over the released rows; point arrays "q", "release_time",
// "time", "alive", "velocity", "normals". Vertex (row k, sample i) is k * n + i, with n the
// curve's samples plus any seeds refinement inserted ("q" gives each vertex's parameter).
absl::StatusOr<std::vector<mesh::PolyData>> StreakSurfaces(
    const integrate::VelocitySource& source, const SeedingCurve& curve,
    const StreakSurfaceParams& params, const OperationControl* control = nullptr);

}  // namespace clearflow::surface
