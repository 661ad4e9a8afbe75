// ComputeVisibility: session objects + camera or view count -> common/visibility's figures (and
// optionally the depth-complexity picture of the first view). The camera is built exactly as
// Render builds it for the same items (BuildCamera over the bounds Render fits), so a view's
// pixels are Render's pixels.
#include <chrono>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "common/view/view_sphere.h"
#include "common/visibility/view_figures.h"
#include "server/render/depth_complexity_image.h"
#include "server/render/image.h"
#include "server/service/clearflow_service.h"
#include "server/service/guarded.h"
#include "server/service/scene_builder.h"

namespace clearflow::server {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A view set of more directions than this says little more and costs linearly.
constexpr uint32_t kMaxViews = 1024;
// Rays of one request (views x width x height): ~2^30, a few minutes on two cores.
constexpr uint64_t kMaxPixelsPerRequest = uint64_t{1} << 30;

// VisibilityCamera -> Render's Camera (the same fields; the pivot as a list).
absl::StatusOr<v1::Camera> ToRenderCamera(const v1::VisibilityCamera& c) {
  v1::Camera camera;
  camera.set_azimuth_deg(c.azimuth_deg());
  camera.set_elevation_deg(c.elevation_deg());
  camera.set_zoom(c.zoom());
  camera.set_orthographic(c.orthographic());
  if (c.pivot_size() == 3) {
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(c.pivot(k)))
        return status::InvalidField(absl::StrCat("camera.pivot[", k, "]"), "is not finite");
    camera.mutable_pivot()->set_x(c.pivot(0));
    camera.mutable_pivot()->set_y(c.pivot(1));
    camera.mutable_pivot()->set_z(c.pivot(2));
  } else if (c.pivot_size() != 0) {
    return status::InvalidField(
        "camera.pivot",
        absl::StrCat("must have 3 entries (x, y, z) or none, got ", c.pivot_size()));
  }
  return camera;
}

void ToProto(const visibility::ViewFigures& f, const std::vector<std::string>& names,
             v1::VisibilityFigures& out) {
  out.set_azimuth_deg(f.azimuth_deg);
  out.set_elevation_deg(f.elevation_deg);
  out.set_coverage(f.coverage);
  out.set_depth_complexity_mean(f.depth_complexity_mean);
  out.set_depth_complexity_max(f.depth_complexity_max);
  for (double h : f.depth_complexity_histogram) out.add_depth_complexity_histogram(h);
  for (size_t i = 0; i < f.items.size(); ++i) {
    const visibility::ItemFigures& item = f.items[i];
    v1::VisibilityItem* o = out.add_items();
    o->set_object(names[i]);
    o->set_visible_area_fraction(item.visible_area_fraction);
    o->set_occluded_fraction(item.occluded_fraction);
    for (double v : item.occluded_by) o->add_occluded_by(v);
    o->set_area(item.area);
    o->set_visible_area(item.visible_area);
    o->set_covered_pixels(item.covered_pixels);
    o->set_first_hit_pixels(item.first_hit_pixels);
  }
}

}  // namespace

grpc::Status ClearFlowServiceImpl::ComputeVisibility(grpc::ServerContext* context,
                                                     const v1::ComputeVisibilityRequest* request,
                                                     v1::ComputeVisibilityResponse* response) {
  return Serve(context, {"ComputeVisibility", request->session(), ""}, response,
               [&](Call& call) { return HandleVisibility(*request, *response, &call); });
}

