// Hierarchical splitting of a self-occluded parameterized surface (thesis ch. 4 sec. 2, ch. 5 sec.
// 3, Paper C): compute the surface's occlusion-complexity field (complexity.h), cut it along the
// best streamline or time line (cut_search.h) exactly (iso_cut.h), and repeat on each piece, which
// is again a stream surface with its q and time arrays, down to `levels`.
//
// Each piece's own split is chosen from the complexity field computed on that piece alone (the
// thesis: "each of the resulting surfaces is again a stream surface ... the whole process can be
// repeated"), about the same pivot for the whole tree (the camera's pivot point stays where the
// user put it). Removing geometry only removes crossings, so a piece's own field is at most the
// field it had inside its parent, point by point.
//
// A node stops (is a leaf) when it is at depth `levels`, when its own mean complexity is below
// min_complexity (it hides too little of itself to be worth cutting), or when no cut scores above 0
// (nothing in its cut space lies in front of anything: a flat or convex piece).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/mesh/poly_data.h"
#include "common/splitting/cut_search.h"
#include "common/splitting/iso_cut.h"
#include "common/splitting/surface_piece.h"
#include "common/status/operation_control.h"

namespace clearflow::splitting {

inline constexpr int kMaxLevels = 16;

struct SplitParams {
  int levels = 3;                        // depth of the tree, in [0, kMaxLevels]; 0 = the root alone
  bool streamlines = true;               // cut along iso-q lines
  bool timelines = true;                 // cut along iso-time lines
  std::optional<Eigen::Vector3d> pivot;  // default: the centre of the surface's bounding box
  double min_complexity = 0;             // >= 0; own mean complexity below this: not cut
  int candidates = 64;                   // first-round candidates per kind, [2, 100000]
  int threads = 0;                       // OpenMP threads, 0 = all

  // InvalidArgument naming the member and its limits.
  absl::Status Validate() const;
};

enum class StopReason { kSplit, kLevels, kMinComplexity, kNoPositiveScore };
const char* StopReasonName(StopReason r);  // "split", "levels", "min_complexity", "no_positive_score"

struct SplitCut {
  CutCandidate candidate;  // kind, value, score, mean complexity along it, area
                           // ratio, length
  // The cut curve (iso_cut.h): its points, bit for bit those both pieces have there, with the
  // surface's arrays, and its polylines.
  SurfacePiece curve_points;
  std::vector<std::vector<int64_t>> polylines;
};
// The cut curve as VTK polylines.
mesh::PolyData CutCurvePolyData(const SplitCut& cut);

struct SplitNode {
  int id = 0;
  int parent = -1;
  int depth = 0;
  double area = 0;
  // The area mean of the complexity this piece's points had in the surface it was cut from (the
  // root: its own field). The figure of the thesis's two-spheres argument: the points of an outer
  // layer, with the inner layers behind them, induce more occlusion.
  double mean_complexity = 0;
  // The area mean of the field computed on this piece alone: what its own cut was chosen from and
  // what min_complexity is compared with (<= mean_complexity).
  double own_complexity = 0;
  // Points, triangles and arrays: the surface's, plus "complexity" (its own field) and, below the
  // root, "parent_complexity" (the field of the surface it was cut from).
  SurfacePiece piece;
  std::optional<SplitCut> cut;          // inner nodes
  std::array<int, 2> children{-1, -1};  // {below, above} the cut value
  StopReason stop = StopReason::kSplit;
};

struct SplitTree {
  std::vector<SplitNode> nodes;  // breadth first: the root is 0, children follow their level
  std::vector<int> leaves;       // node ids, in id order
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  int64_t candidates_scored = 0;
  double complexity_seconds = 0;  // the complexity fields (ray queries)
  double search_seconds = 0;      // scoring the cut candidates
  double cut_seconds = 0;         // cutting the meshes
};

// InvalidArgument naming `field` (e.g. "object") when the surface has no triangles or no scalar
// point array "q" / "time" (the one a requested cut kind follows), a used point or a q / time value
// is not finite; the params' own errors name their member. CANCELLED between nodes when `control`
// says so; progress is reported per node.
absl::StatusOr<SplitTree> SplitSurface(const mesh::PolyData& surface, const SplitParams& params,
                                       std::string_view field = "surface",
                                       const OperationControl* control = nullptr);

}  // namespace clearflow::splitting
