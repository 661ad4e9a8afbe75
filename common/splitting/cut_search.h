// The best cut of a surface in its cut space (thesis ch. 4 sec. 2): the iso-lines of q (its
// streamlines) and of time (its time lines). A cut's score is the mean complexity along it
// (length-weighted, the complexity linear over each triangle) times the ratio of the two pieces'
// areas, smaller over larger: a cut through the most occluding points that leaves one piece almost
// as large as the parent would leave that piece as occluded as before, so it loses.
//
// Sampling (the cut space is continuous): per kind, `candidates` values evenly spaced strictly
// inside the array's range (the i-th at lo + (i + 1/2) / candidates of the range), then two rounds
// of 16 values each around the best so far, spanning one spacing on each side and shrinking 8x per
// round; the final spacing is range / (candidates x 64), finer than any front or particle spacing
// at the defaults. Every candidate is scored exactly (areas of the sub-level set of a linear
// function over each triangle, iso-line segments clipped per triangle), all candidates of a round
// in one pass over the triangles. Ties (scores equal to 1e-12 relative) go to the streamline, then
// to the smaller value.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/splitting/surface_piece.h"

namespace clearflow::splitting {

enum class CutKind { kStreamline, kTimeline };
const char* CutKindName(CutKind kind);  // "streamline", "timeline"
// The point array a kind of cut follows: "q" for streamlines, "time" for time lines.
const char* CutArrayName(CutKind kind);

struct CutCandidate {
  CutKind kind = CutKind::kStreamline;
  double value = 0;
  double score = 0;            // mean_complexity * area_ratio
  double mean_complexity = 0;  // along the iso-line
  double area_ratio = 0;       // smaller piece / larger piece
  double area_below = 0;       // where the array is < value
  double area_above = 0;
  double length = 0;  // of the iso-line
};

// Scores each of `values` (any order) as a cut along `array`; `complexity` has one value per point.
// Parallel over triangles (OpenMP).
std::vector<CutCandidate> ScoreCuts(const SurfacePiece& piece, CutKind kind,
                                    const std::vector<double>& complexity, const std::vector<double>& values,
                                    int threads = 0);

struct CutSearch {
  CutCandidate best;  // score 0 when no cut has a positive score
  int64_t candidates_scored = 0;
};
// The best cut over the kinds asked for (each must have its array, checked by the caller);
// `candidates` per kind in [2, 100000].
CutSearch FindBestCut(const SurfacePiece& piece, const std::vector<double>& complexity, bool streamlines,
                      bool timelines, int candidates, int threads = 0);

}  // namespace clearflow::splitting
