// ReformSurface, ReformFamily, ComputeFamilyStatistics (Paper D): translate, run
// common/reform on session objects, store the results as objects derived from their sources
// ("{source}/reformed", "/tensor_lines", "/stack", "/statistics", see SessionStore).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "common/io/vtp_writer.h"
#include "common/reform/arap_reformation.h"
#include "common/reform/distortion.h"
#include "common/reform/family_reformation.h"
#include "common/reform/family_stack.h"
#include "common/reform/point_statistics.h"
#include "common/reform/reformed_surface.h"
#include "common/reform/tensor_lines.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "server/service/clearflow_service.h"

namespace clearflow::server {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

constexpr uint32_t kMaxIterations = 10'000;
constexpr uint32_t kMaxTensorLines = 10'000;
constexpr size_t kMaxMembers = 1'000;
constexpr size_t kDefaultBoxPlots = 400;

absl::StatusOr<reform::ReformParams> ParamsFromProto(const v1::ReformParams& p,
                                                     const std::string& field) {
  reform::ReformParams params;
  if (p.max_iterations() > kMaxIterations)
    return status::InvalidField(absl::StrCat(field, ".max_iterations"),
                                absl::StrCat("must be in [0, ", kMaxIterations,
                                             "] (0 = 50), got ", p.max_iterations()));
  if (!(std::isfinite(p.tolerance()) && p.tolerance() >= 0 && p.tolerance() < 1))
    return status::InvalidField(absl::StrCat(field, ".tolerance"),
                                absl::StrCat("must be in [0, 1) (0 = 1e-6), got ", p.tolerance()));
  if (p.max_iterations() > 0) params.max_iterations = int(p.max_iterations());
  if (p.tolerance() > 0) params.tolerance = p.tolerance();
  return params;
}

void ToProto(const reform::DistortionFigures& d, v1::Distortion* out) {
  out->set_area_ratio_mean(d.area_ratio_mean);
  out->set_area_ratio_min(d.area_ratio_min);
  out->set_area_ratio_max(d.area_ratio_max);
  out->set_area_symmetric_mean(d.area_symmetric_mean);
  out->set_area_symmetric_max(d.area_symmetric_max);
  out->set_conformal_mean(d.conformal_mean);
  out->set_conformal_max(d.conformal_max);
  out->set_flips(uint64_t(d.flips));
}

// A surface's time: its `time` array's first finite value (every vertex of a time-surface
// member has the member's time); NaN when it has none.
double SurfaceTime(const mesh::PolyData& surface) {
  if (const mesh::DataArray* t = surface.FindPointArray("time"))
    for (float v : t->values)
      if (std::isfinite(v)) return double(v);
  return NAN;
}

// One surface's reformation; errors carry `field` (the request field that named it).
absl::StatusOr<reform::SurfaceReformation> ReformObject(const mesh::PolyData& surface,
                                                        const reform::ReformParams& params,
                                                        const std::string& field) {
  auto r = reform::ReformWithFigures(surface, params);
  if (r.ok()) return r;
  const std::string message(r.status().message());
  if (r.status().code() == absl::StatusCode::kInvalidArgument)
    return status::InvalidField(field, message, absl::StrCat(field, ": ", message));
  return absl::Status(r.status().code(), absl::StrCat(field, ": ", message));
}

// common/reform names a family's members "members[k]"; the request calls them objects[k].
absl::Status AsObjectsField(const absl::Status& s) {
  const std::vector<status::FieldViolation> violations = status::FieldViolationsOf(s);
  if (violations.empty() || !absl::StartsWith(violations[0].field, "members[")) return s;
  return status::InvalidField(absl::StrCat("objects", violations[0].field.substr(7)),
                              violations[0].description);
}

// The per-point metric tensor of a reformed surface from its arrays (metric_tensor.h).
std::vector<Eigen::Matrix2d> MetricOf(const mesh::PolyData& flat) {
  std::vector<Eigen::Matrix2d> metric(flat.points.size(),
                                      Eigen::Matrix2d::Constant(std::nan("")));
  const mesh::DataArray* l = flat.FindPointArray("metric_eigenvalues");
  const mesh::DataArray* e0 = flat.FindPointArray("metric_e0");
  const mesh::DataArray* e1 = flat.FindPointArray("metric_e1");
  if (!l || !e0 || !e1) return metric;
  for (size_t p = 0; p < metric.size(); ++p) {
    const Eigen::Vector2d a(e0->values[3 * p], e0->values[3 * p + 1]);
    const Eigen::Vector2d b(e1->values[3 * p], e1->values[3 * p + 1]);
    metric[p] = double(l->values[2 * p]) * a * a.transpose() +
                double(l->values[2 * p + 1]) * b * b.transpose();
  }
  return metric;
}

// The members a family request names: its objects in order, or, when it names one family,
// that family's members in the order they were made. Field errors name objects[k].
absl::StatusOr<std::vector<std::shared_ptr<const SessionObject>>> ResolveMembers(
    SessionStore& sessions, const google::protobuf::RepeatedPtrField<std::string>& names) {
  if (names.empty())
    return status::InvalidField("objects", "must name the members (or one family)");
  if (size_t(names.size()) > kMaxMembers)
    return status::InvalidField("objects", absl::StrCat("names ", names.size(),
                                                        " members, at most ", kMaxMembers));
  std::vector<std::shared_ptr<const SessionObject>> members;
  if (names.size() == 1 && absl::StrContains(names[0], "/families/")) {
    const std::string session(SessionOfName(names[0]));
    ASSIGN_OR_RETURN(auto all, sessions.ListObjects(session));
    // The members themselves, not what was derived from them ({member}/reformed, ...).
    for (auto& o : all)
      if (o->family == names[0] && o->name == absl::StrCat(session, "/objects/", o->ordinal))
        members.push_back(o);
    if (members.empty())
      return status::InvalidField("objects[0]", absl::StrCat("family '", names[0],
                                                             "' has no members in its session"));
    return members;
  }
  for (int k = 0; k < names.size(); ++k) {
    auto o = sessions.GetObject(names[k]);
    const std::string field = absl::StrCat("objects[", k, "]");
    if (!o.ok()) {
      const std::string message = absl::StrCat(field, ": ", o.status().message());
      if (o.status().code() == absl::StatusCode::kInvalidArgument)
        return status::InvalidField(field, std::string(o.status().message()), message);
      return absl::Status(o.status().code(), message);
    }
    if (k > 0 && SessionOfName(names[k]) != SessionOfName(names[0]))
      return status::InvalidField(field, "must be in the same session as objects[0]");
    members.push_back(*o);
  }
  return members;
}

struct StatisticsResult {
  mesh::PolyData glyphs;
  double mean_variance = 0, mean_iqr = 0;
};

// Per-point statistics of `statistic` over the members, as box plots over member `reference`.
absl::StatusOr<StatisticsResult> FamilyStatistics(
    const std::vector<std::shared_ptr<const SessionObject>>& members, const std::string& statistic,
    uint32_t reference, uint32_t stride) {
  if (reference >= members.size())
    return status::InvalidField("reference", absl::StrCat("must be below the ", members.size(),
                                                          " members, got ", reference));
  std::vector<mesh::PolyData> surfaces;
  surfaces.reserve(members.size());
  for (const auto& m : members) surfaces.push_back(m->geometry);
  auto stats = reform::ComputePointStatistics(surfaces, statistic);
  if (!stats.ok()) {
    const std::string message(stats.status().message());
    if (absl::Status renamed = AsObjectsField(stats.status()); renamed != stats.status())
      return renamed;  // members of different point counts
    // A member without the array is the request's mistake (a name the family lacks).
    if (stats.status().code() == absl::StatusCode::kInvalidArgument ||
        stats.status().code() == absl::StatusCode::kNotFound)
      return status::InvalidField("statistic", message, absl::StrCat("statistic: ", message));
    return stats.status();
  }
  const mesh::PolyData& ref = surfaces[reference];
  const uint32_t every =
      stride > 0 ? stride
                 : uint32_t(std::max<size_t>(1, ref.points.size() / kDefaultBoxPlots));
  StatisticsResult out;
  ASSIGN_OR_RETURN(out.glyphs, reform::StatisticsGlyphSet(ref, *stats, int(every)));
  size_t counted = 0;
  for (size_t p = 0; p < stats->variance.size(); ++p)
    if (std::isfinite(stats->variance[p]) && std::isfinite(stats->iqr[p])) {
      out.mean_variance += stats->variance[p];
      out.mean_iqr += stats->iqr[p];
      ++counted;
    }
  if (counted > 0) {
    out.mean_variance /= double(counted);
    out.mean_iqr /= double(counted);
  }
  return out;
}

}  // namespace