absl::Status ClearFlowServiceImpl::HandleVisibility(const v1::ComputeVisibilityRequest& request,
                                                    v1::ComputeVisibilityResponse& response, Call* call) {
  const auto start = Clock::now();
  ASSIGN_OR_RETURN(const auto size, ImageSize(request.width(), request.height()));
  const auto [width, height] = size;
  if (request.items_size() == 0)
    return status::InvalidField("items", "must name at least one object");
  const uint32_t views = request.has_views() ? request.views() : 1;
  if (request.has_views() && (views < 1 || views > kMaxViews))
    return status::InvalidField(
        "views", absl::StrCat("must be in [1, ", kMaxViews, "], got ", request.views()));
  const uint64_t pixels = uint64_t(views) * uint64_t(width) * uint64_t(height);
  if (pixels > kMaxPixelsPerRequest)
    return status::InvalidField(
        request.has_views() ? "views" : "width",
        absl::StrCat("x width x height = ", pixels, " pixels, above the limit of ",
                     kMaxPixelsPerRequest, " per request"),
        absl::StrCat("views x width x height = ", views, " x ", width, " x ", height, " = ", pixels,
                     " pixels, above the limit of ", kMaxPixelsPerRequest, " per request"));
  const v1::VisibilityCurves curves = request.curves();
  if (curves != v1::VISIBILITY_CURVES_UNSPECIFIED && curves != v1::VISIBILITY_CURVES_TUBES &&
      curves != v1::VISIBILITY_CURVES_SKIP)
    return status::InvalidField(
        "curves", absl::StrCat(int(curves), " is not one of TUBES (1), SKIP (2)"),
        absl::StrCat("curves ", int(curves), " is not one of TUBES (1), SKIP (2)"));
  if (!(std::isfinite(request.line_width()) && request.line_width() >= 0))
    return status::InvalidField(
        "line_width",
        absl::StrCat("must be finite and >= 0 (0 = automatic), got ", request.line_width()));
  ASSIGN_OR_RETURN(v1::Camera camera_request, ToRenderCamera(request.camera()));

  // The objects, as BuildScene looks them up (same messages).
  std::vector<std::shared_ptr<const SessionObject>> objects;
  std::vector<visibility::SceneItem> items;
  std::vector<std::string> names;
  for (int i = 0; i < request.items_size(); ++i) {
    const std::string& name = request.items(i);
    auto object = sessions_.GetObject(name);
    const std::string field = absl::StrCat("items[", i, "]");
    if (!object.ok()) {
      const std::string message = absl::StrCat(field, ": ", object.status().message());
      if (object.status().code() == absl::StatusCode::kInvalidArgument)
        return status::InvalidField(field, std::string(object.status().message()), message);
      return absl::Status(object.status().code(), message);
    }
    if (!request.session().empty() && name.rfind(request.session() + "/", 0) != 0)
      return status::InvalidField(
          field, absl::StrCat("'", name, "' is not in session ", request.session()),
          absl::StrCat(field, " '", name, "' is not in session ", request.session()));
    objects.push_back(*object);
    items.push_back({name, &(*object)->geometry});
    names.push_back(name);
  }

  RETURN_IF_ERROR(Stage(call, "scene", 0, 0.1));
  visibility::SceneOptions options;
  options.curves = curves == v1::VISIBILITY_CURVES_SKIP ? visibility::CurveMode::kSkip
                                                        : visibility::CurveMode::kTubes;
  options.tube_width = float(request.line_width());
  const auto build_start = Clock::now();
  ASSIGN_OR_RETURN(const visibility::RayScene scene, visibility::RayScene::Build(items, options));
  const double build_seconds = SecondsSince(build_start);

  std::vector<std::pair<float, float>> angles;
  if (request.has_views()) {
    for (const view::ViewAngles& a : view::FibonacciViews(int(views)))
      angles.emplace_back(a.azimuth_deg, a.elevation_deg);
  } else {
    angles.emplace_back(float(camera_request.azimuth_deg()), float(camera_request.elevation_deg()));
  }
  RETURN_IF_ERROR(Stage(call, "trace", 0.1, request.depth_complexity_image() ? 0.9 : 1.0));
  const auto trace_start = Clock::now();
  std::vector<visibility::ViewFigures> figures;
  std::vector<uint16_t> depth;
  for (size_t v = 0; v < angles.size(); ++v) {
    camera_request.set_azimuth_deg(angles[v].first);
    camera_request.set_elevation_deg(angles[v].second);
    ASSIGN_OR_RETURN(const view::Camera camera,
                     BuildCamera(camera_request, {scene.fit_lo(), scene.fit_hi()}, width, height));
    ASSIGN_OR_RETURN(visibility::ViewFigures f,
                     visibility::ComputeViewFigures(scene, camera, width, height,
                                                    v == 0 && request.depth_complexity_image() ? &depth : nullptr,
                                                    ControlOf(call)));
    figures.push_back(std::move(f));
    if (call) call->Report(double(v + 1) / double(angles.size()));
  }
  const double trace_seconds = SecondsSince(trace_start);

  for (const visibility::ViewFigures& f : figures) ToProto(f, names, *response.add_views());
  ToProto(visibility::MeanFigures(figures), names, *response.mutable_mean());
  response.set_width(uint32_t(width));
  response.set_height(uint32_t(height));
  response.set_rays(2 * pixels);
  response.set_triangles(scene.num_triangles());
  response.set_tube_width(scene.tube_width());
  response.set_build_seconds(build_seconds);
  response.set_trace_seconds(trace_seconds);
  if (request.depth_complexity_image()) {
    RETURN_IF_ERROR(Stage(call, "encode", 0.9, 1.0));
    ASSIGN_OR_RETURN(std::vector<std::uint8_t> png,
                     render::EncodePng(render::DepthComplexityImage(depth, width, height)));
    response.set_depth_complexity_png(std::string(png.begin(), png.end()));
  }
  response.set_seconds(SecondsSince(start));
  return absl::OkStatus();
}

}  // namespace clearflow::server
