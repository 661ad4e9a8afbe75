// split: hierarchical splitting of a self-occluded session surface (SplitSurface, Paper C): the
// splitting tree, its cuts and the exploded view with the before/after visibility figures;
// --out-dir writes every piece and cut (.vtp), tree.json and the pictures of each stage.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "client/cpp/cli/cli_context.h"
#include "client/cpp/cli/seeds_csv.h"
#include "common/status/status_macros.h"

namespace clearflow::cli {
namespace {

struct SplitOptions {
  std::string object;
  std::string session;
  std::optional<uint32_t> levels;
  std::string cuts = "both";
  std::string pivot;
  std::optional<double> min_complexity;
  std::optional<double> explode;
  uint32_t candidates = 0;
  uint32_t views = 0;
  bool no_visibility = false;
  std::string out_dir;
  std::string color_by = "time";
  uint32_t width = 1024, height = 768;
};

// The cut colours of Figs. 5.5-5.6, in the order the cuts were made (then round again).
constexpr double kCutColors[][3] = {{0.10, 0.75, 0.25}, {0.05, 0.80, 0.90}, {0.60, 0.25, 0.80}, {0.95, 0.55, 0.05},
                                    {0.90, 0.15, 0.45}, {0.95, 0.90, 0.15}, {0.35, 0.45, 0.95}, {0.55, 0.35, 0.20}};
const char* const kCutColorNames[] = {"green", "cyan", "purple", "orange", "magenta", "yellow", "blue", "brown"};

json VisibilityJson(const v1::SplitVisibility& v) {
  return {{"visible_area_fraction", v.visible_area_fraction()},
          {"depth_complexity_mean", v.depth_complexity_mean()},
          {"depth_complexity_max", v.depth_complexity_max()},
          {"coverage", v.coverage()},
          {"views", v.views()},
          {"width", v.width()},
          {"height", v.height()}};
}

// The colour index of each node's cut: the order the cuts were made in.
std::map<uint32_t, int> CutOrder(const v1::SplitSurfaceResponse& r) {
  std::map<uint32_t, int> order;
  for (const v1::SplitNodeInfo& n : r.nodes())
    if (n.has_cut()) order.emplace(n.id(), int(order.size()));
  return order;
}

json TreeJson(const v1::SplitSurfaceResponse& r, bool with_visibility) {
  json nodes = json::array();
  const std::map<uint32_t, int> order = CutOrder(r);
  for (const v1::SplitNodeInfo& n : r.nodes()) {
    json cut = nullptr;
    if (n.has_cut()) {
      cut = {{"kind", n.cut().kind()},
             {"value", n.cut().value()},
             {"score", n.cut().score()},
             {"object", n.cut().object()},
             {"mean_complexity", n.cut().mean_complexity()},
             {"area_ratio", n.cut().area_ratio()},
             {"length", n.cut().length()},
             {"color", kCutColorNames[order.at(n.id()) % 8]}};
    }
    nodes.push_back({{"id", n.id()},
                     {"parent", n.parent() < 0 ? json(nullptr) : json(n.parent())},
                     {"depth", n.depth()},
                     {"area", n.area()},
                     {"mean_complexity", n.mean_complexity()},
                     {"own_complexity", n.own_complexity()},
                     {"object", n.object()},
                     {"cut", cut},
                     {"children", json(std::vector<uint32_t>(n.children().begin(), n.children().end()))},
                     {"stop", n.stop()},
                     {"triangles", n.triangles()},
                     {"exploded", n.exploded().empty() ? json(nullptr) : json(n.exploded())}});
  }
  json out{{"nodes", nodes},
           {"leaves", std::vector<uint32_t>(r.leaves().begin(), r.leaves().end())},
           {"exploded", std::vector<std::string>(r.exploded().begin(), r.exploded().end())},
           {"exploded_all", r.exploded_all()},
           {"pivot", {r.pivot().x(), r.pivot().y(), r.pivot().z()}},
           {"seconds", r.compute_seconds()},
           {"stage_seconds",
            {{"complexity", r.complexity_seconds()},
             {"search", r.search_seconds()},
             {"cut", r.cut_seconds()},
             {"explode", r.explode_seconds()},
             {"visibility", r.visibility_seconds()}}},
           {"candidates_scored", r.candidates_scored()}};
  out["visibility"] = with_visibility ? json{{"before", VisibilityJson(r.before())}, {"after", VisibilityJson(r.after())}}
                                      : json(nullptr);
  return out;
}

// A scene of pieces coloured by an array and cut curves as tubes in their own colours.
absl::Status RenderScene(CliContext& c, const std::string& session, const std::vector<std::string>& pieces,
                         const std::vector<std::pair<std::string, int>>& cuts, const std::string& color_by,
                         const v1::SplitSurfaceResponse& r, const SplitOptions& o, const std::string& path) {
  v1::RenderRequest request;
  request.set_session(session);
  for (size_t k = 0; k < pieces.size(); ++k) {
    v1::RenderItem* item = request.add_items();
    item->set_object(pieces[k]);
    item->set_color_by(color_by);
    item->set_color_map("YlGnBu");
    item->set_legend(k == 0);
    for (const v1::SplitArrayRange& range : r.array_ranges())
      if (range.name() == color_by && range.max() > range.min()) {
        item->add_range(range.min());
        item->add_range(range.max());
      }
  }
  for (const auto& [object, index] : cuts) {
    v1::RenderItem* item = request.add_items();
    item->set_object(object);
    item->set_line_style(v1::LINE_STYLE_TUBE);
    for (double channel : kCutColors[index % 8]) item->add_color(channel);
  }
  request.mutable_camera()->set_azimuth_deg(35);
  request.mutable_camera()->set_elevation_deg(30);
  request.set_width(o.width);
  request.set_height(o.height);
  auto rendered = c.Client().Render(request);
  if (!rendered.ok())
    return absl::Status(rendered.status().code(), absl::StrCat(path, ": ", rendered.status().message()));
  return WriteFile(path, rendered->png());
}


absl::Status WriteOutDir(CliContext& c, const SplitOptions& o, const v1::SplitSurfaceResponse& r, const json& tree) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) return absl::InvalidArgumentError(absl::StrCat("--out-dir ", o.out_dir, ": ", ec.message()));
  const fs::path dir(o.out_dir);
  for (const v1::SplitNodeInfo& n : r.nodes()) {
    RETURN_IF_ERROR(WriteFile((dir / absl::StrCat("node_", n.id(), ".vtp")).string(), n.vtp()));
    if (n.has_cut())
      RETURN_IF_ERROR(WriteFile((dir / absl::StrCat("cut_", n.id(), ".vtp")).string(), n.cut().vtp()));
  }
  std::vector<std::string> fetched(r.exploded().begin(), r.exploded().end());
  if (!r.exploded_all().empty()) fetched.push_back(r.exploded_all());
  for (const std::string& name : fetched) {
    auto bytes = c.Client().GetObjectGeometry(name);
    if (!bytes.ok()) return bytes.status();
    const std::string file = name.substr(name.rfind('/') + 1) + ".vtp";
    RETURN_IF_ERROR(WriteFile((dir / file).string(), *bytes));
  }
  std::ofstream(dir / "tree.json") << tree.dump(2) << "\n";
  // Pictures: the surface with its first cut, each stage apart, and the whole exploded view.
  const std::map<uint32_t, int> order = CutOrder(r);
  std::vector<std::pair<std::string, int>> root_cut;
  if (!r.nodes().empty() && r.nodes(0).has_cut()) root_cut.push_back({r.nodes(0).cut().object(), 0});
  if (!r.nodes().empty())
    RETURN_IF_ERROR(RenderScene(c, o.session, {r.nodes(0).object()}, root_cut, o.color_by, r, o,
                                    (dir / "stage_0.png").string()));
  for (const v1::SplitStage& s : r.stages()) {
    std::vector<std::pair<std::string, int>> cuts;
    for (const std::string& cut : s.cuts()) {
      const uint32_t node = uint32_t(std::stoul(cut.substr(cut.rfind('_') + 1)));
      cuts.push_back({cut, order.at(node)});
    }
    RETURN_IF_ERROR(RenderScene(c, o.session, {s.pieces().begin(), s.pieces().end()}, cuts, o.color_by, r, o,
                                    (dir / absl::StrCat("stage_", s.depth(), ".png")).string()));
  }
  std::vector<std::string> pieces(r.exploded().begin(), r.exploded().begin() + r.leaves_size());
  std::vector<std::pair<std::string, int>> cuts;
  for (int k = r.leaves_size(); k < r.exploded_size(); ++k)
    cuts.push_back({r.exploded(k), order.at(r.exploded_cut_nodes(k - r.leaves_size()))});
  int deepest = 0;
  for (const v1::SplitNodeInfo& n : r.nodes()) deepest = std::max(deepest, int(n.depth()));
  RETURN_IF_ERROR(RenderScene(c, o.session, pieces, cuts, o.color_by, r, o, (dir / "exploded.png").string()));
  if (deepest > 0)
    RETURN_IF_ERROR(
        RenderScene(c, o.session, pieces, cuts, o.color_by, r, o, (dir / absl::StrCat("stage_", deepest, ".png")).string()));
  return absl::OkStatus();
}

