// Request messages -> typed parameters of common/ algorithms. Every conversion validates what
// the message can get wrong (finite numbers, counts within limits) and names the field.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "clearflow/v1/clearflow_service.pb.h"
#include "common/field/time_series.h"
#include "common/integrate/integral_curves.h"
#include "common/math/vec3.h"
#include "common/mesh/poly_data.h"
#include "common/surface/seeding.h"
#include "common/surface/stream_surface.h"
#include "server/session/session_store.h"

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

// How far a surface's front advances: the request's front_extent oneof.
struct FrontExtent {
  surface::FrontAdvance advance = surface::FrontAdvance::kArcLength;
  double amount = 0.0;  // arc length or integration time
  std::string field;    // "arc_length" / "integration_time"; empty when the oneof is unset
};
// ComputeStreamSurfaceRequest and ComputePathSurfaceRequest share the oneof's shape.
template <typename Request>
FrontExtent FrontExtentOf(const Request& request) {
  switch (request.front_extent_case()) {
    case Request::kArcLength:
      return {surface::FrontAdvance::kArcLength, request.arc_length(), "arc_length"};
    case Request::kIntegrationTime:
      return {surface::FrontAdvance::kTime, request.integration_time(), "integration_time"};
    default: return {};
  }
}

// Stream / path surface front parameters: fronts spaced by params.step_size (0 = 0.05) in the
// front's unit, up to the extent; target edge = the seeding line's initial spacing.
// InvalidArgument naming the field (arc_length, params.direction, ...).
absl::StatusOr<surface::StreamSurfaceParams> FrontParams(const v1::IntegrationParams& params,
                                                         const FrontExtent& extent,
                                                         const surface::SeedingCurve& curve);

// The seeding patch of a time-surface request (res 0 = 20), validated.
absl::StatusOr<surface::SeedingPatch> PatchFromProto(const v1::ComputeTimeSurfacesRequest& r);

// --- results -> responses -------------------------------------------------------------------

// Counts of every curve's termination reasons from the cell arrays TraceStreamlinesToPolyData
// and TracePathlinesToPolyData write ("termination", "termination_backward"), one entry per
// reason, in the enum's order.
void AddTerminationCounts(const mesh::PolyData& poly, v1::ComputeStreamlinesResponse& response);

// What ListObjects and ImportObject say about an object.
void ToProto(const SessionObject& object, v1::ObjectInfo& out);

}  // namespace clearflow::server
