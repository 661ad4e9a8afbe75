// seed-surfaces: expressive seeding of several stream surfaces around a point (SeedSurfaces,
// Paper E) or the Edmunds et al. baselines; --out-dir writes every surface, seeding curve and the
// plane (.vtp), the plane's similarity field (plane.png) and the surfaces (view.png).
#include <cmath>
#include <filesystem>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "client/cpp/cli/cli_context.h"
#include "client/cpp/cli/seeds_csv.h"
#include "common/status/status_macros.h"

namespace clearflow::cli {
namespace {

struct SeedOptions {
  std::string dataset;
  std::string point;
  uint32_t count = 3;
  double width = 0;
  double length = 0;
  std::string method = "similarity";
  uint32_t grid = 0;
  uint32_t time_step = 0;
  std::string session;
  std::string out_dir;
  uint32_t dimensions = 0, matrix_points = 0, views = 0;
  double plane_scale = 0, streamline_step = 0, tensor_step = 0, surface_step = 0;
  bool no_figures = false;
  uint32_t image_width = 1024, image_height = 768;
};

// One colour per surface (ColorBrewer Set1-like), round again past eight.
constexpr double kSurfaceColors[][3] = {{0.89, 0.10, 0.11}, {0.22, 0.49, 0.72}, {0.30, 0.69, 0.29}, {0.60, 0.31, 0.64},
                                        {1.00, 0.50, 0.00}, {0.85, 0.75, 0.20}, {0.65, 0.34, 0.16}, {0.97, 0.51, 0.75}};

json ResponseJson(const v1::SeedSurfacesResponse& r) {
  json surfaces = json::array();
  for (const v1::SeededSurface& s : r.surfaces())
    surfaces.push_back({{"object", s.object()},
                        {"seed_curve", s.seed_curve()},
                        {"triangles", s.triangles()},
                        {"vertices", s.vertices()},
                        {"area", s.area()},
                        {"seed_curve_length", s.seed_curve_length()}});
  json out{{"method", r.method()},
           {"surfaces", surfaces},
           {"plane", r.plane()},
           {"plane_side", r.plane_side()},
           {"normal", {r.normal().x(), r.normal().y(), r.normal().z()}},
           {"streamlines", r.streamlines()},
           {"grid", r.grid()},
           {"dimensions", r.dimensions()},
           {"stages",
            {{"streamlines", r.stages().streamlines()},
             {"hausdorff", r.stages().hausdorff()},
             {"mds", r.stages().mds()},
             {"tensor", r.stages().tensor()},
             {"curves", r.stages().curves()},
             {"surfaces", r.stages().surfaces()},
             {"figures", r.stages().figures()}}},
           {"figures", nullptr},
           {"seconds", r.compute_seconds()}};
  if (r.has_figures()) {
    const v1::SeedingFigures& f = r.figures();
    out["figures"] = {{"depth_complexity_mean", f.depth_complexity_mean()},
                      {"visible_area_fraction", f.visible_area_fraction()},
                      {"occluded_fraction", f.occluded_fraction()},
                      {"self_intersections", f.self_intersections()},
                      {"mutual_intersections", f.mutual_intersections()},
                      {"redundancy", f.redundancy()},
                      {"redundancy_relative", f.redundancy_relative()},
                      {"views", f.views()}};
  }
  return out;
}

absl::Status Render(CliContext& c, v1::RenderRequest request, const SeedOptions& o, const std::string& path) {
  request.set_width(o.image_width);
  request.set_height(o.image_height);
  auto rendered = c.Client().Render(request);
  if (!rendered.ok())
    return absl::Status(rendered.status().code(), absl::StrCat(path, ": ", rendered.status().message()));
  return WriteFile(path, rendered->png());
}

absl::Status WriteOutDir(CliContext& c, const SeedOptions& o, const std::string& session,
                         const v1::SeedSurfacesResponse& r) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) return absl::InvalidArgumentError(absl::StrCat("--out-dir ", o.out_dir, ": ", ec.message()));
  const fs::path dir(o.out_dir);
  for (int k = 0; k < r.surfaces_size(); ++k) {
    RETURN_IF_ERROR(WriteFile((dir / absl::StrCat("surface_", k, ".vtp")).string(), r.surfaces(k).vtp()));
    RETURN_IF_ERROR(WriteFile((dir / absl::StrCat("seed_curve_", k, ".vtp")).string(), r.surfaces(k).seed_curve_vtp()));
  }
  RETURN_IF_ERROR(WriteFile((dir / "plane.vtp").string(), r.plane_vtp()));