int RunSplit(CliContext& c, const SplitOptions& o) {
  if (!absl::StartsWith(o.object, o.session + "/"))
    return Fail(absl::InvalidArgumentError(absl::StrCat("object '", o.object, "' is not in --session ", o.session)));
  v1::SplitSurfaceRequest request;
  request.set_object(o.object);
  if (o.levels) request.set_levels(*o.levels);
  if (o.cuts == "streamlines") {
    request.set_cuts(v1::SPLIT_CUTS_STREAMLINES);
  } else if (o.cuts == "timelines") {
    request.set_cuts(v1::SPLIT_CUTS_TIMELINES);
  } else if (o.cuts == "both") {
    request.set_cuts(v1::SPLIT_CUTS_BOTH);
  } else {
    return Fail(absl::InvalidArgumentError(
        absl::StrCat("--cuts '", o.cuts, "' is not one of streamlines, timelines, both")));
  }
  if (!o.pivot.empty()) {
    auto pivot = ParsePoint(o.pivot, "--pivot");
    if (!pivot.ok()) return Fail(pivot.status());
    *request.mutable_pivot() = *pivot;
  }
  if (o.min_complexity) request.set_min_complexity(*o.min_complexity);
  if (o.explode) request.set_explode(*o.explode);
  request.set_candidates(o.candidates);
  request.set_visibility_views(o.views);
  request.set_skip_visibility(o.no_visibility);
  request.set_omit_geometry(o.out_dir.empty());
  request.set_stages(!o.out_dir.empty());
  auto r = c.Client().SplitSurface(request);
  if (!r.ok()) return Fail(r.status());
  const json tree = TreeJson(*r, !o.no_visibility);
  if (!o.out_dir.empty())
    if (absl::Status s = WriteOutDir(c, o, *r, tree); !s.ok()) return Fail(s);
  if (c.json_output) {
    std::cout << tree.dump(2) << "\n";
    return 0;
  }
  std::cout << "split " << o.object << ": " << r->nodes_size() << " nodes, " << r->leaves_size() << " leaves in "
            << r->compute_seconds() << " s\n";
  for (const v1::SplitNodeInfo& n : r->nodes()) {
    std::cout << std::string(2 * n.depth(), ' ') << "node " << n.id() << ": area " << n.area() << ", complexity "
              << n.mean_complexity() << " (alone " << n.own_complexity() << ")";
    if (n.has_cut())
      std::cout << ", cut along the " << n.cut().kind() << " " << n.cut().value() << " (score " << n.cut().score()
                << ")";
    else
      std::cout << ", leaf (" << n.stop() << ")";
    std::cout << "\n";
  }
  if (!o.no_visibility)
    std::cout << "visible area " << r->before().visible_area_fraction() << " -> " << r->after().visible_area_fraction()
              << ", depth complexity " << r->before().depth_complexity_mean() << " -> "
              << r->after().depth_complexity_mean() << " (" << r->before().views() << " views)\n";
  return 0;
}

}  // namespace

