// SeedSurfaces (Paper E): translate the request, run common/seeding on the step's field, and
// store the surfaces (one family), their seeding curves ("{surface}/seed_curve") and the plane.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/io/vtp_writer.h"
#include "common/seeding/curve_surface.h"
#include "common/seeding/seed_surfaces.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "server/service/clearflow_service.h"
#include "server/service/proto_convert.h"

namespace clearflow::server {
namespace {

using Clock = std::chrono::steady_clock;

absl::StatusOr<seeding::SeedSurfacesParams> ParamsFromProto(const v1::SeedSurfacesRequest& r) {
  seeding::SeedSurfacesParams p;
  if (!r.has_point()) return status::InvalidField("point", "is required: the point of interest");
  ASSIGN_OR_RETURN(p.point, FromProto(r.point(), "point"));
  if (r.count() == 0 || r.count() > uint32_t(seeding::kMaxSeedSurfaces))
    return status::InvalidField("count",
                                absl::StrCat("must be in [1, ", seeding::kMaxSeedSurfaces, "], got ", r.count()));
  p.count = int(r.count());
  p.width = r.width();
  p.length = r.length();
  switch (r.method()) {
    case v1::SEEDING_METHOD_UNSPECIFIED:
    case v1::SEEDING_METHOD_SIMILARITY: p.method = seeding::SeedingMethod::kSimilarity; break;
    case v1::SEEDING_METHOD_EDMUNDS2011: p.method = seeding::SeedingMethod::kEdmunds2011; break;
    case v1::SEEDING_METHOD_EDMUNDS2012: p.method = seeding::SeedingMethod::kEdmunds2012; break;
    default:
      return status::InvalidField("method", absl::StrCat(int(r.method()), " is not one of SIMILARITY (1), "
                                                         "EDMUNDS2011 (2), EDMUNDS2012 (3)"));
  }
  if (r.grid() > uint32_t(seeding::kMaxLatticeSize) || (r.grid() != 0 && r.grid() < uint32_t(seeding::kMinLatticeSize)))
    return status::InvalidField("grid", absl::StrCat("must be in [", seeding::kMinLatticeSize, ", ",
                                                     seeding::kMaxLatticeSize, "] (0 = automatic), got ", r.grid()));
  p.grid = int(r.grid());
  p.plane_scale = r.plane_scale();
  p.streamline_step = r.streamline_step();
  if (r.matrix_points() > 100000)
    return status::InvalidField("matrix_points", absl::StrCat("must be in [2, 100000] (0 = 64), got ", r.matrix_points()));
  p.matrix_points = int(r.matrix_points());
  if (r.dimensions() > 32)
    return status::InvalidField("dimensions", absl::StrCat("must be in [1, 32] (0 = 5), got ", r.dimensions()));
  p.dimensions = int(r.dimensions());
  p.tensor_step = r.tensor_step();
  p.surface_step = r.surface_step();
  p.figures = !r.skip_figures();
  if (r.figure_views() > 1000)
    return status::InvalidField("figure_views", absl::StrCat("must be in [1, 1000] (0 = 26), got ", r.figure_views()));
  if (r.figure_views() != 0) p.figure.views = int(r.figure_views());
  return p;
}

// A polyline as PolyData with point array "s" (arc length from its first point).
mesh::PolyData CurvePolyData(const std::vector<Eigen::Vector3d>& curve) {
  mesh::PolyData out;
  std::vector<int64_t> ids;
  std::vector<float> s;
  double length = 0;
  for (size_t i = 0; i < curve.size(); ++i) {
    if (i > 0) length += (curve[i] - curve[i - 1]).norm();
    out.points.push_back(curve[i].cast<float>());
    ids.push_back(int64_t(i));
    s.push_back(float(length));
  }
  out.AddLine(ids);
  out.point_data.push_back({"s", 1, std::move(s)});
  return out;
}

// The minimum eigenvectors of the plane as short line segments (Fig. 4.12b's arrows) at every
// stride-th node, about 16 a side, centred on the node, where the tensor is defined.
mesh::PolyData EigenvectorLines(const seeding::SeedingPlane& plane, const mesh::PolyData& mesh) {
  mesh::PolyData out;
  const mesh::DataArray* e = mesh.FindPointArray("e_min");
  const mesh::DataArray* valid = mesh.FindPointArray("valid");
  if (!e || e->components != 3 || mesh.NumPoints() != plane.NumNodes()) return out;
  const int stride = std::max(1, plane.size / 16);
  const float half = float(0.4 * stride * plane.Spacing());
  for (int j = stride / 2; j < plane.size; j += stride)
    for (int i = stride / 2; i < plane.size; i += stride) {
      const size_t k = size_t(plane.Index(i, j));
      if (valid && valid->values[k] == 0) continue;
      const math::Vec3f d(e->values[3 * k], e->values[3 * k + 1], e->values[3 * k + 2]);
      if (!d.allFinite()) continue;
      const int64_t first = out.NumPoints();
      out.points.push_back(mesh.points[k] - half * d);
      out.points.push_back(mesh.points[k] + half * d);
      out.AddLine(std::vector<int64_t>{first, first + 1});
    }
  return out;
}

}  // namespace

grpc::Status ClearFlowServiceImpl::SeedSurfaces(grpc::ServerContext* context, const v1::SeedSurfacesRequest* request,
                                                v1::SeedSurfacesResponse* response) {
  return Serve(context, {"SeedSurfaces", request->session(), request->dataset()}, response,
               [&](Call& call) { return HandleSeedSurfaces(*request, *response, &call); });
}

absl::StatusOr<seeding::SeedSurfacesResult> ClearFlowServiceImpl::RunSeeding(const v1::SeedSurfacesRequest& request,
                                                                            Call* call,
                                                                            seeding::SeedingCache* cache,
                                                                            seeding::SeedSurfacesParams* params) {
  ASSIGN_OR_RETURN(*params, ParamsFromProto(request));
  if (!request.session().empty()) RETURN_IF_ERROR(sessions_.Get(request.session()).status());
  RETURN_IF_ERROR(Stage(call, "load", 0, 0.02));
  ASSIGN_OR_RETURN(auto fields, status::NameField(registry_.Derived(request.dataset(), request.time_step()), "dataset"));
  ASSIGN_OR_RETURN(auto source, integrate::SteadyVelocitySource::Make(fields->snapshot()));
  params->seed_time = fields->snapshot()->time;
  if (cache) {
    const std::string key = absl::StrCat(request.dataset(), "@", request.time_step());
    if (cache->data_key != key) {
      cache->Clear();
      cache->data_key = key;
    }
  }
  auto on_stage = [call](std::string_view name, double lo, double hi) {
    return Stage(call, name, 0.02 + 0.96 * lo, 0.02 + 0.96 * hi);
  };
  return seeding::SeedSurfaces(source, *params, cache, ControlOf(call), on_stage);
}

absl::StatusOr<std::string> ClearFlowServiceImpl::LiveSeeding(const v1::LiveObject& object, const std::string& session,
                                                              Call* call, const std::string& live_id) {
  v1::SeedSurfacesRequest request = object.seed_surfaces();
  request.set_session("");
  request.set_skip_figures(true);
  std::shared_ptr<seeding::SeedingCache> cache = live_seeding_.Get(live_id);
  seeding::SeedSurfacesParams params;
  ASSIGN_OR_RETURN(seeding::SeedSurfacesResult result, RunSeeding(request, call, cache.get(), &params));
  RETURN_IF_ERROR(Stage(call, "store", 0.98, 1));
  std::vector<mesh::PolyData> parts;
  if (object.seeding_plane()) {
    parts.push_back(std::move(result.plane_mesh));
    parts.back().PointArray("surface", 1);  // 0: the plane
  } else {
    for (size_t k = 0; k < result.surfaces.size(); ++k) {
      parts.push_back(std::move(result.surfaces[k]));
      std::vector<float>& index = parts.back().PointArray("surface", 1).values;
      std::fill(index.begin(), index.end(), float(k));
    }
  }
  for (size_t k = 0; k < result.seed_curves.size(); ++k) {
    parts.push_back(CurvePolyData(result.seed_curves[k]));
    std::vector<float>& index = parts.back().PointArray("surface", 1).values;
    std::fill(index.begin(), index.end(), float(k));
  }
  return sessions_.AddObject(session, "stream_surface", request.dataset(), seeding::ConcatenateMeshes(parts));
}

absl::Status ClearFlowServiceImpl::HandleSeedSurfaces(const v1::SeedSurfacesRequest& request,
                                                      v1::SeedSurfacesResponse& response, Call* call,
                                                      seeding::SeedingCache* cache) {
  const auto start = Clock::now();
  seeding::SeedSurfacesParams params;
  ASSIGN_OR_RETURN(seeding::SeedSurfacesResult result, RunSeeding(request, call, cache, &params));

  RETURN_IF_ERROR(Stage(call, "store", 0.98, 1));
  const bool bytes = request.session().empty() || !request.omit_geometry();
  std::string family;
  if (!request.session().empty()) {
    ASSIGN_OR_RETURN(family, sessions_.NewFamily(request.session()));
  }
  for (size_t k = 0; k < result.surfaces.size(); ++k) {
    v1::SeededSurface* out = response.add_surfaces();
    mesh::PolyData& surface = result.surfaces[k];
    out->set_triangles(surface.triangles.size());
    out->set_vertices(uint64_t(surface.NumPoints()));
    out->set_area(result.surface_areas[k]);
    mesh::PolyData curve = CurvePolyData(result.seed_curves[k]);
    out->set_seed_curve_length(curve.point_data[0].values.back());
    if (bytes) {
      out->set_vtp(io::VtpBytes(surface));
      out->set_seed_curve_vtp(io::VtpBytes(curve));
    }
    if (request.session().empty()) continue;
    ASSIGN_OR_RETURN(std::string name, sessions_.AddObject(request.session(), "stream_surface", request.dataset(),
                                                           std::move(surface), family));
    ASSIGN_OR_RETURN(std::string curve_name, sessions_.AddDerivedObject(name, "seed_curve", "seed_curve",
                                                                        request.dataset(), std::move(curve)));
    out->set_object(name);
    out->set_seed_curve(curve_name);
  }
  if (bytes) response.set_plane_vtp(io::VtpBytes(result.plane_mesh));
  if (!request.session().empty()) {
    mesh::PolyData arrows = EigenvectorLines(result.plane, result.plane_mesh);
    ASSIGN_OR_RETURN(std::string plane, sessions_.AddObject(request.session(), "seeding_plane", request.dataset(),
                                                            std::move(result.plane_mesh), family));
    response.set_plane(plane);
    if (arrows.NumLines() > 0) {
      ASSIGN_OR_RETURN(std::string name, sessions_.AddDerivedObject(plane, "e_min", "seeding_plane",
                                                                    request.dataset(), std::move(arrows)));
      response.set_plane_arrows(name);
    }
  }
  response.set_method(std::string(seeding::SeedingMethodName(params.method)));
  response.set_streamlines(uint64_t(result.streamline_count));
  response.set_grid(uint32_t(result.plane.size));
  response.set_dimensions(uint32_t(result.dimensions));
  response.mutable_normal()->set_x(result.plane.normal.x());
  response.mutable_normal()->set_y(result.plane.normal.y());
  response.mutable_normal()->set_z(result.plane.normal.z());
  response.set_plane_side(2 * result.plane.half_side);
  v1::SeedingStageSeconds* s = response.mutable_stages();
  s->set_streamlines(result.seconds.streamlines);
  s->set_hausdorff(result.seconds.hausdorff);
  s->set_mds(result.seconds.mds);
  s->set_tensor(result.seconds.tensor);
  s->set_curves(result.seconds.curves);
  s->set_surfaces(result.seconds.surfaces);
  s->set_figures(result.seconds.figures);
  if (params.figures) {
    v1::SeedingFigures* f = response.mutable_figures();
    f->set_depth_complexity_mean(result.figures.depth_complexity_mean);
    f->set_visible_area_fraction(result.figures.visible_area_fraction);
    f->set_occluded_fraction(result.figures.occluded_fraction);
    f->set_self_intersections(uint64_t(result.figures.self_intersections));
    f->set_mutual_intersections(uint64_t(result.figures.mutual_intersections));
    f->set_redundancy(result.figures.redundancy);
    f->set_redundancy_relative(result.figures.redundancy_relative);
    f->set_views(uint32_t(result.figures.views));
  }
  response.set_reused_similarity(result.reused_similarity);
  response.set_compute_seconds(std::chrono::duration<double>(Clock::now() - start).count());
  return absl::OkStatus();
}

std::shared_ptr<seeding::SeedingCache> LiveSeedingCaches::Get(const std::string& live_id) {
  std::lock_guard<std::mutex> lock(mu_);
  for (auto it = entries_.begin(); it != entries_.end(); ++it)
    if (it->first == live_id) {
      entries_.splice(entries_.begin(), entries_, it);  // most recently used first
      return entries_.front().second;
    }
  entries_.emplace_front(live_id, std::make_shared<seeding::SeedingCache>());
  if (entries_.size() > kCapacity) entries_.pop_back();
  return entries_.front().second;
}

}  // namespace clearflow::server
