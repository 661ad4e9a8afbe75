// SplitSurface (Paper C): translate the request, run common/splitting on a session surface, store
// every node's piece, every cut curve and the exploded view as objects derived from the surface
// ("{object}/split/node_{id}", "/cut_{id}", "/exploded_{id}", "/exploded_cut_{id}"), replacing the
// objects of an earlier split of the same surface.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "common/io/vtp_writer.h"
#include "common/splitting/exploded_view.h"
#include "common/splitting/split_tree.h"
#include "common/splitting/split_visibility.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "server/service/clearflow_service.h"

namespace clearflow::server {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

constexpr double kMaxExplode = 100;

struct SplitRequest {
  splitting::SplitParams params;
  double explode = 1.0;
  int views = 26, width = 160, height = 120;
};

absl::StatusOr<SplitRequest> FromProto(const v1::SplitSurfaceRequest& r) {
  SplitRequest out;
  splitting::SplitParams& p = out.params;
  if (r.has_levels()) {
    if (r.levels() > uint32_t(splitting::kMaxLevels))
      return status::InvalidField("levels", absl::StrCat("must be in [0, ", splitting::kMaxLevels,
                                                         "] (unset = 3), got ", r.levels()));
    p.levels = int(r.levels());
  }
  switch (r.cuts()) {
    case v1::SPLIT_CUTS_UNSPECIFIED:
    case v1::SPLIT_CUTS_BOTH:
      break;
    case v1::SPLIT_CUTS_STREAMLINES:
      p.timelines = false;
      break;
    case v1::SPLIT_CUTS_TIMELINES:
      p.streamlines = false;
      break;
    default:
      return status::InvalidField(
          "cuts", absl::StrCat(int(r.cuts()), " is not one of STREAMLINES (1), TIMELINES (2), BOTH (3)"));
  }
  if (r.has_pivot()) {
    const Eigen::Vector3d pivot(r.pivot().x(), r.pivot().y(), r.pivot().z());
    if (!pivot.allFinite())
      return status::InvalidField(
          "pivot", absl::StrCat("must be finite, got (", pivot.x(), ", ", pivot.y(), ", ", pivot.z(), ")"));
    p.pivot = pivot;
  }
  if (r.has_min_complexity()) {
    if (!(std::isfinite(r.min_complexity()) && r.min_complexity() >= 0))
      return status::InvalidField("min_complexity",
                                  absl::StrCat("must be finite and >= 0, got ", r.min_complexity()));
    p.min_complexity = r.min_complexity();
  }
  if (r.has_explode()) {
    if (!(std::isfinite(r.explode()) && r.explode() >= 0 && r.explode() <= kMaxExplode))
      return status::InvalidField(
          "explode", absl::StrCat("must be in [0, ", kMaxExplode, "] (unset = 1), got ", r.explode()));
    out.explode = r.explode();
  }
  if (r.candidates() != 0) {
    if (r.candidates() < 2 || r.candidates() > 100000)
      return status::InvalidField("candidates",
                                  absl::StrCat("must be in [2, 100000] (0 = 64), got ", r.candidates()));
    p.candidates = int(r.candidates());
  }
  if (r.visibility_views() != 0) {
    if (r.visibility_views() > 1000)
      return status::InvalidField("visibility_views",
                                  absl::StrCat("must be in [1, 1000] (0 = 26), got ", r.visibility_views()));
    out.views = int(r.visibility_views());
  }
  for (const auto& [value, name, fallback] : {std::tuple{r.visibility_width(), "visibility_width", 160},
                                              std::tuple{r.visibility_height(), "visibility_height", 120}}) {
    if (value != 0 && (value < 8 || value > 4096))
      return status::InvalidField(name,
                                  absl::StrCat("must be in [8, 4096] (0 = ", fallback, "), got ", value));
  }
  if (r.visibility_width() != 0)
    out.width = int(r.visibility_width());
  if (r.visibility_height() != 0)
    out.height = int(r.visibility_height());
  return out;
}

// The exploded leaves as one surface (for a single item, or a live object): their points and
// triangles one after the other, the arrays they all have, and "node" (the leaf's id).
mesh::PolyData MergedLeaves(const splitting::ExplodedView& view) {
  mesh::PolyData out;
  if (view.leaves.empty()) return out;
  std::vector<const mesh::DataArray*> shared;
  for (const mesh::DataArray& a : view.leaves[0].point_data) {
    bool everywhere = true;
    for (const mesh::PolyData& leaf : view.leaves) {
      const mesh::DataArray* b = leaf.FindPointArray(a.name);
      everywhere = everywhere && b && b->components == a.components;
    }
    if (everywhere) shared.push_back(&a);
  }
  std::vector<mesh::DataArray> arrays;
  for (const mesh::DataArray* a : shared) arrays.push_back({a->name, a->components, {}});
  mesh::DataArray node{"node", 1, {}};
  for (size_t k = 0; k < view.leaves.size(); ++k) {
    const mesh::PolyData& leaf = view.leaves[k];
    const int64_t offset = out.NumPoints();
    out.points.insert(out.points.end(), leaf.points.begin(), leaf.points.end());
    for (const auto& t : leaf.triangles) out.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    for (size_t a = 0; a < shared.size(); ++a) {
      const mesh::DataArray* src = leaf.FindPointArray(shared[a]->name);
      arrays[a].values.insert(arrays[a].values.end(), src->values.begin(), src->values.end());
    }
    node.values.insert(node.values.end(), leaf.points.size(), float(view.leaf_nodes[k]));
  }
  out.point_data = std::move(arrays);
  out.point_data.push_back(std::move(node));
  return out;
}

void ToProto(const splitting::VisibilitySummary& s, v1::SplitVisibility* out) {
  out->set_visible_area_fraction(s.visible_area_fraction);
  out->set_depth_complexity_mean(s.depth_complexity_mean);
  out->set_depth_complexity_max(s.depth_complexity_max);
  out->set_coverage(s.coverage);
  out->set_views(uint32_t(s.views));
  out->set_width(uint32_t(s.width));
  out->set_height(uint32_t(s.height));
}

}  // namespace

