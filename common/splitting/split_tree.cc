#include "common/splitting/split_tree.h"

#include <chrono>
#include <cmath>
#include <deque>

#include "absl/strings/str_cat.h"
#include "common/splitting/complexity.h"

namespace clearflow::splitting {

absl::Status SplitParams::Validate() const {
  if (levels < 0 || levels > kMaxLevels)
    return absl::InvalidArgumentError(absl::StrCat("levels must be in [0, ", kMaxLevels, "], got ", levels));
  if (!streamlines && !timelines)
    return absl::InvalidArgumentError("cuts must allow streamlines, timelines or both");
  if (pivot && !pivot->allFinite())
    return absl::InvalidArgumentError("pivot must be finite");
  if (!(min_complexity >= 0) || !std::isfinite(min_complexity))
    return absl::InvalidArgumentError(
        absl::StrCat("min_complexity must be finite and >= 0, got ", min_complexity));
  if (candidates < 2 || candidates > 100000)
    return absl::InvalidArgumentError(absl::StrCat("candidates must be in [2, 100000], got ", candidates));
  if (threads < 0)
    return absl::InvalidArgumentError("threads must be >= 0");
  return absl::OkStatus();
}

const char* StopReasonName(StopReason r) {
  switch (r) {
    case StopReason::kSplit:
      return "split";
    case StopReason::kLevels:
      return "levels";
    case StopReason::kMinComplexity:
      return "min_complexity";
    case StopReason::kNoPositiveScore:
      return "no_positive_score";
  }
  return "split";
}

mesh::PolyData CutCurvePolyData(const SplitCut& cut) {
  mesh::PolyData out = PieceToPolyData(cut.curve_points);
  for (const auto& line : cut.polylines)
    out.AddLine(line);
  return out;
}

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

absl::Status CheckParameterization(const SurfacePiece& piece, const SplitParams& params,
                                   std::string_view field) {
  for (const char* name : {"q", "time"}) {
    const bool needed = std::string_view(name) == "q" ? params.streamlines : params.timelines;
    if (!needed)
      continue;
    const int i = piece.Find(name);
    if (i < 0 || piece.arrays[size_t(i)].components != 1)
      return absl::InvalidArgumentError(
          absl::StrCat(std::string(field), " has no scalar point array '", name, "' (a ",
                       std::string_view(name) == "q" ? "streamline" : "time line",
                       " cut follows it: split a stream or path surface, or a mesh with q "
                       "and time)"));
    for (size_t p = 0; p < piece.arrays[size_t(i)].values.size(); ++p)
      if (!std::isfinite(piece.arrays[size_t(i)].values[p]))
        return absl::InvalidArgumentError(
            absl::StrCat(std::string(field), ": array '", name, "' is not finite at point ", p));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<SplitTree> SplitSurface(const mesh::PolyData& surface, const SplitParams& params,
                                       std::string_view field, const OperationControl* control) {
  if (absl::Status s = params.Validate(); !s.ok())
    return s;
  absl::StatusOr<SurfacePiece> root = PieceFromPolyData(surface, field);
  if (!root.ok())
    return root.status();
  if (absl::Status s = CheckParameterization(*root, params, field); !s.ok())
    return s;
  // Arrays this engine writes: a surface split before carries them; they are recomputed.
  for (const char* stale : {"complexity", "parent_complexity"}) {
    const int i = root->Find(stale);
    if (i >= 0)
      root->arrays.erase(root->arrays.begin() + i);
  }

  SplitTree tree;
  if (params.pivot) {
    tree.pivot = *params.pivot;
  } else {
    Eigen::Vector3d lo, hi;
    PieceBounds(*root, &lo, &hi);
    tree.pivot = 0.5 * (lo + hi);
  }
  tree.nodes.push_back(SplitNode{});
  tree.nodes[0].piece = std::move(*root);
  // Breadth first, so that ids follow the levels and a cancel leaves no half-made level.
  const double root_area = PieceArea(tree.nodes[0].piece);
  double area_done = 0;
  for (size_t id = 0; id < tree.nodes.size(); ++id) {
    if (IsCancelled(control))
      return CancelledDuring("split");
    SplitNode* node = &tree.nodes[id];
    node->id = int(id);
    node->area = PieceArea(node->piece);
    auto start = Clock::now();
    absl::StatusOr<std::vector<double>> own = ComputeComplexity(node->piece, tree.pivot, params.threads);
    if (!own.ok())
      return own.status();
    tree.complexity_seconds += Since(start);
    node->own_complexity = AreaMean(node->piece, *own);
    if (id == 0)
      node->mean_complexity = node->own_complexity;
    node->piece.SetArray("complexity", 1).values = std::move(*own);
    if (node->depth >= params.levels) {
      node->stop = StopReason::kLevels;
    } else if (node->own_complexity < params.min_complexity) {
      node->stop = StopReason::kMinComplexity;
    } else {
      start = Clock::now();
      const CutSearch search =
          FindBestCut(node->piece, node->piece.arrays[size_t(node->piece.Find("complexity"))].values,
                      params.streamlines, params.timelines, params.candidates, params.threads);
      tree.search_seconds += Since(start);
      tree.candidates_scored += search.candidates_scored;
      if (!(search.best.score > 0)) {
        node->stop = StopReason::kNoPositiveScore;
      } else {
        start = Clock::now();
        absl::StatusOr<IsoCut> cut =
            CutAlongIsoLine(node->piece, CutArrayName(search.best.kind), search.best.value);
        if (!cut.ok())
          return cut.status();
        tree.cut_seconds += Since(start);
        node->cut = SplitCut{search.best, std::move(cut->curve_points), std::move(cut->polylines)};
        const int depth = node->depth;
        SurfacePiece* sides[2] = {&cut->below, &cut->above};
        for (int k = 0; k < 2; ++k) {
          SplitNode child;
          child.parent = int(id);
          child.depth = depth + 1;
          child.piece = std::move(*sides[k]);
          // What this piece's points had in the surface it was cut from.
          if (const int old = child.piece.Find("parent_complexity"); old >= 0)
            child.piece.arrays.erase(child.piece.arrays.begin() + old);
          const int c = child.piece.Find("complexity");
          child.mean_complexity = AreaMean(child.piece, child.piece.arrays[size_t(c)].values);
          child.piece.arrays[size_t(c)].name = "parent_complexity";
          tree.nodes[id].children[size_t(k)] = int(tree.nodes.size());
          tree.nodes.push_back(std::move(child));
        }
        node = &tree.nodes[id];  // push_back may have moved it
      }
    }
    if (node->stop != StopReason::kSplit)
      area_done += node->area;
    ReportProgress(control, root_area > 0 ? area_done / root_area : 1.0, "split");
  }
  for (const SplitNode& n : tree.nodes)
    if (n.children[0] < 0)
      tree.leaves.push_back(n.id);
  return tree;
}

}  // namespace clearflow::splitting
