// Streamlines (eq 3.6-3.7) and path lines (eq 3.8-3.9) from many seeds at once, in parallel
// (OpenMP threads claim seeds dynamically and trace several curves in lock-step each; every
// curve depends only on its seed, so results are bit-identical for any thread count), and
// their conversion to mesh::PolyData.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/field/point_array.h"
#include "common/integrate/curve_tracer.h"
#include "common/integrate/integrator_params.h"
#include "common/integrate/velocity_source.h"
#include "common/mesh/poly_data.h"
#include "common/status/operation_control.h"

namespace clearflow::integrate {

// A point array (on the source's grid) to sample trilinearly at every vertex.
struct AttributeSpec {
  std::string name;
  const field::PointArray* array = nullptr;
};

inline constexpr int64_t kMaxSeeds = 10'000'000;
inline constexpr int64_t kMaxTotalVerticesLimit = 500'000'000;

struct CurveParams {
  IntegratorParams integrator;
  Direction direction = Direction::kForward;
  // Streamlines: the instant whose field is integrated (ignored by steady sources).
  // Path lines: the release time of seeds without their own time.
  double seed_time = 0.0;
  int num_threads = 0;  // 0 = OpenMP's default
  // Upper bound on seeds x (max_steps + 1) (x2 for kBoth): ResourceExhausted beyond it, so a
  // request cannot allocate without bound. At most kMaxTotalVerticesLimit.
  int64_t max_total_vertices = 100'000'000;

  absl::Status Validate() const;
};

struct Curve {
  // Polyline order: for kBoth the backward half (reversed) comes first, then the seed, then
  // the forward half; time and arc length are signed relative to the seed.
  std::vector<CurveVertex> vertices;
  Termination termination_forward = Termination::kNone;   // kNone: not traced forward
  Termination termination_backward = Termination::kNone;  // kNone: not traced backward
  std::vector<float> attributes;  // per vertex: every attribute's components, in spec order
};

struct CurveSet {
  std::vector<Curve> curves;  // one per seed, in seed order
  std::vector<std::string> attribute_names;
  std::vector<int> attribute_components;
  int64_t NumVertices() const;
  int AttributeStride() const;
};

// Bad seeds (outside the domain, in an invalid region, NaN) give an empty curve with the
// reason; bad parameters, attribute arrays of the wrong size, or too many seeds/vertices
// give an error naming the limit. `control` (may be null) is polled per chunk of seeds and
// every ~1000 lock-step rounds: Cancelled "cancelled during streamlines" / "... path lines";
// progress is seeds done / seeds, ending at 1.
absl::StatusOr<CurveSet> TraceStreamlines(const VelocitySource& source,
                                          std::span<const Vec3> seeds, const CurveParams& params,
                                          std::span<const AttributeSpec> attributes = {},
                                          const OperationControl* control = nullptr);

// Path lines released at seed_times[i] (or params.seed_time when seed_times is empty); they
// end with kEndOfData where the source's time range ends.
absl::StatusOr<CurveSet> TracePathlines(const VelocitySource& source,
                                        std::span<const Vec3> seeds,
                                        std::span<const double> seed_times,
                                        const CurveParams& params,
                                        std::span<const AttributeSpec> attributes = {},
                                        const OperationControl* control = nullptr);

// One polyline per seed in seed order (empty ones included). Point arrays "time",
// "arc_length", "seed_id", "speed", "velocity" and the attributes; cell arrays "seed_id",
// "termination" and "termination_backward" (Termination values).
mesh::PolyData ToPolyData(const CurveSet& curves, int num_threads = 0);

// TraceStreamlines / TracePathlines + ToPolyData in one go, bit-identical to them, for callers
// that only want the geometry: no CurveSet (64 bytes a vertex, one allocation per curve) is
// built; vertices go once through per-thread huge-page arenas into huge-page PolyData arrays.
absl::StatusOr<mesh::PolyData> TraceStreamlinesToPolyData(
    const VelocitySource& source, std::span<const Vec3> seeds, const CurveParams& params,
    std::span<const AttributeSpec> attributes = {}, const OperationControl* control = nullptr);
absl::StatusOr<mesh::PolyData> TracePathlinesToPolyData(
    const VelocitySource& source, std::span<const Vec3> seeds,
    std::span<const double> seed_times, const CurveParams& params,
    std::span<const AttributeSpec> attributes = {}, const OperationControl* control = nullptr);

}  // namespace clearflow::integrate
