// ComputeStreamlines and ComputeStreamSurface: translate, run common/integrate and
// common/surface on the step's field, return the geometry as .vtp bytes.
#include <chrono>

#include "absl/strings/str_cat.h"
#include "common/derived/attributes.h"
#include "common/io/vtp_writer.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "common/surface/mesh_quality.h"
#include "common/surface/stream_surface.h"
#include "server/service/clearflow_service.h"
#include "server/service/guarded.h"
#include "server/service/proto_convert.h"
#include "server/service/request_checks.h"

namespace clearflow::server {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Derived attributes to sample along curves or surfaces; `keep` holds the arrays alive.
// Computed through the registry, so their bytes count against the cache budget.
absl::Status ResolveAttributes(const google::protobuf::RepeatedPtrField<std::string>& names,
                               DatasetRegistry& registry,
                               const std::shared_ptr<derived::DerivedFields>& fields,
                               std::vector<std::shared_ptr<const field::PointArray>>& keep,
                               std::vector<integrate::AttributeSpec>& specs) {
  for (int i = 0; i < names.size(); ++i) {
    auto attribute = derived::AttributeFromName(std::string_view(names[i]));
    if (!attribute.ok()) {
      const std::string field = absl::StrCat("attributes[", i, "]");
      const std::string message = absl::StrCat(field, ": ", attribute.status().message());
      if (attribute.status().code() == absl::StatusCode::kInvalidArgument)
        return status::InvalidField(field, std::string(attribute.status().message()), message);
      return absl::Status(attribute.status().code(), message);
    }
    ASSIGN_OR_RETURN(auto array, registry.Attribute(fields, *attribute));
    keep.push_back(array);
    specs.push_back({names[i], array.get()});
  }
  return absl::OkStatus();
}

}  // namespace

grpc::Status ClearFlowServiceImpl::ComputeStreamlines(
    grpc::ServerContext* context, const v1::ComputeStreamlinesRequest* request,
    v1::ComputeStreamlinesResponse* response) {
  return Serve(context, {"ComputeStreamlines", request->session(), request->dataset()}, response,
               [&](Call& call) { return HandleStreamlines(*request, *response, &call); });
}

absl::Status ClearFlowServiceImpl::HandleStreamlines(const v1::ComputeStreamlinesRequest& request,
                                                     v1::ComputeStreamlinesResponse& response,
                                                     Call* call) {
  const auto start = Clock::now();
  ASSIGN_OR_RETURN(StreamlinesInput input, CheckStreamlinesRequest(request));
  const std::vector<math::Vec3>& seeds = input.seeds;
  integrate::CurveParams& params = input.params;
  if (!request.session().empty()) RETURN_IF_ERROR(sessions_.Get(request.session()).status());
  RETURN_IF_ERROR(Stage(call, "load", 0, 0.05));
  ASSIGN_OR_RETURN(
      auto fields,
      status::NameField(registry_.Derived(request.dataset(), request.time_step()), "dataset"));
  ASSIGN_OR_RETURN(auto source, integrate::SteadyVelocitySource::Make(fields->snapshot()));
  RETURN_IF_ERROR(Stage(call, "derive", 0.05, 0.1));
  std::vector<std::shared_ptr<const field::PointArray>> keep;
  std::vector<integrate::AttributeSpec> specs;
  RETURN_IF_ERROR(ResolveAttributes(request.attributes(), registry_, fields, keep, specs));
  params.seed_time = fields->snapshot()->time;
  RETURN_IF_ERROR(Stage(call, "trace", 0.1, 0.85));
  // Straight to PolyData (no CurveSet copy); its cell arrays "termination_backward" and
  // "termination" hold every curve's Termination values.
  ASSIGN_OR_RETURN(mesh::PolyData poly, integrate::TraceStreamlinesToPolyData(
                                            source, seeds, params, specs, ControlOf(call)));
  const uint64_t num_curves = uint64_t(poly.NumLines());
  const uint64_t num_points = uint64_t(poly.NumPoints());
  AddTerminationCounts(poly, response);
  RETURN_IF_ERROR(Stage(call, "encode", 0.85, 0.97));
  if (request.session().empty() || !request.omit_geometry()) response.set_vtp(io::VtpBytes(poly));
  RETURN_IF_ERROR(Stage(call, "store", 0.97, 1));
  ASSIGN_OR_RETURN(std::string object, MaybeStore(request.session(), "streamlines",
                                                  request.dataset(), std::move(poly)));
  response.set_object(object);
  response.set_num_curves(num_curves);
  response.set_num_points(num_points);
  response.set_compute_seconds(SecondsSince(start));
  return absl::OkStatus();
}