  // view.png: each surface in its own colour, its seeding curve as a tube, the plane faint.
  v1::RenderRequest view;
  view.set_session(session);
  for (int k = 0; k < r.surfaces_size(); ++k) {
    v1::RenderItem* surface = view.add_items();
    surface->set_object(r.surfaces(k).object());
    for (double channel : kSurfaceColors[k % 8]) surface->add_color(channel);
    surface->set_opacity(0.85);
    v1::RenderItem* curve = view.add_items();
    curve->set_object(r.surfaces(k).seed_curve());
    curve->set_line_style(v1::LINE_STYLE_TUBE);
    for (double channel : {0.1, 0.9, 0.3}) curve->add_color(channel);
  }
  view.mutable_camera()->set_azimuth_deg(35);
  view.mutable_camera()->set_elevation_deg(25);
  RETURN_IF_ERROR(Render(c, view, o, (dir / "view.png").string()));

  // plane.png (Fig. 4.12b): the plane coloured by the minimum eigenvalue of the similarity
  // tensor (log10: it spans orders of magnitude), its minimum eigenvectors as short lines, the seeding curves as tubes; seen along
  // the plane's normal (the flow's direction at the point).
  v1::RenderRequest plane;
  plane.set_session(session);
  v1::RenderItem* field = plane.add_items();
  field->set_object(r.plane());
  field->set_color_by("log10_lambda_min");
  field->set_color_map("YlGnBu");
  field->set_legend(true);
  if (!r.plane_arrows().empty()) {
    v1::RenderItem* arrows = plane.add_items();
    arrows->set_object(r.plane_arrows());
    for (double channel : {1.0, 1.0, 1.0}) arrows->add_color(channel);
  }
  for (const v1::SeededSurface& s : r.surfaces()) {
    v1::RenderItem* curve = plane.add_items();
    curve->set_object(s.seed_curve());
    curve->set_line_style(v1::LINE_STYLE_TUBE);
    for (double channel : {0.1, 0.9, 0.3}) curve->add_color(channel);
  }
  const double nx = r.normal().x(), ny = r.normal().y(), nz = r.normal().z();
  plane.mutable_camera()->set_azimuth_deg(std::atan2(-ny, -nx) * 180 / M_PI);
  plane.mutable_camera()->set_elevation_deg(std::clamp(std::asin(std::clamp(-nz, -1.0, 1.0)) * 180 / M_PI, -89.0, 89.0));
  plane.mutable_camera()->set_orthographic(true);
  return Render(c, plane, o, (dir / "plane.png").string());
}

int RunSeedSurfaces(CliContext& c, const SeedOptions& o) {
  v1::SeedSurfacesRequest request;
  request.set_dataset(o.dataset);
  auto point = ParsePoint(o.point, "--point");
  if (!point.ok()) return Fail(point.status());
  *request.mutable_point() = *point;
  request.set_count(o.count);
  request.set_width(o.width);
  request.set_length(o.length);
  if (o.method == "similarity") {
    request.set_method(v1::SEEDING_METHOD_SIMILARITY);
  } else if (o.method == "edmunds2011") {
    request.set_method(v1::SEEDING_METHOD_EDMUNDS2011);
  } else if (o.method == "edmunds2012") {
    request.set_method(v1::SEEDING_METHOD_EDMUNDS2012);
  } else {
    return Fail(absl::InvalidArgumentError(
        absl::StrCat("--method '", o.method, "' is not one of similarity, edmunds2011, edmunds2012")));
  }
  request.set_grid(o.grid);
  request.set_time_step(o.time_step);
  request.set_dimensions(o.dimensions);
  request.set_matrix_points(o.matrix_points);
  request.set_plane_scale(o.plane_scale);
  request.set_streamline_step(o.streamline_step);
  request.set_tensor_step(o.tensor_step);
  request.set_surface_step(o.surface_step);
  request.set_figure_views(o.views);
  request.set_skip_figures(o.no_figures);
  // Pictures need the objects in a session: without --session one lives for this command.
  std::string session = o.session;
  const bool own_session = session.empty() && !o.out_dir.empty();
  if (own_session) {
    auto created = c.Client().CreateSession(600);
    if (!created.ok()) return Fail(created.status());
    session = created->name();
  }
  request.set_session(session);
  request.set_omit_geometry(o.out_dir.empty() && !session.empty());
  auto r = c.Client().SeedSurfaces(request);
  absl::Status written = absl::OkStatus();
  if (r.ok() && !o.out_dir.empty()) written = WriteOutDir(c, o, session, *r);
  if (own_session) (void)c.Client().DeleteSession(session);
  if (!r.ok()) return Fail(r.status());
  if (!written.ok()) return Fail(written);
  json out = ResponseJson(*r);
  if (own_session) {
    out["plane"] = nullptr;
    for (json& s : out["surfaces"]) s["object"] = s["seed_curve"] = nullptr;
  }
  if (c.json_output) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << r->method() << ": " << r->surfaces_size() << " surfaces from " << r->streamlines() << " streamlines ("
            << r->grid() << " x " << r->grid() << ") in " << r->compute_seconds() << " s\n";
  for (int k = 0; k < r->surfaces_size(); ++k)
    std::cout << "  surface " << k << ": " << r->surfaces(k).triangles() << " triangles, area " << r->surfaces(k).area()
              << ", seeding curve " << r->surfaces(k).seed_curve_length() << " long\n";
  if (r->has_figures())
    std::cout << "  depth complexity " << r->figures().depth_complexity_mean() << ", visible area "
              << r->figures().visible_area_fraction() << ", occluded " << r->figures().occluded_fraction()
              << ", self-intersections " << r->figures().self_intersections() << ", redundancy "
              << r->figures().redundancy() << " (" << r->figures().views() << " views)\n";
  return 0;
}

}  // namespace

