// The exploded view of a splitting tree (Figs. 5.5-5.6 show the pieces apart): every leaf is moved
// so that no two leaves overlap, along directions chosen per cut, bottom up. At an inner node the
// two subtrees (already exploded within themselves) are pushed apart along the one of 14 directions
// (the centroid difference of the two sides, the 3 axes, 6 face and 4 body diagonals) along which
// the least movement separates their extents, by half the overlap plus a gap each, times `explode`:
// with explode >= 1 the projections of the two subtrees on that direction are disjoint, so no leaf
// of one overlaps a leaf of the other; 0 leaves everything in place, 2 moves twice as far.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/mesh/poly_data.h"
#include "common/splitting/split_tree.h"

namespace clearflow::splitting {

// The gap between the two sides of a cut at explode = 1, as a fraction of the root's diagonal.
inline constexpr double kExplodeGap = 0.05;

struct ExplodedView {
  std::vector<Eigen::Vector3d> offsets;  // per node: where its subtree moved (leaves: in full)
  std::vector<int> leaf_nodes;           // the pieces shown: the tree's leaves, or the cut-off nodes
  std::vector<mesh::PolyData> leaves;    // per leaf_nodes entry: the piece moved
  // Per inner node (in node order): its cut curve drawn on each side of the cut, each point moved
  // with the leaf it lies on, polylines broken where neighbouring points went apart.
  std::vector<int> cut_nodes;
  std::vector<mesh::PolyData> cuts;
};

// `explode` finite and >= 0 (the caller checks). With max_depth, the tree as it stood after that
// many levels of cuts (nodes at that depth shown whole, deeper cuts left out): the stages of
// Figs. 5.5-5.6.
ExplodedView ExplodeTree(const SplitTree& tree, double explode, int max_depth = kMaxLevels);

}  // namespace clearflow::splitting
