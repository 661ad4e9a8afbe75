// Families of particles released from fixed seeds at given times and followed through an
// unsteady (or steady) flow: the engine behind time lines (eq 3.11), streak lines (3.10),
// time surfaces (3.15) and streak surfaces (3.14). Particle (row k, seed i) is released at
// release_times[k] from seeds[i]; at each output time the family reports every released
// particle's position, so vertex counts and order correspond one to one across outputs.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "common/integrate/integrator_params.h"
#include "common/integrate/velocity_source.h"
#include "common/mesh/poly_data.h"
#include "common/status/operation_control.h"

namespace clearflow::integrate {

inline constexpr int64_t kMaxFamilyValues = 200'000'000;  // seeds x releases x outputs
// The stage AdvectFamily reports progress under and names when cancelled.
inline constexpr char kFamilyStage[] = "particle family";

struct FamilyParams {
  IntegratorParams integrator;  // max_time / max_length apply per particle
  std::vector<double> release_times;  // increasing; particles of row k start at [k]
  std::vector<double> output_times;   // increasing, >= release_times[0]
  int num_threads = 0;
  absl::Status Validate(size_t num_seeds) const;
};

struct FamilySnapshot {
  double time = 0.0;
  int64_t rows = 0;                 // release rows so far (release_times <= time)
  std::vector<Vec3> positions;      // rows x seeds, row-major (seed fastest)
  std::vector<Vec3> velocities;
  std::vector<uint8_t> alive;       // 0 once the particle terminated (it keeps its last position)
  std::vector<Termination> termination;  // kNone while alive
};

// Errors: InvalidArgument for bad params, ResourceExhausted beyond kMaxFamilyValues,
// Cancelled "cancelled during particle family" when `control` (may be null; polled per
// release / output step and every 64 particles) is cancelled. Progress (stage kFamilyStage):
// output times done / output times.
absl::StatusOr<std::vector<FamilySnapshot>> AdvectFamily(const VelocitySource& source,
                                                         std::span<const Vec3> seeds,
                                                         const FamilyParams& params,
                                                         const OperationControl* control = nullptr);

// Time lines: the seeding curve's points released once at release_times[0]; one polyline
// per output time (split where particles died), point arrays "q" (index / (n - 1)) and "time".
absl::StatusOr<std::vector<mesh::PolyData>> TimeLines(const VelocitySource& source,
                                                      std::span<const Vec3> curve_points,
                                                      const FamilyParams& params,
                                                      const OperationControl* control = nullptr);
// Streak lines: each seed releases a particle at every release time; at each output time one
// polyline per seed (in seed order) through its living particles, newest (at the seed) first;
// point arrays "release_time", "time", "seed_id".
absl::StatusOr<std::vector<mesh::PolyData>> StreakLines(const VelocitySource& source,
                                                        std::span<const Vec3> seeds,
                                                        const FamilyParams& params,
                                                        const OperationControl* control = nullptr);

}  // namespace clearflow::integrate