grpc::Status ClearFlowServiceImpl::ReformSurface(grpc::ServerContext* context,
                                                 const v1::ReformSurfaceRequest* request,
                                                 v1::ReformSurfaceResponse* response) {
  return Serve(context, {"ReformSurface", SessionOfName(request->object()), ""}, response,
               [&](Call&) -> absl::Status {
                 const auto start = Clock::now();
                 ASSIGN_OR_RETURN(reform::ReformParams params,
                                  ParamsFromProto(request->params(), "params"));
                 if (request->tensor_lines() > kMaxTensorLines)
                   return status::InvalidField(
                       "tensor_lines", absl::StrCat("must be in [0, ", kMaxTensorLines,
                                                    "], got ", request->tensor_lines()));
                 ASSIGN_OR_RETURN(auto source,
                                  status::NameField(sessions_.GetObject(request->object()),
                                                    "object"));
                 ASSIGN_OR_RETURN(reform::SurfaceReformation r,
                                  ReformObject(source->geometry, params, "object"));
                 response->set_iterations(uint32_t(r.reformation.iterations));
                 response->set_converged(r.reformation.converged);
                 response->set_energy(r.reformation.energy);
                 ToProto(r.distortion, response->mutable_distortion());
                 response->set_conformal_seconds(r.reformation.seconds_conformal);
                 response->set_factorization_seconds(r.reformation.seconds_factorization);
                 response->set_iteration_seconds(r.reformation.seconds_iterations);
                 response->set_boundary_loops(uint64_t(r.reformation.topology.boundary_loops));
                 std::optional<mesh::PolyData> lines;
                 if (request->tensor_lines() > 0) {
                   auto traced = reform::MetricTensorLines(r.flat, MetricOf(r.flat),
                                                           int(request->tensor_lines()));
                   if (!traced.ok()) return status::NameField(traced.status(), "tensor_lines");
                   lines = std::move(*traced);
                 }
                 if (!request->omit_geometry()) response->set_vtp(io::VtpBytes(r.flat));
                 ASSIGN_OR_RETURN(std::string name,
                                  sessions_.AddDerivedObject(source->name, "reformed",
                                                             "reformed_surface", source->dataset,
                                                             std::move(r.flat)));
                 if (lines) {
                   if (!request->omit_geometry())
                     response->set_tensor_lines_vtp(io::VtpBytes(*lines));
                   ASSIGN_OR_RETURN(std::string lines_name,
                                    sessions_.AddDerivedObject(source->name, "tensor_lines",
                                                               "tensor_lines", source->dataset,
                                                               std::move(*lines)));
                   response->set_tensor_lines(lines_name);
                 }
                 response->set_object(name);
                 response->set_compute_seconds(SecondsSince(start));
                 return absl::OkStatus();
               });
}

