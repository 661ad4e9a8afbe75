// Request messages -> typed parameters of common/ algorithms. Every conversion validates what
// the message can get wrong (finite numbers, counts within limits) and names the field.
#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "clearflow/v1/clearflow_service.pb.h"
#include "common/integrate/integral_curves.h"
#include "common/field/time_series.h"
#include "common/math/vec3.h"
#include "common/surface/seeding.h"
#include "common/surface/stream_surface.h"

namespace clearflow::server {

// `field` is the message path used in error messages, e.g. "seeds[3]".
absl::StatusOr<math::Vec3> FromProto(const v1::Vec3& v, const std::string& field);
// Zero fields take the server defaults (see IntegrationParams in the proto).
absl::StatusOr<integrate::CurveParams> FromProto(const v1::IntegrationParams& params);

// --- time-dependent requests (family_handlers.cc, interact_handler.cc) ---

// At least 1 and at most integrate::kMaxSeeds finite points; errors name `field`[i].
absl::StatusOr<std::vector<math::Vec3>> SeedsFromProto(
    const google::protobuf::RepeatedPtrField<v1::Vec3>& seeds, const std::string& field);

// The time span a dataset can answer; a steady dataset (one step) answers any time.
struct TimeRange {
  double start = 0.0;
  double end = 0.0;
  bool steady = true;
};
TimeRange RangeOf(const field::TimeSeries& series);

// The release time: `value` when set, else the dataset's first time. InvalidArgument naming
// seed_time when it is not finite or outside the range.
absl::StatusOr<double> SeedTime(bool has_value, double value, const TimeRange& range);

inline constexpr int kMaxFamilyTimes = 10'000;  // entries of one TimeList
// A TimeList (explicit times, or start/end/count) as strictly increasing times within the
// range; errors name `field` ("output_times[3]") and the limit.
absl::StatusOr<std::vector<double>> TimesFromProto(const v1::TimeList& list,
                                                   const std::string& field,
                                                   const TimeRange& range);
// InvalidArgument unless outputs.front() >= first (what `first_field` names).
absl::Status CheckOutputsAfter(const std::vector<double>& outputs, double first,
                               const std::string& first_field);

// A straight seeding line sampled at `seed_points` (0 = 100) particles.
struct SeedLine {
  surface::SeedingCurve curve;
  std::vector<math::Vec3> points;  // the samples, q = i / (n - 1)
};
absl::StatusOr<SeedLine> SeedLineFromProto(const v1::Vec3& start, const v1::Vec3& end,
                                           uint32_t seed_points);

// Stream / path surface front parameters: fronts spaced by params.step (0 = 0.05) in the
// front's unit, up to `length`; target edge = the seeding line's initial spacing.
absl::StatusOr<surface::StreamSurfaceParams> FrontParams(const v1::IntegrationParams& params,
                                                         v1::FrontAdvance front, double length,
                                                         const surface::SeedingCurve& curve);

// The seeding patch of a time-surface request (res 0 = 20), validated.
absl::StatusOr<surface::SeedingPatch> PatchFromProto(const v1::ComputeTimeSurfacesRequest& r);

}  // namespace clearflow::server
