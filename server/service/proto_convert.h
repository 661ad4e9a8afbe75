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

// seed_points 0 of the requests whose seeding line does not start a front (time lines,
// streak surfaces); stream and path surfaces fit theirs to the fronts (FitSeedLineToFronts).
inline constexpr int kDefaultSeedPoints = 100;

// A seeding curve sampled at `seed_points` (0 = kDefaultSeedPoints) particles: a straight line
// (start, end) or a polyline.
struct SeedLine {
  surface::SeedingCurve curve;
  std::vector<math::Vec3> points;    // the samples, q = i / (n - 1)
  std::vector<math::Vec3> polyline;  // the curve's vertices (the two ends of a line)
};
absl::StatusOr<SeedLine> SeedLineFromProto(const v1::Vec3& start, const v1::Vec3& end,
                                           uint32_t seed_points);
// The most vertices a request's seed_curve may have.
inline constexpr int kMaxSeedCurveVertices = 100'000;
// A stream surface's seeding curve: the polyline `curve` when it has vertices (then seed_start
// and seed_end must be unset: InvalidArgument naming seed_curve otherwise), else the line
// start-end. InvalidArgument naming seed_curve[i] for a non-finite vertex, seed_curve for fewer
// than 2 vertices, more than kMaxSeedCurveVertices, or zero length.
absl::StatusOr<SeedLine> SeedCurveFromProto(const google::protobuf::RepeatedPtrField<v1::Vec3>& curve,
                                            const v1::Vec3* start, const v1::Vec3* end,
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

// --- the seeding line of a stream or path surface -------------------------------------------
// With seed_points 0 the line gets as many particles as make their spacing the fronts'
// spacing, so that the first strips are made of near-square cells: a fixed 100 on a short
// line with small front steps gave slivers (a 0.016-long line, 100 points and 0.001 steps:
// median smallest angle 3.3 degrees). The count is capped at kMaxAutoSeedPoints; above it the
// seed spacing exceeds the front spacing (cells elongated along the line, as many particles as
// a longer line would get).
inline constexpr int kMaxAutoSeedPoints = 1000;
// Points of the line whose speeds give the median speed of time fronts.
inline constexpr int kFrontSpeedSamples = 33;

// The distance between consecutive fronts near the seeding line: params.front_step_length for
// arc-length fronts; for time fronts front_step_time x the median speed |u| at
// params.seed_time over kFrontSpeedSamples evenly spaced points of the line (points without
// a velocity, outside the data or in invalid regions, are skipped; NaN when none has one).
double FrontSpacing(const surface::StreamSurfaceParams& params,
                    const surface::SeedingCurve& curve, const integrate::VelocitySource& source);

// round(length / spacing) + 1 clamped to [2, kMaxAutoSeedPoints]; kDefaultSeedPoints when
// the spacing is not finite and > 0 (no velocity on the line, or a stagnant one).
int SeedPointsForSpacing(double length, double spacing);

// For a request's seed_points of 0: resamples *line at SeedPointsForSpacing(length,
// FrontSpacing(...)) particles and sets params->max_edge_length to the new seed spacing (the
// fronts' target edge). An explicit seed_points leaves both as they are. Returns the count
// the line has.
absl::StatusOr<int> FitSeedLineToFronts(uint32_t seed_points, const integrate::VelocitySource& source,
                                        SeedLine* line, surface::StreamSurfaceParams* params);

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