grpc::Status ClearFlowServiceImpl::SplitSurface(grpc::ServerContext* context,
                                                const v1::SplitSurfaceRequest* request,
                                                v1::SplitSurfaceResponse* response) {
  return Serve(context, {"SplitSurface", SessionOfName(request->object()), ""}, response,
               [&](Call& call) { return HandleSplit(*request, *response, &call); });
}

absl::Status ClearFlowServiceImpl::HandleSplit(const v1::SplitSurfaceRequest& request,
                                               v1::SplitSurfaceResponse& response, Call* call) {
  const auto start = Clock::now();
  ASSIGN_OR_RETURN(const SplitRequest req, FromProto(request));
  ASSIGN_OR_RETURN(auto source, status::NameField(sessions_.GetObject(request.object()), "object"));
  RETURN_IF_ERROR(Stage(call, "split", 0, 0.7));
  absl::StatusOr<splitting::SplitTree> tree =
      splitting::SplitSurface(source->geometry, req.params, "object", ControlOf(call));
  if (!tree.ok()) {
    if (tree.status().code() == absl::StatusCode::kInvalidArgument)
      return status::NameField(tree.status(), "object");
    return tree.status();
  }
  RETURN_IF_ERROR(Stage(call, "explode", 0.7, 0.75));
  const auto explode_start = Clock::now();
  const splitting::ExplodedView view = splitting::ExplodeTree(*tree, req.explode);
  response.set_explode_seconds(SecondsSince(explode_start));

  if (!request.skip_visibility()) {
    RETURN_IF_ERROR(Stage(call, "visibility", 0.75, 0.95));
    const auto vis_start = Clock::now();
    const mesh::PolyData root = splitting::PieceToPolyData(tree->nodes[0].piece);
    ASSIGN_OR_RETURN(
        const splitting::VisibilitySummary before,
        splitting::MeasureVisibility({&root, 1}, req.views, req.width, req.height, ControlOf(call)));
    ASSIGN_OR_RETURN(
        const splitting::VisibilitySummary after,
        splitting::MeasureVisibility(view.leaves, req.views, req.width, req.height, ControlOf(call)));
    ToProto(before, response.mutable_before());
    ToProto(after, response.mutable_after());
    response.set_visibility_seconds(SecondsSince(vis_start));
  }

  RETURN_IF_ERROR(Stage(call, "store", 0.95, 1.0));
  // An earlier split of this surface leaves objects this one may not overwrite (more levels then):
  // they go first, so the session holds one consistent tree.
  const std::string prefix = source->name + "/split/";
  ASSIGN_OR_RETURN(auto listed, sessions_.ListObjects(std::string(SessionOfName(source->name))));
  for (const auto& object : listed)
    if (absl::StartsWith(object->name, prefix))
      RETURN_IF_ERROR(sessions_.DeleteObject(object->name));
  auto store = [&](const std::string& suffix, const char* kind, mesh::PolyData geometry,
                   std::string* bytes) -> absl::StatusOr<std::string> {
    if (bytes && !request.omit_geometry())
      *bytes = io::VtpBytes(geometry);
    return sessions_.AddDerivedObject(source->name, absl::StrCat("split/", suffix), kind, source->dataset,
                                      std::move(geometry), source->family);
  };
  std::vector<std::string> exploded_leaf(tree->nodes.size());
  for (size_t k = 0; k < view.leaf_nodes.size(); ++k) {
    const int id = view.leaf_nodes[k];
    ASSIGN_OR_RETURN(exploded_leaf[size_t(id)],
                     store(absl::StrCat("exploded_", id), "split_piece", view.leaves[k], nullptr));
    response.add_exploded(exploded_leaf[size_t(id)]);
  }
  ASSIGN_OR_RETURN(const std::string all,
                   store("exploded_all", "split_piece", MergedLeaves(view), nullptr));
  response.set_exploded_all(all);
  for (size_t k = 0; k < view.cuts.size(); ++k) {
    ASSIGN_OR_RETURN(std::string name, store(absl::StrCat("exploded_cut_", view.cut_nodes[k]), "cut_curve",
                                             view.cuts[k], nullptr));
    response.add_exploded(name);
    response.add_exploded_cut_nodes(uint32_t(view.cut_nodes[k]));
  }
  // The stages: the tree after 1, 2, ... levels of cuts, each exploded on its own.
  int deepest = 0;
  for (const splitting::SplitNode& node : tree->nodes)
    deepest = std::max(deepest, node.depth);
  for (int depth = 1; request.stages() && depth < deepest; ++depth) {
    const splitting::ExplodedView stage = splitting::ExplodeTree(*tree, req.explode, depth);
    v1::SplitStage* out = response.add_stages();
    out->set_depth(uint32_t(depth));
    for (size_t k = 0; k < stage.leaf_nodes.size(); ++k) {
      ASSIGN_OR_RETURN(std::string name, store(absl::StrCat("stage_", depth, "/piece_", stage.leaf_nodes[k]),
                                               "split_piece", stage.leaves[k], nullptr));
      out->add_pieces(name);
    }
    for (size_t k = 0; k < stage.cuts.size(); ++k) {
      ASSIGN_OR_RETURN(std::string name, store(absl::StrCat("stage_", depth, "/cut_", stage.cut_nodes[k]),
                                               "cut_curve", stage.cuts[k], nullptr));
      out->add_cuts(name);
    }
  }
  for (const splitting::SplitNode& node : tree->nodes) {
    v1::SplitNodeInfo* info = response.add_nodes();
    info->set_id(uint32_t(node.id));
    info->set_parent(node.parent);
    info->set_depth(uint32_t(node.depth));
    info->set_area(node.area);
    info->set_mean_complexity(node.mean_complexity);
    info->set_own_complexity(node.own_complexity);
    info->set_stop(splitting::StopReasonName(node.stop));
    info->set_triangles(node.piece.triangles.size());
    info->set_exploded(exploded_leaf[size_t(node.id)]);
    ASSIGN_OR_RETURN(std::string name, store(absl::StrCat("node_", node.id), "split_piece",
                                             splitting::PieceToPolyData(node.piece), info->mutable_vtp()));
    info->set_object(name);
    if (node.cut) {
      const splitting::CutCandidate& c = node.cut->candidate;
      v1::SplitCutInfo* cut = info->mutable_cut();
      cut->set_kind(splitting::CutKindName(c.kind));
      cut->set_value(c.value);
      cut->set_score(c.score);
      cut->set_mean_complexity(c.mean_complexity);
      cut->set_area_ratio(c.area_ratio);
      cut->set_length(c.length);
      ASSIGN_OR_RETURN(std::string cut_name,
                       store(absl::StrCat("cut_", node.id), "cut_curve",
                             splitting::CutCurvePolyData(*node.cut), cut->mutable_vtp()));
      cut->set_object(cut_name);
      for (int child : node.children)
        info->add_children(uint32_t(child));
    }
  }
  for (int leaf : tree->leaves)
    response.add_leaves(uint32_t(leaf));
  response.mutable_pivot()->set_x(tree->pivot.x());
  response.mutable_pivot()->set_y(tree->pivot.y());
  response.mutable_pivot()->set_z(tree->pivot.z());
  for (const splitting::PieceArray& a : tree->nodes[0].piece.arrays) {
    if (a.components != 1 || a.values.empty())
      continue;
    const auto [lo, hi] = std::minmax_element(a.values.begin(), a.values.end());
    v1::SplitArrayRange* range = response.add_array_ranges();
    range->set_name(a.name);
    range->set_min(*lo);
    range->set_max(*hi);
  }
  response.set_complexity_seconds(tree->complexity_seconds);
  response.set_search_seconds(tree->search_seconds);
  response.set_cut_seconds(tree->cut_seconds);
  response.set_candidates_scored(uint64_t(tree->candidates_scored));
  response.set_compute_seconds(SecondsSince(start));
  return absl::OkStatus();
}

}  // namespace clearflow::server
