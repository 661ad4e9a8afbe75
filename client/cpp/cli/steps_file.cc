#include "client/cpp/cli/steps_file.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/cpp/cli/seeds_csv.h"

namespace clearflow::cli {
namespace {

struct LiveSpec {
  std::string kind, dataset;
  v1::Vec3 a, b;  // rake or seed line
  uint32_t count = 1, seed_points = 0, time_step = 0, max_steps = 0;
  double length = 0, step = 0, seed_time = NAN;
  // kind=glyphs: preset, threshold (NaN = the server's default) and stride.
  std::string preset = "box";
  double threshold = NAN;
  uint32_t stride = 0;
  // kind=split: the surface (a session object), the tree's parameters and what is shown.
  std::string object;
  uint32_t levels = 3, node = 0;
  double explode = 1;
  bool exploded = false;
  std::string cuts = "both";
  // kind=seed-surfaces: the point of interest, width, method (count, length, dataset and
  // time-step as above) and show=plane.
  v1::Vec3 point;
  double width = 0;
  std::string method = "similarity";
  bool plane = false;
};

struct ScriptState {
  v1::Camera camera;
  bool has_live = false;
  LiveSpec live;
  v1::RenderItem style;  // color_by, color_map, opacity of the live (or first) item
};

// `ribbons`: live streamlines also sample the vorticity, so that their ribbons spin with the flow.
v1::LiveObject ToLiveObject(const LiveSpec& l, bool ribbons) {
  v1::LiveObject o;
  o.set_id("live");
  if (l.kind == "split") {
    v1::SplitSurfaceRequest* r = o.mutable_split();
    r->set_object(l.object);
    r->set_levels(l.levels);
    r->set_explode(l.explode);
    r->set_cuts(l.cuts == "streamlines" ? v1::SPLIT_CUTS_STREAMLINES
                                        : (l.cuts == "timelines" ? v1::SPLIT_CUTS_TIMELINES : v1::SPLIT_CUTS_BOTH));
    o.set_split_node(l.node);
    o.set_split_exploded(l.exploded);
    return o;
  }
  if (l.kind == "seed-surfaces") {
    v1::SeedSurfacesRequest* r = o.mutable_seed_surfaces();
    r->set_dataset(l.dataset);
    r->set_time_step(l.time_step);
    *r->mutable_point() = l.point;
    r->set_count(l.count);
    r->set_width(l.width);
    r->set_length(l.length);
    r->set_method(l.method == "edmunds2011"   ? v1::SEEDING_METHOD_EDMUNDS2011
                  : l.method == "edmunds2012" ? v1::SEEDING_METHOD_EDMUNDS2012
                                              : v1::SEEDING_METHOD_SIMILARITY);
    o.set_seeding_plane(l.plane);
    return o;
  }
  if (l.kind == "glyphs") {
    v1::ComputeGlyphsRequest* r = o.mutable_glyphs();
    r->set_dataset(l.dataset);
    r->set_time_step(l.time_step);
    r->set_preset(l.preset == "manifold" ? v1::GLYPH_PRESET_MANIFOLD : v1::GLYPH_PRESET_BOX);
    if (!std::isnan(l.threshold)) r->set_threshold(l.threshold);
    r->set_stride(l.stride);
    return o;
  }
  v1::IntegrationParams params;
  params.set_step_size(l.step);
  params.set_max_steps(l.max_steps);
  const bool rake = l.kind == "streamlines" || l.kind == "pathlines";
  if (rake) {
    *o.mutable_rake()->mutable_start() = l.a;
    *o.mutable_rake()->mutable_end() = l.b;
    o.mutable_rake()->set_count(l.count);
  }
  if (l.kind == "streamlines") {
    v1::ComputeStreamlinesRequest* r = o.mutable_streamlines();
    r->set_dataset(l.dataset);
    r->set_time_step(l.time_step);
    *r->mutable_params() = params;
    if (ribbons) r->add_attributes("vorticity");
  } else if (l.kind == "pathlines") {
    v1::ComputePathlinesRequest* r = o.mutable_pathlines();
    r->set_dataset(l.dataset);
    if (!std::isnan(l.seed_time)) r->set_seed_time(l.seed_time);
    *r->mutable_params() = params;
  } else if (l.kind == "stream-surface") {
    v1::ComputeStreamSurfaceRequest* r = o.mutable_stream_surface();
    r->set_dataset(l.dataset);
    r->set_time_step(l.time_step);
    *r->mutable_seed_start() = l.a;
    *r->mutable_seed_end() = l.b;
    r->set_seed_points(l.seed_points);
    r->set_arc_length(l.length);  // the live `length` key: fronts of equal arc length
    *r->mutable_params() = params;
  } else {
    v1::ComputePathSurfaceRequest* r = o.mutable_path_surface();
    r->set_dataset(l.dataset);
    if (!std::isnan(l.seed_time)) r->set_seed_time(l.seed_time);
    *r->mutable_seed_start() = l.a;
    *r->mutable_seed_end() = l.b;
    r->set_seed_points(l.seed_points);
    r->set_arc_length(l.length);
    *r->mutable_params() = params;
  }
  return o;
}

// Applies one KEY=VALUE change; `recipe` / `style` say what the change touched.
absl::Status ApplyChange(absl::string_view key, absl::string_view value, ScriptState& st,
                         bool& recipe, bool& style) {
  const std::string k(key), v(value);
  auto number = [&](double* out) {
    return absl::SimpleAtod(value, out)
               ? absl::OkStatus()
               : absl::InvalidArgumentError(absl::StrCat(k, "='", v, "' is not a number"));
  };
  auto count = [&](uint32_t* out) {
    return absl::SimpleAtoi(value, out) ? absl::OkStatus()
                                        : absl::InvalidArgumentError(absl::StrCat(
                                              k, "='", v, "' is not a non-negative integer"));
  };
  double d;
  if (k == "azimuth" || k == "elevation" || k == "zoom") {
    if (absl::Status s = number(&d); !s.ok()) return s;
    if (k == "azimuth") st.camera.set_azimuth_deg(d);
    if (k == "elevation") st.camera.set_elevation_deg(d);
    if (k == "zoom") st.camera.set_zoom(d);
    return absl::OkStatus();
  }
  if (k == "color-by" || k == "color-map" || k == "opacity") {
    style = true;
    if (k == "color-by") st.style.set_color_by(v);
    if (k == "color-map") st.style.set_color_map(v);
    if (k == "opacity") {
      if (absl::Status s = number(&d); !s.ok()) return s;
      st.style.set_opacity(d);
    }
    return absl::OkStatus();
  }
  recipe = true;
  LiveSpec& l = st.live;
  if (k == "kind") {
    if (v != "streamlines" && v != "stream-surface" && v != "pathlines" && v != "path-surface" &&
        v != "glyphs" && v != "split" && v != "seed-surfaces")
      return absl::InvalidArgumentError(absl::StrCat("kind='", v,
                                                     "': expected streamlines, stream-surface, pathlines, "
                                                     "path-surface, glyphs, split or seed-surfaces"));
    st.has_live = true;
    l.kind = v;
    return absl::OkStatus();
  }
  if (k == "dataset") return l.dataset = v, absl::OkStatus();
  if (k == "rake" || k == "seed-line") return ParseSeedLine(v, k, &l.a, &l.b);
  if (k == "seed") {
    auto p = ParsePoint(value, k);
    if (!p.ok()) return p.status();
    // Translate so that the midpoint lands on the point.
    const double dx = p->x() - 0.5 * (l.a.x() + l.b.x()), dy = p->y() - 0.5 * (l.a.y() + l.b.y()),
                 dz = p->z() - 0.5 * (l.a.z() + l.b.z());
    for (v1::Vec3* e : {&l.a, &l.b}) {
      e->set_x(e->x() + dx);
      e->set_y(e->y() + dy);
      e->set_z(e->z() + dz);
    }
    return absl::OkStatus();
  }
  if (k == "count") return count(&l.count);
  if (k == "seed-points") return count(&l.seed_points);
  if (k == "time-step") return count(&l.time_step);
  if (k == "max-steps") return count(&l.max_steps);
  if (k == "length") return number(&l.length);
  if (k == "step") return number(&l.step);
  if (k == "seed-time") return number(&l.seed_time);
  if (k == "threshold") return number(&l.threshold);
  if (k == "stride") return count(&l.stride);
  if (k == "object") return l.object = v, absl::OkStatus();
  if (k == "levels") return count(&l.levels);
  if (k == "node") return l.exploded = false, count(&l.node);
  if (k == "explode") return number(&l.explode);
  if (k == "show") {
    if (v == "plane") return l.plane = true, absl::OkStatus();
    if (v == "surfaces") return l.plane = false, absl::OkStatus();
    if (v != "exploded")
      return absl::InvalidArgumentError(absl::StrCat("show='", v, "': expected exploded, plane or surfaces"));
    return l.exploded = true, absl::OkStatus();
  }
  if (k == "point") {
    auto p = ParsePoint(value, k);
    if (!p.ok()) return p.status();
    return l.point = *p, absl::OkStatus();
  }
  if (k == "width") return number(&l.width);
  if (k == "method") {
    if (v != "similarity" && v != "edmunds2011" && v != "edmunds2012")
      return absl::InvalidArgumentError(
          absl::StrCat("method='", v, "': expected similarity, edmunds2011 or edmunds2012"));
    return l.method = v, absl::OkStatus();
  }
  if (k == "cuts") {
    if (v != "streamlines" && v != "timelines" && v != "both")
      return absl::InvalidArgumentError(absl::StrCat("cuts='", v, "': expected streamlines, timelines or both"));
    return l.cuts = v, absl::OkStatus();
  }
  if (k == "preset") {
    if (v != "box" && v != "manifold")
      return absl::InvalidArgumentError(absl::StrCat("preset='", v, "': expected box or manifold"));
    return l.preset = v, absl::OkStatus();
  }
  recipe = false;
  return absl::InvalidArgumentError(absl::StrCat(
      "unknown key '", k, "' (camera: azimuth elevation zoom; style: color-by color-map "
      "opacity; live object: kind dataset rake count seed seed-line seed-points length "
      "time-step seed-time step max-steps; glyphs: preset threshold stride; split: object levels "
      "cuts explode node show=exploded; seed-surfaces: point count width length method show=plane|surfaces)"));
}

// The items of the scene: the --item ones, then the live object's, styled as the script says.
std::vector<v1::RenderItem> ScriptItems(const std::vector<v1::RenderItem>& fixed,
                                        const ScriptState& st) {
  std::vector<v1::RenderItem> items = fixed;
  if (st.has_live) {
    v1::RenderItem item;
    item.set_object("live/live");
    items.push_back(item);
  }
  if (!items.empty()) {
    v1::RenderItem& target = st.has_live ? items.back() : items.front();
    if (!st.style.color_by().empty()) target.set_color_by(st.style.color_by());
    if (!st.style.color_map().empty()) target.set_color_map(st.style.color_map());
    if (st.style.opacity() != 0) target.set_opacity(st.style.opacity());
  }
  return items;
}

}  // namespace

absl::StatusOr<std::vector<v1::InteractRequest>> ParseSteps(
    absl::string_view script, const std::string& path, const StepsOptions& o,
    const std::vector<v1::RenderItem>& fixed) {
  ScriptState st;
  st.camera.set_azimuth_deg(o.azimuth);
  st.camera.set_elevation_deg(o.elevation);
  st.camera.set_zoom(o.zoom);
  std::vector<v1::InteractRequest> out;
  // Lines as std::getline yields them: a final newline ends the last line, it does not add
  // an empty one (which would be a request: a blank line re-sends the state).
  std::vector<absl::string_view> lines = absl::StrSplit(script, '\n');
  if (lines.back().empty()) lines.pop_back();
  int number = 0;
  constexpr size_t kMaxSteps = 100'000;
  for (absl::string_view line : lines) {
    ++number;
    absl::string_view text = line;
    if (size_t hash = text.find('#'); hash != absl::string_view::npos) text = text.substr(0, hash);
    text = absl::StripAsciiWhitespace(text);
    if (text.empty() && line.find('#') != absl::string_view::npos) continue;  // a comment line
    bool recipe = out.empty(), style = out.empty();
    for (absl::string_view token : absl::StrSplit(text, ' ', absl::SkipWhitespace())) {
      const size_t eq = token.find('=');
      if (eq == absl::string_view::npos)
        return absl::InvalidArgumentError(
            absl::StrCat(path, ":", number, ": expected KEY=VALUE, got '", token, "'"));
      if (absl::Status s = ApplyChange(token.substr(0, eq), token.substr(eq + 1), st, recipe,
                                       style);
          !s.ok())
        return absl::InvalidArgumentError(absl::StrCat(path, ":", number, ": ", s.message()));
    }
    if (out.size() >= kMaxSteps)
      return absl::InvalidArgumentError(
          absl::StrCat(path, " holds more than ", kMaxSteps, " steps"));
    v1::InteractRequest request;
    if (out.empty()) {
      request.set_session(o.session);
      request.set_width(o.width);
      request.set_height(o.height);
    }
    if (st.has_live && recipe) {
      if (st.live.dataset.empty())
        return absl::InvalidArgumentError(
            absl::StrCat(path, ":", number, ": the live object needs dataset=NAME"));
      *request.add_live() = ToLiveObject(st.live, o.ribbons);
    }
    if (style || (recipe && out.empty()))
      for (v1::RenderItem& item : ScriptItems(fixed, st)) {
        item.set_legend(o.legend && !item.color_by().empty());
        if (o.lines) item.set_line_style(v1::LINE_STYLE_LINE);
        if (o.ribbons) item.set_line_style(v1::LINE_STYLE_RIBBON);
        *request.add_items() = item;
      }
    *request.mutable_camera() = st.camera;
    out.push_back(std::move(request));
  }
  if (out.empty()) return absl::InvalidArgumentError(absl::StrCat(path, " holds no step"));
  if (out.front().items_size() == 0)
    return absl::InvalidArgumentError(absl::StrCat(
        path, ": nothing to draw: give --item or define a live object (kind=... dataset=...) "
              "on the first line"));
  return out;
}

absl::StatusOr<std::vector<v1::InteractRequest>> ReadSteps(
    const std::string& path, const StepsOptions& o, const std::vector<v1::RenderItem>& fixed) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read steps file ", path));
  std::ostringstream script;
  script << in.rdbuf();
  return ParseSteps(script.str(), path, o, fixed);
}

}  // namespace clearflow::cli