void AddSeedingVerbs(CLI::App& app, CliContext& c, std::vector<Verb>& verbs) {
  auto o = std::make_shared<SeedOptions>();
  auto* command = app.add_subcommand(
      "seed-surfaces",
      "seed several stream surfaces around a point of interest so that each shows one motion pattern and no two "
      "show the same (Paper E: tensor lines of the streamline-similarity tensor on a seeding plane), or with the "
      "Edmunds et al. 2011 / 2012 baselines; with the visibility, intersection and redundancy figures");
  command->add_option("dataset", o->dataset, "the dataset (a path under the data root, or builtin/NAME)")->required();
  command->add_option("--point", o->point, "X,Y,Z: the point of interest")->required();
  command->add_option("--count", o->count, "how many surfaces, 1..64 (default 3)");
  command->add_option("--width", o->width, "the width of each surface: its seeding curve's length")->required();
  command->add_option("--length", o->length, "the length of each surface along the flow (half up-, half downstream)")
      ->required();
  command->add_option("--method", o->method, "similarity (default), edmunds2011 or edmunds2012");
  command->add_option("--grid", o->grid,
                      "K: K x K dense streamlines on the seeding plane (default: the plane side over the grid "
                      "spacing, in 16..64)");
  command->add_option("--time-step", o->time_step, "the time step whose field is used (default 0)");
  command->add_option("--session", o->session, "keep the surfaces, seeding curves and the plane in this session");
  command->add_option("--dimensions", o->dimensions, "MDS dimensions, 1..32 (default 5)");
  command->add_option("--matrix-points", o->matrix_points,
                      "points of a full-length streamline resampled for the Hausdorff matrix (default 64)");
  command->add_option("--plane-scale", o->plane_scale, "the seeding plane's side over the width (default 2)");
  command->add_option("--streamline-step", o->streamline_step,
                      "RK4 step of the dense streamlines (default a quarter of the grid spacing)");
  command->add_option("--tensor-step", o->tensor_step, "tensor-line step (default a quarter of the lattice spacing)");
  command->add_option("--surface-step", o->surface_step, "front spacing of the surfaces (default the grid spacing)");
  command->add_option("--views", o->views, "views of the visibility figures (default 26)");
  command->add_flag("--no-figures", o->no_figures, "skip the visibility, intersection and redundancy figures");
  command->add_option("--image-width", o->image_width, "width of the pictures in pixels (default 1024)");
  command->add_option("--image-height", o->image_height, "height of the pictures in pixels (default 768)");
  command->add_option("--out-dir", o->out_dir,
                      "write surface_K.vtp, seed_curve_K.vtp, plane.vtp, plane.png (the similarity field and the "
                      "seeding curves) and view.png (the surfaces)");
  AddJsonFlag(command, c);
  verbs.push_back({command, [&c, o] { return RunSeedSurfaces(c, *o); }});
}

}  // namespace clearflow::cli
