// visibility: occlusion figures of session objects (ComputeVisibility), and the picture of the
// depth complexity that `render --depth-complexity` writes.
#include <cstdio>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "client/cpp/cli/cli_context.h"

namespace clearflow::cli {
namespace {

struct VisibilityOptions {
  std::string session;
  std::vector<std::string> items;
  uint32_t views = 0;
  double azimuth = 30, elevation = 25, zoom = 1;  // as render
  bool orthographic = false;
  uint32_t width = 1024, height = 768;
  std::string curves = "tubes";
};

// One view's (or the mean's) figures; the mean has no direction (null).
json FiguresJson(const v1::VisibilityFigures& f, bool is_mean) {
  json items = json::array();
  for (int i = 0; i < f.items_size(); ++i) {
    const v1::VisibilityItem& item = f.items(i);
    json occluded_by = json::object();
    for (int j = 0; j < item.occluded_by_size() && j < f.items_size(); ++j)
      if (j != i) occluded_by[f.items(j).object()] = item.occluded_by(j);
    items.push_back({{"object", item.object()},
                     {"visible_area_fraction", item.visible_area_fraction()},
                     {"occluded_fraction", item.occluded_fraction()},
                     {"occluded_by", occluded_by},
                     {"area", item.area()},
                     {"covered_pixels", item.covered_pixels()}});
  }
  json histogram = json::array();
  for (double h : f.depth_complexity_histogram()) histogram.push_back(h);
  json out;
  out["azimuth"] = is_mean ? json(nullptr) : json(f.azimuth_deg());
  out["elevation"] = is_mean ? json(nullptr) : json(f.elevation_deg());
  out["coverage"] = f.coverage();
  out["depth_complexity_mean"] = f.depth_complexity_mean();
  out["depth_complexity_max"] = f.depth_complexity_max();
  out["depth_complexity_histogram"] = histogram;
  out["items"] = items;
  return out;
}

void PrintFigures(const char* label, const v1::VisibilityFigures& f) {
  std::printf("%s  coverage %.4f  depth complexity mean %.3f max %.0f\n", label, f.coverage(),
              f.depth_complexity_mean(), f.depth_complexity_max());
  for (const v1::VisibilityItem& item : f.items())
    std::printf("    %-40s visible %.4f of its area, occluded %.4f of its pixels\n", item.object().c_str(),
                item.visible_area_fraction(), item.occluded_fraction());
}

int RunVisibility(CliContext& c, const VisibilityOptions& o, bool views_given) {
  v1::ComputeVisibilityRequest request;
  request.set_session(o.session);
  for (const std::string& item : o.items) request.add_items(item);
  if (views_given) request.set_views(o.views);
  request.mutable_camera()->set_azimuth_deg(o.azimuth);
  request.mutable_camera()->set_elevation_deg(o.elevation);
  request.mutable_camera()->set_zoom(o.zoom);
  request.mutable_camera()->set_orthographic(o.orthographic);
  request.set_width(o.width);
  request.set_height(o.height);
  if (o.curves == "skip")
    request.set_curves(v1::VISIBILITY_CURVES_SKIP);
  else if (o.curves == "tubes")
    request.set_curves(v1::VISIBILITY_CURVES_TUBES);
  else
    return Fail(absl::InvalidArgumentError(absl::StrCat("--curves '", o.curves, "': expected tubes or skip")));
  auto r = c.Client().ComputeVisibility(request);
  if (!r.ok()) return Fail(r.status());
  if (c.json_output) {
    json views = json::array();
    for (const auto& v : r->views()) views.push_back(FiguresJson(v, false));
    const double rays_per_second = r->trace_seconds() > 0 ? double(r->rays()) / r->trace_seconds() : 0;
    std::cout << json{{"views", views},
                      {"mean", FiguresJson(r->mean(), true)},
                      {"seconds", r->seconds()},
                      {"build_seconds", r->build_seconds()},
                      {"trace_seconds", r->trace_seconds()},
                      {"rays", r->rays()},
                      {"rays_per_second", rays_per_second},
                      {"triangles", r->triangles()},
                      {"tube_width", r->tube_width()},
                      {"width", r->width()},
                      {"height", r->height()}}
                     .dump(2)
              << std::endl;
  } else {
    for (int v = 0; v < r->views_size(); ++v) {
      const auto& f = r->views(v);
      PrintFigures(absl::StrCat("view ", v + 1, " (azimuth ", f.azimuth_deg(), ", elevation ", f.elevation_deg(), ")")
                       .c_str(),
                   f);
    }
    if (r->views_size() > 1) PrintFigures("mean", r->mean());
    std::printf("%u x %u, %d view(s), %llu triangles: %.3f s (scene %.3f s, rays %.3f s)\n", r->width(),
                r->height(), r->views_size(), (unsigned long long)r->triangles(), r->seconds(), r->build_seconds(),
                r->trace_seconds());
  }
  return 0;
}

}  // namespace

int RunDepthComplexityRender(CliContext& c, const std::string& session, const std::vector<std::string>& objects,
                             const v1::Camera& camera, uint32_t width, uint32_t height, const std::string& out) {
  v1::ComputeVisibilityRequest request;
  request.set_session(session);
  for (const std::string& object : objects) request.add_items(object);
  request.mutable_camera()->set_azimuth_deg(camera.azimuth_deg());
  request.mutable_camera()->set_elevation_deg(camera.elevation_deg());
  request.mutable_camera()->set_zoom(camera.zoom());
  request.mutable_camera()->set_orthographic(camera.orthographic());
  request.set_width(width);
  request.set_height(height);
  request.set_depth_complexity_image(true);
  auto r = c.Client().ComputeVisibility(request);
  if (!r.ok()) return Fail(r.status());
  if (absl::Status s = WriteFile(out, r->depth_complexity_png()); !s.ok()) return Fail(s);
  const v1::VisibilityFigures& f = r->views(0);
  if (c.json_output) {
    std::cout << json{{"out", out},
                      {"width", r->width()},
                      {"height", r->height()},
                      {"bytes", r->depth_complexity_png().size()},
                      {"coverage", f.coverage()},
                      {"depth_complexity_mean", f.depth_complexity_mean()},
                      {"depth_complexity_max", f.depth_complexity_max()},
                      {"seconds", r->seconds()}}
                     .dump(2)
              << std::endl;
  } else {
    std::printf("wrote %s (%ux%u depth complexity, %zu bytes; coverage %.4f, layers mean %.3f max %.0f; %.3f s)\n",
                out.c_str(), r->width(), r->height(), r->depth_complexity_png().size(), f.coverage(),
                f.depth_complexity_mean(), f.depth_complexity_max(), r->seconds());
  }
  return 0;
}

void AddVisibilityVerbs(CLI::App& app, CliContext& c, std::vector<Verb>& verbs) {
  auto o = std::make_shared<VisibilityOptions>();
  auto* command = app.add_subcommand(
      "visibility",
      "occlusion figures of session objects: coverage, depth complexity, visible area, who hides whom "
      "(ray queries on the server, one ray per pixel)");
  command->add_option("--session", o->session, "sessions/ID the objects belong to");
  command->add_option("--item", o->items, "OBJECT (repeatable), e.g. sessions/x/objects/1")->required();
  auto* views = command->add_option("--views", o->views,
                                    "N cameras spread evenly over the sphere around the scene (1..1024)");
  command->add_option("--azimuth", o->azimuth, "degrees about +z (one view)")->capture_default_str()->excludes(views);
  command->add_option("--elevation", o->elevation, "degrees above the xy plane (one view)")
      ->capture_default_str()
      ->excludes(views);
  command->add_option("--zoom", o->zoom, "1 = fit the scene (one view)")->capture_default_str()->excludes(views);
  command->add_flag("--ortho", o->orthographic, "orthographic projection");
  command->add_option("--width", o->width, "pixels")->capture_default_str();
  command->add_option("--height", o->height, "pixels")->capture_default_str();
  command->add_option("--curves", o->curves, "curves count as the tubes render draws, or are skipped: tubes|skip")
      ->capture_default_str();
  AddJsonFlag(command, c);
  verbs.push_back({command, [&c, o, views] { return RunVisibility(c, *o, views->count() > 0); }});
}

}  // namespace clearflow::cli