grpc::Status ClearFlowServiceImpl::ComputeStreamSurface(
    grpc::ServerContext* context, const v1::ComputeStreamSurfaceRequest* request,
    v1::ComputeStreamSurfaceResponse* response) {
  return Serve(context, {"ComputeStreamSurface", request->session(), request->dataset()},
               response,
               [&](Call& call) { return HandleStreamSurface(*request, *response, &call); });
}

absl::Status ClearFlowServiceImpl::HandleStreamSurface(
    const v1::ComputeStreamSurfaceRequest& request, v1::ComputeStreamSurfaceResponse& response,
    Call* call) {
  const auto start = Clock::now();
  ASSIGN_OR_RETURN(SeedLine line,
                   SeedCurveFromProto(request.seed_curve(), request.has_seed_start() ? &request.seed_start() : nullptr,
                                      request.has_seed_end() ? &request.seed_end() : nullptr, request.seed_points()));
  ASSIGN_OR_RETURN(surface::StreamSurfaceParams params,
                   FrontParams(request.params(), FrontExtentOf(request), line.curve));
  if (!request.session().empty()) RETURN_IF_ERROR(sessions_.Get(request.session()).status());

  RETURN_IF_ERROR(Stage(call, "load", 0, 0.05));
  ASSIGN_OR_RETURN(
      auto fields,
      status::NameField(registry_.Derived(request.dataset(), request.time_step()), "dataset"));
  ASSIGN_OR_RETURN(auto source, integrate::SteadyVelocitySource::Make(fields->snapshot()));
  params.seed_time = fields->snapshot()->time;
  // seed_points 0: as many particles as make the seed spacing the front spacing.
  ASSIGN_OR_RETURN(const int seed_points,
                   FitSeedLineToFronts(request.seed_points(), source, &line, &params));
  RETURN_IF_ERROR(Stage(call, "derive", 0.05, 0.1));
  std::vector<std::shared_ptr<const field::PointArray>> keep;
  std::vector<integrate::AttributeSpec> specs;
  RETURN_IF_ERROR(ResolveAttributes(request.attributes(), registry_, fields, keep, specs));
  RETURN_IF_ERROR(Stage(call, "advance fronts", 0.1, 0.85));
  ASSIGN_OR_RETURN(surface::IntegralSurface result,
                   surface::StreamSurface(source, line.curve, params, specs, ControlOf(call)));
  RETURN_IF_ERROR(Stage(call, "encode", 0.85, 0.97));
  const surface::MeshQuality quality =
      surface::ComputeQuality(result.mesh, params.max_edge_length);
  if (request.session().empty() || !request.omit_geometry())
    response.set_vtp(io::VtpBytes(result.mesh));
  RETURN_IF_ERROR(Stage(call, "store", 0.97, 1));
  response.set_num_vertices(uint64_t(result.mesh.NumPoints()));
  response.set_num_triangles(result.mesh.triangles.size());
  ASSIGN_OR_RETURN(std::string object, MaybeStore(request.session(), "stream_surface",
                                                  request.dataset(), std::move(result.mesh)));
  response.set_object(object);
  response.set_min_angle_degrees(quality.min_angle_deg);
  response.set_angle_p01_degrees(quality.angle_p01_deg);
  response.set_angle_median_degrees(quality.angle_median_deg);
  response.set_max_edge_ratio(quality.max_edge_over_target);
  response.set_area(quality.area);
  response.set_seed_points_used(uint32_t(seed_points));
  response.set_compute_seconds(SecondsSince(start));
  return absl::OkStatus();
}

}  // namespace clearflow::server