void AddSplitVerbs(CLI::App& app, CliContext& c, std::vector<Verb>& verbs) {
  auto o = std::make_shared<SplitOptions>();
  auto* command = app.add_subcommand(
      "split",
      "split a self-occluded surface along its own streamlines and time lines where it is most occluded, "
      "recursively (Paper C): the splitting tree, the cuts, an exploded view and the visibility before/after");
  command->add_option("object", o->object, "the surface, with q and time arrays (sessions/ID/objects/N)")->required();
  command->add_option("--session", o->session, "the session the object lives in (sessions/ID)")->required();
  command->add_option("--levels", o->levels, "depth of the splitting tree, 0..16 (default 3)");
  command->add_option("--cuts", o->cuts, "cut along streamlines, timelines or both (default both)");
  command->add_option("--pivot", o->pivot, "X,Y,Z: the camera's pivot point (default: the object's box centre)");
  command->add_option("--min-complexity", o->min_complexity,
                      "a piece whose own mean complexity is below this is not cut (default 0: any piece with a cut of positive score)");
  command->add_option("--explode", o->explode,
                      "how far the exploded view moves the pieces apart: 1 = the two sides of each cut just "
                      "clear of each other, 0 = in place (default 1, at most 100)");
  command->add_option("--candidates", o->candidates, "first-round cut candidates per kind (default 64)");
  command->add_option("--views", o->views, "views of the before/after visibility figures (default 26)");
  command->add_flag("--no-visibility", o->no_visibility, "skip the before/after visibility figures");
  command->add_option("--color-by", o->color_by, "the array the pictures colour the pieces by (default time)");
  command->add_option("--width", o->width, "width of the pictures in pixels (default 1024)");
  command->add_option("--height", o->height, "height of the pictures in pixels (default 768)");
  command->add_option("--out-dir", o->out_dir,
                      "write node_ID.vtp, cut_ID.vtp, exploded_*.vtp (exploded_all.vtp: the leaves apart in one "
                      "surface, array node), tree.json and the pictures stage_K.png "
                      "(the tree after K levels of cuts, pieces apart) and exploded.png");
  AddJsonFlag(command, c);
  verbs.push_back({command, [&c, o] { return RunSplit(c, *o); }});
}

}  // namespace clearflow::cli
