#include "common/splitting/exploded_view.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>

namespace clearflow::splitting {
namespace {

// The fixed directions: 3 axes, 6 face diagonals, 4 body diagonals (one of each +- pair).
std::vector<Eigen::Vector3d> FixedDirections() {
  std::vector<Eigen::Vector3d> d = {{1, 0, 0},  {0, 1, 0},  {0, 0, 1}, {1, 1, 0},  {1, -1, 0},
                                    {1, 0, 1},  {1, 0, -1}, {0, 1, 1}, {0, 1, -1}, {1, 1, 1},
                                    {1, 1, -1}, {1, -1, 1}, {-1, 1, 1}};
  for (Eigen::Vector3d& v : d)
    v.normalize();
  return d;
}

struct Extent {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  void Add(double x) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
};

Extent LeafExtent(const SurfacePiece& piece, const Eigen::Vector3d& d) {
  Extent e;
  for (const Eigen::Vector3d& p : piece.points)
    e.Add(p.dot(d));
  return e;
}

// Exact position -> the leaves that have a point there.
struct PositionKey {
  double x, y, z;
  bool operator==(const PositionKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PositionHash {
  size_t operator()(const PositionKey& k) const {
    uint64_t h = 1469598103934665603ull;
    for (double v : {k.x, k.y, k.z}) {
      uint64_t b;
      std::memcpy(&b, &v, sizeof b);
      h = (h ^ b) * 1099511628211ull;
    }
    return size_t(h);
  }
};

bool InSubtree(const SplitTree& tree, int node, int root) {
  for (int n = node; n >= 0; n = tree.nodes[size_t(n)].parent)
    if (n == root)
      return true;
  return false;
}

}  // namespace

ExplodedView ExplodeTree(const SplitTree& tree, double explode, int max_depth) {
  const size_t n = tree.nodes.size();
  ExplodedView out;
  out.offsets.assign(n, Eigen::Vector3d::Zero());
  if (n == 0)
    return out;
  const std::vector<Eigen::Vector3d> fixed = FixedDirections();
  Eigen::Vector3d lo, hi;
  PieceBounds(tree.nodes[0].piece, &lo, &hi);
  const double gap = kExplodeGap * (hi - lo).norm();

  // Per leaf: its extent along each fixed direction (unmoved), and its offset relative to the
  // subtree being processed; per node: the leaves below it.
  std::vector<std::vector<Extent>> leaf_extent(n);
  std::vector<Eigen::Vector3d> rel(n, Eigen::Vector3d::Zero());
  std::vector<std::vector<int>> below(n);
  std::vector<Eigen::Vector3d> local(n, Eigen::Vector3d::Zero());  // shift relative to the parent
  for (size_t i = n; i-- > 0;) {
    const SplitNode& node = tree.nodes[i];
    if (node.children[0] < 0 || node.depth >= max_depth) {
      below[i] = {int(i)};
      for (const Eigen::Vector3d& d : fixed)
        leaf_extent[i].push_back(LeafExtent(node.piece, d));
      continue;
    }
    const int a = node.children[0], b = node.children[1];
    below[i] = below[size_t(a)];
    below[i].insert(below[i].end(), below[size_t(b)].begin(), below[size_t(b)].end());
    if (!(explode > 0))
      continue;
    // Candidate directions: the centroid difference first (preferred on ties), then the fixed.
    std::vector<Eigen::Vector3d> dirs;
    const Eigen::Vector3d diff =
        AreaCentroid(tree.nodes[size_t(a)].piece) - AreaCentroid(tree.nodes[size_t(b)].piece);
    if (diff.norm() > 1e-9 * (hi - lo).norm())
      dirs.push_back(diff.normalized());
    dirs.insert(dirs.end(), fixed.begin(), fixed.end());
    const size_t first_fixed = dirs.size() - fixed.size();
    double best_move = HUGE_VAL;
    Eigen::Vector3d best_dir = fixed[0];
    for (size_t k = 0; k < dirs.size(); ++k) {
      const Eigen::Vector3d& d = dirs[k];
      Extent ea, eb;
      for (int side = 0; side < 2; ++side)
        for (int leaf : below[size_t(side == 0 ? a : b)]) {
          const Extent e = k >= first_fixed ? leaf_extent[size_t(leaf)][k - first_fixed]
                                            : LeafExtent(tree.nodes[size_t(leaf)].piece, d);
          const double r = rel[size_t(leaf)].dot(d);
          (side == 0 ? ea : eb).Add(e.lo + r);
          (side == 0 ? ea : eb).Add(e.hi + r);
        }
      // a to the + side of d (sign +1) or to the - side: what separates them, plus the gap.
      for (double sign : {1.0, -1.0}) {
        const double overlap = sign > 0 ? eb.hi - ea.lo : ea.hi - eb.lo;
        const double move = std::max(0.0, overlap + gap);
        if (move < best_move) {
          best_move = move;
          best_dir = sign * d;
        }
      }
    }
    const Eigen::Vector3d shift = 0.5 * explode * best_move * best_dir;
    local[size_t(a)] = shift;
    local[size_t(b)] = -shift;
    for (int leaf : below[size_t(a)])
      rel[size_t(leaf)] += shift;
    for (int leaf : below[size_t(b)])
      rel[size_t(leaf)] -= shift;
  }
  for (size_t i = 1; i < n; ++i)
    out.offsets[i] = out.offsets[size_t(tree.nodes[i].parent)] + local[i];

  std::unordered_map<PositionKey, std::vector<int>, PositionHash> where;
  for (const SplitNode& node : tree.nodes)
    if (node.depth <= max_depth && (node.children[0] < 0 || node.depth == max_depth))
      out.leaf_nodes.push_back(node.id);
  for (int leaf : out.leaf_nodes) {
    mesh::PolyData moved = PieceToPolyData(tree.nodes[size_t(leaf)].piece);
    const Eigen::Vector3f o = out.offsets[size_t(leaf)].cast<float>();
    for (math::Vec3f& p : moved.points)
      p += o;
    out.leaves.push_back(std::move(moved));
    for (const Eigen::Vector3d& p : tree.nodes[size_t(leaf)].piece.points)
      where[{p.x(), p.y(), p.z()}].push_back(leaf);
  }
  for (const SplitNode& node : tree.nodes) {
    if (!node.cut || node.depth >= max_depth)
      continue;
    const SplitCut& cut = *node.cut;
    mesh::PolyData curves;
    for (const PieceArray& a : cut.curve_points.arrays)
      curves.point_data.push_back({a.name, a.components, {}});
    for (int side = 0; side < 2; ++side) {
      const int child = node.children[size_t(side)];
      // Each curve point moves with a leaf of this side that has it.
      std::vector<Eigen::Vector3d> offset(cut.curve_points.points.size(), out.offsets[size_t(child)]);
      for (size_t p = 0; p < offset.size(); ++p) {
        const Eigen::Vector3d& x = cut.curve_points.points[p];
        auto it = where.find({x.x(), x.y(), x.z()});
        if (it == where.end())
          continue;
        for (int leaf : it->second)
          if (InSubtree(tree, leaf, child)) {
            offset[p] = out.offsets[size_t(leaf)];
            break;
          }
      }
      for (const auto& line : cut.polylines) {
        std::vector<int64_t> run;
        auto flush = [&] {
          if (run.size() >= 2)
            curves.AddLine(run);
          run.clear();
        };
        for (size_t j = 0; j < line.size(); ++j) {
          const size_t p = size_t(line[j]);
          if (j > 0 && offset[p] != offset[size_t(line[j - 1])]) {
            // Neighbours on different leaves went apart: the curve breaks here.
            flush();
          }
          const int64_t id = int64_t(curves.points.size());
          curves.points.push_back((cut.curve_points.points[p] + offset[p]).cast<float>());
          for (size_t k = 0; k < cut.curve_points.arrays.size(); ++k) {
            const PieceArray& a = cut.curve_points.arrays[k];
            for (int c = 0; c < a.components; ++c)
              curves.point_data[k].values.push_back(float(a.values[p * size_t(a.components) + size_t(c)]));
          }
          run.push_back(id);
        }
        flush();
      }
    }
    out.cut_nodes.push_back(node.id);
    out.cuts.push_back(std::move(curves));
  }
  return out;
}

}  // namespace clearflow::splitting