grpc::Status ClearFlowServiceImpl::ReformFamily(grpc::ServerContext* context,
                                                const v1::ReformFamilyRequest* request,
                                                v1::ReformFamilyResponse* response) {
  const std::string_view session =
      request->objects().empty() ? std::string_view() : SessionOfName(request->objects(0));
  return Serve(context, {"ReformFamily", session, ""}, response, [&](Call&) -> absl::Status {
    const auto start = Clock::now();
    ASSIGN_OR_RETURN(reform::ReformParams params, ParamsFromProto(request->params(), "params"));
    reform::StackParams stack_params;
    if (request->has_spacing_distance()) {
      if (!(std::isfinite(request->spacing_distance()) && request->spacing_distance() >= 0))
        return status::InvalidField("spacing_distance",
                                    absl::StrCat("must be finite and >= 0, got ",
                                                 request->spacing_distance()));
      stack_params.spacing = request->spacing_distance();
    }
    if (request->has_spacing_per_time()) {
      if (!(std::isfinite(request->spacing_per_time()) && request->spacing_per_time() >= 0))
        return status::InvalidField("spacing_per_time",
                                    absl::StrCat("must be finite and >= 0, got ",
                                                 request->spacing_per_time()));
      stack_params.spacing_per_time = request->spacing_per_time();
    }
    ASSIGN_OR_RETURN(auto members, ResolveMembers(sessions_, request->objects()));
    if (!request->statistic().empty() && request->reference() >= members.size())
      return status::InvalidField("reference", absl::StrCat("must be below the ", members.size(),
                                                            " members, got ",
                                                            request->reference()));
    std::vector<const mesh::PolyData*> surfaces;
    std::vector<double> times;
    for (const auto& m : members) {
      surfaces.push_back(&m->geometry);
      times.push_back(SurfaceTime(m->geometry));
    }
    auto family = reform::ReformFamilyMembers(surfaces, times, params, stack_params);
    if (!family.ok()) return AsObjectsField(family.status());
    for (size_t k = 0; k < members.size(); ++k) {
      reform::SurfaceReformation& r = family->members[k];
      v1::ReformedMember* m = response->add_members();
      m->set_source(members[k]->name);
      m->set_time(times[k]);
      m->set_iterations(uint32_t(r.reformation.iterations));
      ToProto(r.distortion, m->mutable_distortion());
      m->set_alignment_rms(family->stacked.alignment_rms[k]);
      m->set_height(family->stacked.heights[k]);
      if (!request->omit_geometry()) m->set_vtp(io::VtpBytes(r.flat));
      ASSIGN_OR_RETURN(std::string name,
                       sessions_.AddDerivedObject(members[k]->name, "reformed",
                                                  "reformed_surface", members[k]->dataset,
                                                  std::move(r.flat), members[k]->family));
      m->set_object(name);
    }
    if (!request->omit_geometry()) response->set_stack_vtp(io::VtpBytes(family->stack));
    ASSIGN_OR_RETURN(std::string stack_name,
                     sessions_.AddDerivedObject(members[0]->name, "stack", "stack",
                                                members[0]->dataset, std::move(family->stack),
                                                members[0]->family));
    response->set_stack(stack_name);
    response->set_family(members[0]->family);
    if (!request->statistic().empty()) {
      ASSIGN_OR_RETURN(StatisticsResult stats,
                       FamilyStatistics(members, request->statistic(), request->reference(),
                                        request->glyph_stride()));
      if (!request->omit_geometry()) response->set_statistics_vtp(io::VtpBytes(stats.glyphs));
      const auto& ref = members[request->reference()];
      ASSIGN_OR_RETURN(std::string name,
                       sessions_.AddDerivedObject(ref->name, "statistics", "statistics",
                                                  ref->dataset, std::move(stats.glyphs),
                                                  ref->family));
      response->set_statistics(name);
    }
    response->set_compute_seconds(SecondsSince(start));
    return absl::OkStatus();
  });
}

