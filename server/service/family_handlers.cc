// Time-dependent integral structures: path lines and path surfaces (one result), streak
// lines, time lines, streak surfaces and time surfaces (families: one mesh per output time).
// Translate and validate, advect through the time-dependent field (an unsteady source over the
// steps the times need; a steady dataset is a frozen field), return the geometry as .vtp.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "absl/strings/str_cat.h"
#include "common/integrate/integral_curves.h"
#include "common/integrate/particle_family.h"
#include "common/io/vtp_writer.h"
#include "common/status/field_violation.h"
#include "common/status/operation_control.h"
#include "common/status/status_macros.h"
#include "common/surface/mesh_quality.h"
#include "common/surface/stream_surface.h"
#include "common/surface/time_surface.h"
#include "common/surface/timed_attributes.h"
#include "common/derived/attributes.h"
#include "server/service/clearflow_service.h"
#include "server/service/proto_convert.h"

namespace clearflow::server {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A family answer carries every member's .vtp in one message: keep it well below the
// clients' 256 MiB receive limit, and point at the session route beyond it.
constexpr size_t kMaxFamilyResponseBytes = size_t{200} << 20;

absl::Status CheckSession(SessionStore& sessions, const std::string& session) {
  if (session.empty()) return absl::OkStatus();
  return sessions.Get(session).status();
}

// Families move particles forward in time only.
absl::StatusOr<integrate::IntegratorParams> FamilyIntegrator(const v1::IntegrationParams& p) {
  ASSIGN_OR_RETURN(integrate::CurveParams params, FromProto(p));
  if (params.direction != integrate::Direction::kForward)
    return status::InvalidField("params.direction",
                                "must be forward for a family (particles move forward in time)");
  return params.integrator;
}

struct MemberCounts {
  uint64_t alive = 0;
  uint64_t ended = 0;
};

// Alive / ended vertices of a surface member from its "alive" point array.
MemberCounts SurfaceCounts(const mesh::PolyData& poly) {
  MemberCounts c;
  if (const mesh::DataArray* a = poly.FindPointArray("alive"))
    for (float v : a->values) ++(v != 0 ? c.alive : c.ended);
  return c;
}

// Parameter-space refinement of a surface family; 0 = none.
absl::StatusOr<surface::FamilyRefinement> Refinement(double max_edge_length) {
  if (!(std::isfinite(max_edge_length) && max_edge_length >= 0))
    return status::InvalidField(
        "max_edge_length",
        absl::StrCat("must be finite and >= 0 (0 = no refinement), got ", max_edge_length));
  surface::FamilyRefinement refinement;
  refinement.max_edge_length = max_edge_length;
  if (absl::Status s = refinement.Validate(); !s.ok())
    return status::InvalidField("max_edge_length", std::string(s.message()),
                                absl::StrCat("max_edge_length: ", s.message()));
  return refinement;
}

// Derived attributes of a time-dependent dataset on every step from the one at or before t0 to
// the one at or after t1, for sampling at any time in [t0, t1]; `keep` holds the arrays (and
// their steps) alive. Errors name "attributes[i]".
struct TimedAttributes {
  std::vector<surface::TimedAttribute> attributes;
  std::vector<std::shared_ptr<const void>> keep;
};
absl::StatusOr<TimedAttributes> ResolveTimedAttributes(
    const google::protobuf::RepeatedPtrField<std::string>& names, DatasetRegistry& registry,
    const std::string& dataset, const field::TimeSeries& series, double t0, double t1) {
  TimedAttributes out;
  if (names.empty()) return out;
  ASSIGN_OR_RETURN(const field::TimeSeries::Bracket first, series.Locate(t0));
  ASSIGN_OR_RETURN(const field::TimeSeries::Bracket last, series.Locate(t1));
  for (int i = 0; i < names.size(); ++i) {
    const std::string field = absl::StrCat("attributes[", i, "]");
    auto attribute = derived::AttributeFromName(std::string_view(names[i]));
    if (!attribute.ok())
      return status::InvalidField(field, std::string(attribute.status().message()),
                                  absl::StrCat(field, ": ", attribute.status().message()));
    surface::TimedAttribute timed{names[i], {}, {}, {}};
    for (size_t step = first.lower; step <= last.upper; ++step) {
      ASSIGN_OR_RETURN(auto fields, registry.Derived(dataset, step));
      ASSIGN_OR_RETURN(auto array, registry.Attribute(fields, *attribute));
      timed.times.push_back(series.IsSteady() ? 0.0 : series.Time(step));
      timed.steps.push_back(fields->snapshot().get());
      timed.arrays.push_back(array.get());
      out.keep.push_back(fields);
      out.keep.push_back(array);
    }
    RETURN_IF_ERROR(surface::CheckTimedAttribute(timed));
    out.attributes.push_back(std::move(timed));
  }
  return out;
}

// Serializes (unless only stored) and stores (when a session is named) every member.
template <typename Request>
absl::Status EmitFamily(SessionStore& sessions, const Request& request, const char* kind,
                        std::vector<mesh::PolyData> meshes, const std::vector<double>& times,
                        const std::vector<MemberCounts>& counts,
                        v1::ComputeFamilyResponse& response) {
  const bool send = request.session().empty() || !request.omit_geometry();
  size_t total = 0;
  for (size_t k = 0; k < meshes.size(); ++k) {
    v1::FamilyMember* m = response.add_members();
    const mesh::PolyData& poly = meshes[k];
    m->set_time(times[k]);
    m->set_num_points(uint64_t(poly.NumPoints()));
    m->set_num_lines(uint64_t(poly.NumLines()));
    m->set_num_triangles(poly.triangles.size());
    m->set_alive(counts[k].alive);
    m->set_ended(counts[k].ended);
    if (send) {
      m->set_vtp(io::VtpBytes(poly));
      total += m->vtp().size();
      if (total > kMaxFamilyResponseBytes)
        return absl::ResourceExhaustedError(absl::StrCat(
            "the family's .vtp files exceed ", kMaxFamilyResponseBytes >> 20,
            " MiB, the most one response carries; name a session with omit_geometry and fetch "
            "the members one by one"));
    }
  }
  if (!request.session().empty()) {
    ASSIGN_OR_RETURN(std::string family, sessions.NewFamily(request.session()));
    for (size_t k = 0; k < meshes.size(); ++k) {
      ASSIGN_OR_RETURN(std::string object,
                       sessions.AddObject(request.session(), kind, request.dataset(),
                                          std::move(meshes[k]), family));
      response.mutable_members(int(k))->set_object(object);
    }
    response.set_family(family);
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ClearFlowServiceImpl::HandlePathlines(const v1::ComputePathlinesRequest& request,
                                                   v1::ComputeStreamlinesResponse& response,
                                                   const OperationControl* control) {
  const auto start = Clock::now();
  ASSIGN_OR_RETURN(std::vector<math::Vec3> seeds, SeedsFromProto(request.seeds(), "seeds"));
  ASSIGN_OR_RETURN(integrate::CurveParams params, FromProto(request.params()));
  RETURN_IF_ERROR(CheckSession(sessions_, request.session()));
  ASSIGN_OR_RETURN(auto series, status::NameField(registry_.Open(request.dataset()), "dataset"));
  const TimeRange range = RangeOf(*series);
  ASSIGN_OR_RETURN(params.seed_time,
                   SeedTime(request.has_seed_time(), request.seed_time(), range));
  // Only the steps the curves can reach are loaded.
  const double t0 = params.direction == integrate::Direction::kForward ? params.seed_time
                                                                       : range.start;
  const double t1 = params.direction == integrate::Direction::kBackward ? params.seed_time
                                                                        : range.end;
  ASSIGN_OR_RETURN(auto source, integrate::UnsteadyVelocitySource::Make(*series, t0, t1));
  ASSIGN_OR_RETURN(mesh::PolyData poly, integrate::TracePathlinesToPolyData(
                                            source, seeds, {}, params, {}, control));
  AddTerminationCounts(poly, response);
  response.set_num_curves(uint64_t(poly.NumLines()));
  response.set_num_points(uint64_t(poly.NumPoints()));
  if (request.session().empty() || !request.omit_geometry()) response.set_vtp(io::VtpBytes(poly));
  if (!request.session().empty()) {
    ASSIGN_OR_RETURN(std::string object, sessions_.AddObject(request.session(), "pathlines",
                                                             request.dataset(), std::move(poly)));
    response.set_object(object);
  }
  response.set_compute_seconds(SecondsSince(start));
  return absl::OkStatus();
}

absl::Status ClearFlowServiceImpl::HandlePathSurface(const v1::ComputePathSurfaceRequest& request,
                                                     v1::ComputeStreamSurfaceResponse& response,
                                                     const OperationControl* control) {
  const auto start = Clock::now();
  ASSIGN_OR_RETURN(SeedLine line, SeedLineFromProto(request.seed_start(), request.seed_end(),
                                                    request.seed_points()));
  ASSIGN_OR_RETURN(surface::StreamSurfaceParams params,
                   FrontParams(request.params(), FrontExtentOf(request), line.curve));
  RETURN_IF_ERROR(CheckSession(sessions_, request.session()));
  ASSIGN_OR_RETURN(auto series, status::NameField(registry_.Open(request.dataset()), "dataset"));
  const TimeRange range = RangeOf(*series);
  ASSIGN_OR_RETURN(params.seed_time,
                   SeedTime(request.has_seed_time(), request.seed_time(), range));
  const bool forward = params.direction == integrate::Direction::kForward;
  ASSIGN_OR_RETURN(auto source,
                   integrate::UnsteadyVelocitySource::Make(
                       *series, forward ? params.seed_time : range.start,
                       forward ? range.end : params.seed_time));
  // seed_points 0: as many particles as make the seed spacing the front spacing (the speeds
  // at the release time).
  ASSIGN_OR_RETURN(const int seed_points,
                   FitSeedLineToFronts(request.seed_points(), source, &line, &params));
  ASSIGN_OR_RETURN(TimedAttributes attributes,
                   ResolveTimedAttributes(request.attributes(), registry_, request.dataset(),
                                          *series, forward ? params.seed_time : range.start,
                                          forward ? range.end : params.seed_time));
  ASSIGN_OR_RETURN(surface::IntegralSurface result,
                   surface::PathSurface(source, line.curve, params, {}, control));
  if (const mesh::DataArray* time = result.mesh.FindPointArray("time");
      time != nullptr && !attributes.attributes.empty()) {
    // `time` is each particle's integration time from the seed line; the field's time is
    // seed_time plus (or, backward, minus) it.
    std::vector<double> times(time->values.size());
    for (size_t v = 0; v < times.size(); ++v)
      times[v] = params.seed_time + (forward ? 1.0 : -1.0) * double(time->values[v]);
    surface::SampleTimedAttributes(attributes.attributes, times, &result.mesh);
  }
  const surface::MeshQuality quality =
      surface::ComputeQuality(result.mesh, params.max_edge_length);
  if (request.session().empty() || !request.omit_geometry())
    response.set_vtp(io::VtpBytes(result.mesh));
  response.set_num_vertices(uint64_t(result.mesh.NumPoints()));
  response.set_num_triangles(result.mesh.triangles.size());
  if (!request.session().empty()) {
    ASSIGN_OR_RETURN(std::string object,
                     sessions_.AddObject(request.session(), "path_surface", request.dataset(),
                                         std::move(result.mesh)));
    response.set_object(object);
  }
  response.set_min_angle_degrees(quality.min_angle_deg);
  response.set_angle_p01_degrees(quality.angle_p01_deg);
  response.set_angle_median_degrees(quality.angle_median_deg);
  response.set_max_edge_ratio(quality.max_edge_over_target);
  response.set_area(quality.area);
  response.set_seed_points_used(uint32_t(seed_points));
  response.set_compute_seconds(SecondsSince(start));
  return absl::OkStatus();
}

absl::Status ClearFlowServiceImpl::HandleStreaklines(const v1::ComputeStreaklinesRequest& request,
                                                     v1::ComputeFamilyResponse& response,
                                                     const OperationControl* control) {
  const auto start = Clock::now();
  ASSIGN_OR_RETURN(std::vector<math::Vec3> seeds, SeedsFromProto(request.seeds(), "seeds"));
  integrate::FamilyParams params;
  ASSIGN_OR_RETURN(params.integrator, FamilyIntegrator(request.params()));
  RETURN_IF_ERROR(CheckSession(sessions_, request.session()));
  ASSIGN_OR_RETURN(auto series, status::NameField(registry_.Open(request.dataset()), "dataset"));
  const TimeRange range = RangeOf(*series);
  ASSIGN_OR_RETURN(params.release_times, TimesFromProto(request.release_times(), "release_times",
                                                        range));
  ASSIGN_OR_RETURN(params.output_times, TimesFromProto(request.output_times(), "output_times",
                                                       range));
  RETURN_IF_ERROR(CheckOutputsAfter(params.output_times, params.release_times.front(),
                                    "release_times[0]"));
  ASSIGN_OR_RETURN(auto source, integrate::UnsteadyVelocitySource::Make(
                                    *series, params.release_times.front(),
                                    params.output_times.back()));
  ASSIGN_OR_RETURN(std::vector<mesh::PolyData> meshes,
                   integrate::StreakLines(source, seeds, params, control));
  std::vector<MemberCounts> counts;
  for (size_t k = 0; k < meshes.size(); ++k) {
    const double t = params.output_times[k];
    const uint64_t rows = uint64_t(
        std::upper_bound(params.release_times.begin(), params.release_times.end(), t) -
        params.release_times.begin());
    const uint64_t alive = uint64_t(meshes[k].NumPoints());
    counts.push_back({alive, rows * seeds.size() - alive});
  }
  RETURN_IF_ERROR(EmitFamily(sessions_, request, "streaklines", std::move(meshes),
                             params.output_times, counts, response));
  response.set_compute_seconds(SecondsSince(start));
  return absl::OkStatus();
}

absl::Status ClearFlowServiceImpl::HandleTimelines(const v1::ComputeTimelinesRequest& request,
                                                   v1::ComputeFamilyResponse& response,
                                                   const OperationControl* control) {
  const auto start = Clock::now();
  ASSIGN_OR_RETURN(SeedLine line, SeedLineFromProto(request.seed_start(), request.seed_end(),
                                                    request.seed_points()));
  integrate::FamilyParams params;
  ASSIGN_OR_RETURN(params.integrator, FamilyIntegrator(request.params()));
  RETURN_IF_ERROR(CheckSession(sessions_, request.session()));
  ASSIGN_OR_RETURN(auto series, status::NameField(registry_.Open(request.dataset()), "dataset"));
  const TimeRange range = RangeOf(*series);
  ASSIGN_OR_RETURN(double seed_time,
                   SeedTime(request.has_seed_time(), request.seed_time(), range));
  params.release_times = {seed_time};
  ASSIGN_OR_RETURN(params.output_times, TimesFromProto(request.output_times(), "output_times",
                                                       range));
  RETURN_IF_ERROR(CheckOutputsAfter(params.output_times, seed_time, "seed_time"));
  ASSIGN_OR_RETURN(auto source, integrate::UnsteadyVelocitySource::Make(
                                    *series, seed_time, params.output_times.back()));
  ASSIGN_OR_RETURN(std::vector<mesh::PolyData> meshes,
                   integrate::TimeLines(source, line.points, params, control));
  std::vector<MemberCounts> counts;
  for (const mesh::PolyData& m : meshes) {
    const uint64_t alive = uint64_t(m.NumPoints());
    counts.push_back({alive, line.points.size() - alive});
  }
  RETURN_IF_ERROR(EmitFamily(sessions_, request, "timelines", std::move(meshes),
                             params.output_times, counts, response));
  response.set_compute_seconds(SecondsSince(start));
  return absl::OkStatus();
}

absl::Status ClearFlowServiceImpl::HandleStreakSurfaces(
    const v1::ComputeStreakSurfacesRequest& request, v1::ComputeFamilyResponse& response,
    const OperationControl* control) {
  const auto start = Clock::now();
  ASSIGN_OR_RETURN(SeedLine line, SeedLineFromProto(request.seed_start(), request.seed_end(),
                                                    request.seed_points()));
  surface::StreakSurfaceParams params;
  ASSIGN_OR_RETURN(params.integrator, FamilyIntegrator(request.params()));
  ASSIGN_OR_RETURN(params.refinement, Refinement(request.max_edge_length()));
  RETURN_IF_ERROR(CheckSession(sessions_, request.session()));
  ASSIGN_OR_RETURN(auto series, status::NameField(registry_.Open(request.dataset()), "dataset"));
  const TimeRange range = RangeOf(*series);
  ASSIGN_OR_RETURN(params.release_times, TimesFromProto(request.release_times(), "release_times",
                                                        range));
  ASSIGN_OR_RETURN(params.output_times, TimesFromProto(request.output_times(), "output_times",
                                                       range));
  RETURN_IF_ERROR(CheckOutputsAfter(params.output_times, params.release_times.front(),
                                    "release_times[0]"));
  ASSIGN_OR_RETURN(auto source, integrate::UnsteadyVelocitySource::Make(
                                    *series, params.release_times.front(),
                                    params.output_times.back()));
  ASSIGN_OR_RETURN(TimedAttributes attributes,
                   ResolveTimedAttributes(request.attributes(), registry_, request.dataset(),
                                          *series, params.release_times.front(),
                                          params.output_times.back()));
  ASSIGN_OR_RETURN(std::vector<mesh::PolyData> meshes,
                   surface::StreakSurfaces(source, line.curve, params, control));
  for (size_t k = 0; k < meshes.size(); ++k)
    surface::SampleTimedAttributes(attributes.attributes, params.output_times[k], &meshes[k]);
  std::vector<MemberCounts> counts;
  for (const mesh::PolyData& m : meshes) counts.push_back(SurfaceCounts(m));
  RETURN_IF_ERROR(EmitFamily(sessions_, request, "streak_surface", std::move(meshes),
                             params.output_times, counts, response));
  response.set_compute_seconds(SecondsSince(start));
  return absl::OkStatus();
}

absl::Status ClearFlowServiceImpl::HandleTimeSurfaces(const v1::ComputeTimeSurfacesRequest& request,
                                                      v1::ComputeFamilyResponse& response,
                                                      const OperationControl* control) {
  const auto start = Clock::now();
  ASSIGN_OR_RETURN(surface::SeedingPatch patch, PatchFromProto(request));
  surface::TimeSurfaceParams params;
  ASSIGN_OR_RETURN(params.integrator, FamilyIntegrator(request.params()));
  ASSIGN_OR_RETURN(params.refinement, Refinement(request.max_edge_length()));
  RETURN_IF_ERROR(CheckSession(sessions_, request.session()));
  ASSIGN_OR_RETURN(auto series, status::NameField(registry_.Open(request.dataset()), "dataset"));
  const TimeRange range = RangeOf(*series);
  ASSIGN_OR_RETURN(params.seed_time,
                   SeedTime(request.has_seed_time(), request.seed_time(), range));
  ASSIGN_OR_RETURN(params.output_times, TimesFromProto(request.output_times(), "output_times",
                                                       range));
  RETURN_IF_ERROR(CheckOutputsAfter(params.output_times, params.seed_time, "seed_time"));
  ASSIGN_OR_RETURN(auto source, integrate::UnsteadyVelocitySource::Make(
                                    *series, params.seed_time, params.output_times.back()));
  ASSIGN_OR_RETURN(TimedAttributes attributes,
                   ResolveTimedAttributes(request.attributes(), registry_, request.dataset(),
                                          *series, params.seed_time, params.output_times.back()));
  ASSIGN_OR_RETURN(std::vector<mesh::PolyData> meshes,
                   surface::TimeSurfaces(source, patch, params, control));
  for (size_t k = 0; k < meshes.size(); ++k)
    surface::SampleTimedAttributes(attributes.attributes, params.output_times[k], &meshes[k]);
  std::vector<MemberCounts> counts;
  for (const mesh::PolyData& m : meshes) counts.push_back(SurfaceCounts(m));
  RETURN_IF_ERROR(EmitFamily(sessions_, request, "time_surface", std::move(meshes),
                             params.output_times, counts, response));
  response.set_compute_seconds(SecondsSince(start));
  return absl::OkStatus();
}

// --- the RPCs (through Serve: request id, worker pool, cancellation, log line) -----------

grpc::Status ClearFlowServiceImpl::ComputePathlines(grpc::ServerContext* context,
    const v1::ComputePathlinesRequest* request, v1::ComputeStreamlinesResponse* response) {
  return ServeWithControl("ComputePathlines", context, *request, *response,
                          &ClearFlowServiceImpl::HandlePathlines);
}

grpc::Status ClearFlowServiceImpl::ComputePathSurface(grpc::ServerContext* context,
    const v1::ComputePathSurfaceRequest* request, v1::ComputeStreamSurfaceResponse* response) {
  return ServeWithControl("ComputePathSurface", context, *request, *response,
                          &ClearFlowServiceImpl::HandlePathSurface);
}

grpc::Status ClearFlowServiceImpl::ComputeStreaklines(grpc::ServerContext* context,
    const v1::ComputeStreaklinesRequest* request, v1::ComputeFamilyResponse* response) {
  return ServeWithControl("ComputeStreaklines", context, *request, *response,
                          &ClearFlowServiceImpl::HandleStreaklines);
}

grpc::Status ClearFlowServiceImpl::ComputeTimelines(grpc::ServerContext* context,
    const v1::ComputeTimelinesRequest* request, v1::ComputeFamilyResponse* response) {
  return ServeWithControl("ComputeTimelines", context, *request, *response,
                          &ClearFlowServiceImpl::HandleTimelines);
}

grpc::Status ClearFlowServiceImpl::ComputeStreakSurfaces(grpc::ServerContext* context,
    const v1::ComputeStreakSurfacesRequest* request, v1::ComputeFamilyResponse* response) {
  return ServeWithControl("ComputeStreakSurfaces", context, *request, *response,
                          &ClearFlowServiceImpl::HandleStreakSurfaces);
}

grpc::Status ClearFlowServiceImpl::ComputeTimeSurfaces(grpc::ServerContext* context,
    const v1::ComputeTimeSurfacesRequest* request, v1::ComputeFamilyResponse* response) {
  return ServeWithControl("ComputeTimeSurfaces", context, *request, *response,
                          &ClearFlowServiceImpl::HandleTimeSurfaces);
}

}  // namespace clearflow::server
