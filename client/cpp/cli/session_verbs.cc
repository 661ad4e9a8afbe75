// Verbs for server-side state: sessions, their objects, and rendering them to PNG.
#include <cstdio>
#include <iostream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client/cpp/cli/api_names.h"
#include "client/cpp/cli/cli_context.h"

namespace clearflow::cli {

// OBJECT[:COLOR_BY[:COLOR_MAP[:OPACITY[:MIN,MAX]]]], e.g. sessions/x/objects/1:speed:YlOrRd:0.5
// (MIN,MAX: the colour map's range instead of the data's; an empty OPACITY keeps it opaque).
absl::StatusOr<v1::RenderItem> ParseRenderItem(const std::string& spec, bool legend) {
  // Object names contain no ':', so the first field is the whole name.
  std::vector<std::string> parts = absl::StrSplit(spec, ':');
  v1::RenderItem item;
  item.set_object(parts[0]);
  if (parts.size() > 1) item.set_color_by(parts[1]);
  if (parts.size() > 2) item.set_color_map(parts[2]);
  if (parts.size() > 3 && !parts[3].empty()) {
    double opacity;
    if (!absl::SimpleAtod(parts[3], &opacity))
      return absl::InvalidArgumentError(
          absl::StrCat("--item '", spec, "': opacity '", parts[3], "' is not a number"));
    item.set_opacity(opacity);
  }
  if (parts.size() > 4) {
    const std::vector<std::string> range = absl::StrSplit(parts[4], ',');
    double lo = 0, hi = 0;
    if (range.size() != 2 || !absl::SimpleAtod(range[0], &lo) || !absl::SimpleAtod(range[1], &hi))
      return absl::InvalidArgumentError(
          absl::StrCat("--item '", spec, "': range '", parts[4], "' is not MIN,MAX"));
    item.add_range(lo);
    item.add_range(hi);
  }
  if (parts.size() > 5)
    return absl::InvalidArgumentError(absl::StrCat(
        "--item '", spec, "': expected OBJECT[:COLOR_BY[:COLOR_MAP[:OPACITY[:MIN,MAX]]]]"));
  item.set_legend(legend);  // the server draws a legend per coloured item and per glyph attribute
  return item;
}

namespace {

struct RenderOptions {
  std::string session;
  std::vector<std::string> items;
  double azimuth = 30, elevation = 25, zoom = 1;
  bool orthographic = false, silhouettes = false, legend = false, lines = false, ribbons = false;
  bool depth_complexity = false;
  uint32_t width = 1024, height = 768;
  std::vector<std::string> picks;
  std::string out;
};

// --depth-complexity: the per-pixel layer count of the same view (ray queries, visibility_verbs.cc).
int RunDepthComplexity(CliContext& c, const RenderOptions& o) {
  std::vector<std::string> objects;
  for (const std::string& spec : o.items) {
    auto item = ParseRenderItem(spec, false);
    if (!item.ok()) return Fail(item.status());
    objects.push_back(item->object());
  }
  v1::Camera camera;
  camera.set_azimuth_deg(o.azimuth);
  camera.set_elevation_deg(o.elevation);
  camera.set_zoom(o.zoom);
  camera.set_orthographic(o.orthographic);
  return RunDepthComplexityRender(c, o.session, objects, camera, o.width, o.height, o.out);
}

int RunRender(CliContext& c, const RenderOptions& o) {
  if (o.depth_complexity) return RunDepthComplexity(c, o);
  v1::RenderRequest request;
  request.set_session(o.session);
  for (const std::string& spec : o.items) {
    auto item = ParseRenderItem(spec, o.legend);
    if (!item.ok()) return Fail(item.status());
    if (o.lines) item->set_line_style(v1::LINE_STYLE_LINE);
    if (o.ribbons) item->set_line_style(v1::LINE_STYLE_RIBBON);
    *request.add_items() = *item;
  }
  request.mutable_camera()->set_azimuth_deg(o.azimuth);
  request.mutable_camera()->set_elevation_deg(o.elevation);
  request.mutable_camera()->set_zoom(o.zoom);
  request.mutable_camera()->set_orthographic(o.orthographic);
  request.set_width(o.width);
  request.set_height(o.height);
  request.set_silhouettes(o.silhouettes);
  for (const std::string& p : o.picks) {
    std::vector<std::string> xy = absl::StrSplit(p, ',');
    uint32_t x, y;
    if (xy.size() != 2 || !absl::SimpleAtoi(xy[0], &x) || !absl::SimpleAtoi(xy[1], &y))
      return Fail(absl::InvalidArgumentError(absl::StrCat("--pick '", p, "': expected X,Y")));
    v1::Pixel* pixel = request.add_pick();
    pixel->set_x(x);
    pixel->set_y(y);
  }
  auto r = c.Client().Render(request);
  if (!r.ok()) return Fail(r.status());
  if (absl::Status s = WriteFile(o.out, r->png()); !s.ok()) return Fail(s);
  json picks = json::array();
  for (const auto& p : r->picks()) {
    json entry = {{"x", p.pixel().x()}, {"y", p.pixel().y()}, {"hit", p.hit()}};
    if (p.hit()) entry["point"] = {p.point().x(), p.point().y(), p.point().z()};
    picks.push_back(entry);
  }
  if (c.json_output) {
    std::cout << json{{"out", o.out},
                      {"width", r->width()},
                      {"height", r->height()},
                      {"bytes", r->png().size()},
                      {"gl_renderer", r->gl_renderer()},
                      {"render_seconds", r->render_seconds()},
                      {"encode_seconds", r->encode_seconds()},
                      {"picks", picks}}
                     .dump(2)
              << std::endl;
  } else {
    std::printf("wrote %s (%ux%u, %zu bytes; render %.3f s, encode %.3f s on %s)\n",
                o.out.c_str(), r->width(), r->height(), r->png().size(), r->render_seconds(),
                r->encode_seconds(), r->gl_renderer().c_str());
    for (const auto& p : picks) std::printf("  pick %s\n", p.dump().c_str());
  }
  return 0;
}

}  // namespace

void AddSessionVerbs(CLI::App& app, CliContext& c, std::vector<Verb>& verbs) {
  auto name = std::make_shared<std::string>();
  {
    auto ttl = std::make_shared<uint32_t>(0);
    auto* command = app.add_subcommand(
        "session-create", "create a session that keeps computed objects on the server");
    command->add_option("--ttl", *ttl, "idle seconds before it expires (0 = server default)");
    AddJsonFlag(command, c);
    verbs.push_back({command, [&c, ttl] {
                       auto s = c.Client().CreateSession(*ttl);
                       if (!s.ok()) return Fail(s.status());
                       if (c.json_output)
                         std::cout << json{{"name", s->name()}, {"ttl_seconds", s->ttl_seconds()}}
                                          .dump(2)
                                   << std::endl;
                       else
                         std::printf("%s\n", s->name().c_str());
                       return 0;
                     }});
  }
  {
    auto* command = app.add_subcommand("session-delete", "delete a session and its objects");
    command->add_option("session", *name, "sessions/ID")->required();
    AddJsonFlag(command, c);
    verbs.push_back({command, [&c, name] {
                       if (absl::Status s = c.Client().DeleteSession(*name); !s.ok())
                         return Fail(s);
                       if (c.json_output) std::cout << json{{"deleted", *name}}.dump(2) << std::endl;
                       return 0;
                     }});
  }
  {
    auto* command = app.add_subcommand("objects", "list the objects of a session");
    command->add_option("session", *name, "sessions/ID")->required();
    AddJsonFlag(command, c);
    auto page = std::make_shared<PageOptions>();
    AddPageOptions(command, *page);
    verbs.push_back(
        {command, [&c, name, page] {
           auto r = page->one_page() ? c.Client().ListObjects(*name, page->size, page->token)
                                     : c.Client().ListAllObjects(*name);
           if (!r.ok()) return Fail(r.status());
           json out = json::array();
           for (const auto& o : r->objects()) {
             json arrays = json::array();
             for (const auto& a : o.point_arrays()) arrays.push_back(a);
             out.push_back({{"name", o.name()},
                            {"kind", ObjectKindName(o.kind())},
                            {"dataset", o.dataset()},
                            {"points", o.points()},
                            {"lines", o.lines()},
                            {"triangles", o.triangles()},
                            {"point_arrays", arrays},
                            {"bytes", o.bytes()},
                            {"family", o.family()}});
           }
           if (c.json_output && page->one_page()) {
             std::cout << json{{"objects", out}, {"next_page_token", r->next_page_token()}}.dump(2)
                       << std::endl;
           } else if (c.json_output) {
             std::cout << out.dump(2) << std::endl;
           } else {
             for (const auto& o : r->objects())
               std::printf("%-44s %-16s %s, %llu points%s%s\n", o.name().c_str(),
                           ObjectKindName(o.kind()).c_str(), o.dataset().c_str(),
                           (unsigned long long)o.points(), o.family().empty() ? "" : ", ",
                           o.family().c_str());
             if (!r->next_page_token().empty())
               std::printf("next_page_token: %s\n", r->next_page_token().c_str());
           }
           return 0;
         }});
  }
  {
    auto out = std::make_shared<std::string>();
    auto* command = app.add_subcommand("fetch", "write an object's geometry as .vtp");
    command->add_option("object", *name, "sessions/ID/objects/N")->required();
    command->add_option("--out", *out, "output .vtp path")->required();
    AddJsonFlag(command, c);
    verbs.push_back({command, [&c, name, out] {
                       auto bytes = c.Client().GetObjectGeometry(*name);
                       if (!bytes.ok()) return Fail(bytes.status());
                       if (absl::Status s = WriteFile(*out, *bytes); !s.ok()) return Fail(s);
                       if (c.json_output)
                         std::cout << json{{"object", *name}, {"out", *out},
                                           {"bytes", bytes->size()}}
                                          .dump(2)
                                   << std::endl;
                       else
                         std::printf("wrote %s (%zu bytes)\n", out->c_str(), bytes->size());
                       return 0;
                     }});
  }
  {
    auto* command = app.add_subcommand("delete-object", "delete one object of a session");
    command->add_option("object", *name, "sessions/ID/objects/N")->required();
    AddJsonFlag(command, c);
    verbs.push_back({command, [&c, name] {
                       if (absl::Status s = c.Client().DeleteObject(*name); !s.ok())
                         return Fail(s);
                       if (c.json_output) std::cout << json{{"deleted", *name}}.dump(2) << std::endl;
                       return 0;
                     }});
  }
  {
    auto o = std::make_shared<RenderOptions>();
    auto* command = app.add_subcommand(
        "render", "render session objects offscreen to a PNG (EGL: GPU if present, else llvmpipe)");
    command->add_option("--session", o->session, "sessions/ID the objects belong to");
    command->add_option("--item", o->items,
                        "OBJECT[:COLOR_BY[:COLOR_MAP[:OPACITY[:MIN,MAX]]]] (repeatable), e.g. "
                        "sessions/x/objects/1:speed:YlOrRd:0.6 or ...:metric_area:RdBu::0.5,2")
        ->required();
    command->add_option("--azimuth", o->azimuth, "degrees about +z")->capture_default_str();
    command->add_option("--elevation", o->elevation, "degrees above the xy plane")
        ->capture_default_str();
    command->add_option("--zoom", o->zoom, "1 = fit the scene")->capture_default_str();
    command->add_flag("--ortho", o->orthographic, "orthographic projection");
    command->add_flag("--silhouettes", o->silhouettes, "draw contour edges");
    command->add_flag("--legend", o->legend, "colour legend for each coloured item");
    command->add_flag("--lines", o->lines, "draw curves as illuminated lines instead of tubes");
    command->add_flag("--ribbons", o->ribbons,
                      "draw curves as stream ribbons (twisted by the flow when they carry velocity and vorticity)")
        ->excludes("--lines");
    command->add_option("--width", o->width, "pixels")->capture_default_str();
    command->add_option("--height", o->height, "pixels")->capture_default_str();
    auto* pick = command->add_option("--pick", o->picks, "X,Y pixel to turn into a 3D point (repeatable)");
    command
        ->add_flag("--depth-complexity", o->depth_complexity,
                   "write the per-pixel depth complexity (surface layers each pixel's ray crosses; curves as "
                   "tubes) as a colour map with a legend instead of the shaded view")
        ->excludes("--lines")
        ->excludes("--ribbons")
        ->excludes("--silhouettes")
        ->excludes(pick);
    command->add_option("--out", o->out, "output .png path")->required();
    AddJsonFlag(command, c);
    verbs.push_back({command, [&c, o] { return RunRender(c, *o); }});
  }
}

}  // namespace clearflow::cli