grpc::Status ClearFlowServiceImpl::ComputeFamilyStatistics(
    grpc::ServerContext* context, const v1::ComputeFamilyStatisticsRequest* request,
    v1::ComputeFamilyStatisticsResponse* response) {
  const std::string_view session =
      request->objects().empty() ? std::string_view() : SessionOfName(request->objects(0));
  return Serve(context, {"ComputeFamilyStatistics", session, ""}, response,
               [&](Call&) -> absl::Status {
                 const auto start = Clock::now();
                 if (request->statistic().empty())
                   return status::InvalidField("statistic", "must name a point array");
                 ASSIGN_OR_RETURN(auto members, ResolveMembers(sessions_, request->objects()));
                              ASSIGN_OR_RETURN(StatisticsResult stats,
                                  FamilyStatistics(members, request->statistic(),
                                                   request->reference(), request->glyph_stride()));
                 response->set_glyphs(stats.glyphs.verts.size());
                 response->set_mean_variance(stats.mean_variance);
                 response->set_mean_iqr(stats.mean_iqr);
                 if (!request->omit_geometry()) response->set_vtp(io::VtpBytes(stats.glyphs));
                 const auto& ref = members[request->reference()];
                 ASSIGN_OR_RETURN(std::string name,
                                  sessions_.AddDerivedObject(ref->name, "statistics",
                                                             "statistics", ref->dataset,
                                                             std::move(stats.glyphs),
                                                             ref->family));
                 response->set_object(name);
                 response->set_compute_seconds(SecondsSince(start));
                 return absl::OkStatus();
               });
}

}  // namespace clearflow::server
