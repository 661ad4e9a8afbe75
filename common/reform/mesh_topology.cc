#include "common/reform/mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include <Eigen/Geometry>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "common/status/status_macros.h"

namespace clearflow::reform {
namespace {

class UnionFind {
 public:
  explicit UnionFind(int64_t n) : parent_(size_t(n)) {
    std::iota(parent_.begin(), parent_.end(), int64_t{0});
  }
  int64_t Find(int64_t a) {
    while (parent_[size_t(a)] != a) {
      parent_[size_t(a)] = parent_[size_t(parent_[size_t(a)])];  // path halving
      a = parent_[size_t(a)];
    }
    return a;
  }
  void Unite(int64_t a, int64_t b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent_[size_t(std::max(a, b))] = std::min(a, b);
  }

 private:
  std::vector<int64_t> parent_;
};

// One directed edge tri[k] -> tri[k + 1] of triangle t, keyed by its undirected vertex pair.
struct HalfEdge {
  int64_t lo, hi;  // the vertex pair, lo < hi
  int64_t t;
  int k;
  bool Forward(const mesh::PolyData& s) const { return s.triangles[size_t(t)][size_t(k)] == lo; }
};

std::string EdgeName(const HalfEdge& h) { return absl::StrCat("(", h.lo, ", ", h.hi, ")"); }

absl::Status CheckIndices(const mesh::PolyData& surface) {
  const int64_t n = surface.NumPoints();
  if (surface.triangles.empty()) return absl::InvalidArgumentError("surface has no triangles");
  for (size_t t = 0; t < surface.triangles.size(); ++t) {
    const auto& tri = surface.triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[size_t(k)] < 0 || tri[size_t(k)] >= n)
        return absl::InvalidArgumentError(absl::StrCat("surface triangle ", t, " has vertex index ",
                                                       tri[size_t(k)], " outside [0, ", n, ")"));
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      return absl::InvalidArgumentError(absl::StrCat("surface triangle ", t, " repeats a vertex (",
                                                     tri[0], ", ", tri[1], ", ", tri[2], ")"));
  }
  return absl::OkStatus();
}

// Half-edges grouped by their undirected edge: a counting sort by the lower vertex, then a small
// sort within each vertex's bucket (a few entries), which beats one sort of all 3F by far.
std::vector<HalfEdge> SortedHalfEdges(const mesh::PolyData& surface) {
  std::vector<int64_t> start(surface.points.size() + 1, 0);
  for (const auto& tri : surface.triangles)
    for (int k = 0; k < 3; ++k)
      ++start[size_t(std::min(tri[size_t(k)], tri[size_t((k + 1) % 3)])) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<HalfEdge> edges(surface.triangles.size() * 3);
  std::vector<int64_t> fill(start.begin(), start.end() - 1);
  for (size_t t = 0; t < surface.triangles.size(); ++t) {
    const auto& tri = surface.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int64_t a = tri[size_t(k)], b = tri[size_t((k + 1) % 3)];
      edges[size_t(fill[size_t(std::min(a, b))]++)] = {std::min(a, b), std::max(a, b), int64_t(t),
                                                       k};
    }
  }
  for (size_t v = 0; v + 1 < start.size(); ++v)
    std::sort(edges.begin() + start[v], edges.begin() + start[v + 1],
              [](const HalfEdge& a, const HalfEdge& b) {
                return std::tie(a.hi, a.t, a.k) < std::tie(b.hi, b.t, b.k);
              });
  return edges;
}

// Counts edges, collects the boundary half-edges and joins the corners of each vertex that
// meet across an interior edge, so that the corners of one fan end up in one set.
absl::Status WalkEdges(const mesh::PolyData& surface, const std::vector<HalfEdge>& edges,
                       UnionFind& corners, std::vector<HalfEdge>& boundary, int64_t& num_edges) {
  num_edges = 0;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i + 1;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    ++num_edges;
    if (j - i > 2)
      return absl::InvalidArgumentError(absl::StrCat("surface edge ", EdgeName(edges[i]),
                                                     " is non-manifold: ", j - i,
                                                     " triangles share it (at most 2)"));
    if (j - i == 1) {
      boundary.push_back(edges[i]);
    } else {
      const HalfEdge &a = edges[i], &b = edges[i + 1];
      if (a.Forward(surface) == b.Forward(surface))
        return absl::InvalidArgumentError(
            absl::StrCat("surface triangles ", a.t, " and ", b.t, " traverse edge ", EdgeName(a),
                         " in the same direction: inconsistent orientation"));
      // Corner k of a holds the edge's first vertex and k+1 its second; b runs the other way.
      corners.Unite(3 * a.t + a.k, 3 * b.t + (b.k + 1) % 3);
      corners.Unite(3 * a.t + (a.k + 1) % 3, 3 * b.t + b.k);
    }
    i = j;
  }
  return absl::OkStatus();
}

absl::Status CheckFans(const mesh::PolyData& surface, UnionFind& corners) {
  std::vector<int64_t> fan(surface.points.size(), -1);
  for (size_t t = 0; t < surface.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int64_t v = surface.triangles[t][size_t(k)];
      const int64_t root = corners.Find(int64_t(3 * t) + k);
      if (fan[size_t(v)] < 0) {
        fan[size_t(v)] = root;
      } else if (fan[size_t(v)] != root) {
        return absl::InvalidArgumentError(
            absl::StrCat("surface vertex ", v,
                         " is non-manifold: its triangles form more than one fan (a bow tie)"));
      }
    }
  }
  return absl::OkStatus();
}

absl::Status CheckConnected(const mesh::PolyData& surface, const std::vector<int64_t>& used) {
  UnionFind vertices(surface.NumPoints());
  for (const auto& tri : surface.triangles) {
    vertices.Unite(tri[0], tri[1]);
    vertices.Unite(tri[0], tri[2]);
  }
  int64_t components = 0;
  for (int64_t v : used) components += vertices.Find(v) == v ? 1 : 0;
  if (components > 1)
    return absl::InvalidArgumentError(
        absl::StrCat("surface has ", components, " connected components; reformation needs one"));
  return absl::OkStatus();
}

// Boundary loops, each as its points in order. With manifold fans every boundary point has
// exactly one outgoing boundary half-edge, so the loops are the cycles of `next`.
std::vector<std::vector<int64_t>> BoundaryLoops(const mesh::PolyData& surface,
                                                const std::vector<HalfEdge>& boundary) {
  std::vector<int64_t> next(surface.points.size(), -1);
  for (const HalfEdge& h : boundary) {
    const auto& tri = surface.triangles[size_t(h.t)];
    next[size_t(tri[size_t(h.k)])] = tri[size_t((h.k + 1) % 3)];
  }
  std::vector<std::vector<int64_t>> loops;
  std::vector<char> seen(surface.points.size(), 0);
  for (const HalfEdge& h : boundary) {
    const int64_t start = surface.triangles[size_t(h.t)][size_t(h.k)];
    if (seen[size_t(start)]) continue;
    loops.emplace_back();
    for (int64_t v = start; v >= 0 && !seen[size_t(v)]; v = next[size_t(v)]) {
      seen[size_t(v)] = 1;
      loops.back().push_back(v);
    }
  }
  return loops;
}

}  // namespace

namespace internal {

FlatTriangle FlattenTriangle(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                             const Eigen::Vector3d& p2, double min_area, double spring) {
  FlatTriangle f;
  for (auto& x : f.x) x.setZero();
  const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0;
  const Eigen::Vector3d normal = e1.cross(e2);
  f.area = 0.5 * normal.norm();
  if (!(f.area > min_area)) {
    f.degenerate = true;
    f.cot = {spring, spring, spring};
    return f;
  }
  const double l1 = e1.norm();
  const Eigen::Vector3d xh = e1 / l1;
  const Eigen::Vector3d yh = normal.normalized().cross(xh);
  f.x[1] = {l1, 0.0};
  f.x[2] = {e2.dot(xh), e2.dot(yh)};
  double largest = 0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d a = f.x[size_t((k + 1) % 3)] - f.x[size_t(k)];
    const Eigen::Vector2d b = f.x[size_t((k + 2) % 3)] - f.x[size_t(k)];
    f.cot[size_t(k)] = a.dot(b) / (2 * f.area);  // |a x b| = 2 area
    largest = std::max(largest, std::abs(f.cot[size_t(k)]));
  }
  if (largest > kMaxCotangent) {
    f.cot_scale = kMaxCotangent / largest;
    for (double& c : f.cot) c *= f.cot_scale;
  }
  return f;
}

absl::StatusOr<SurfaceAnalysis> AnalyzeSurface(const mesh::PolyData& surface) {
  RETURN_IF_ERROR(CheckIndices(surface));
  SurfaceAnalysis out;
  out.compact_index.assign(surface.points.size(), -1);
  for (const auto& tri : surface.triangles)
    for (int64_t v : tri) out.compact_index[size_t(v)] = 0;
  for (size_t v = 0; v < surface.points.size(); ++v) {
    if (out.compact_index[v] < 0) continue;
    if (!surface.points[v].allFinite())
      return absl::InvalidArgumentError(absl::StrCat("surface point ", v, " is not finite"));
    out.compact_index[v] = int64_t(out.used_points.size());
    out.used_points.push_back(int64_t(v));
  }
  SurfaceTopology& topo = out.topology;
  topo.vertices_used = int64_t(out.used_points.size());
  topo.unused_vertices = surface.NumPoints() - topo.vertices_used;

  const std::vector<HalfEdge> edges = SortedHalfEdges(surface);
  UnionFind corners(int64_t(edges.size()));
  std::vector<HalfEdge> boundary;
  RETURN_IF_ERROR(WalkEdges(surface, edges, corners, boundary, topo.edges));
  RETURN_IF_ERROR(CheckFans(surface, corners));
  RETURN_IF_ERROR(CheckConnected(surface, out.used_points));
  out.boundary_loops = BoundaryLoops(surface, boundary);
  const std::vector<std::vector<int64_t>>& loops = out.boundary_loops;
  topo.boundary_loops = int(loops.size());
  if (loops.empty())
    return absl::InvalidArgumentError(
        "surface is closed (no boundary edge): it cannot be laid flat without a cut");
  // Euler: V - E + F = 2 - 2 genus - loops for one connected orientable surface.
  const int64_t euler = topo.vertices_used - topo.edges + int64_t(surface.triangles.size());
  const int64_t twice_genus = 2 - topo.boundary_loops - euler;
  if (twice_genus != 0)
    return absl::InvalidArgumentError(absl::StrCat(
        "surface has genus ", twice_genus / 2, " (V - E + F = ", euler, " with ", loops.size(),
        " boundary loops); reformation needs genus 0: cut its handles open first"));
  for (const auto& loop : loops)
    out.boundary_points.insert(out.boundary_points.end(), loop.begin(), loop.end());

  const auto point = [&](int64_t v) { return surface.points[size_t(v)].cast<double>(); };
  double area_sum = 0;
  for (const auto& tri : surface.triangles)
    area_sum += 0.5 * (point(tri[1]) - point(tri[0])).cross(point(tri[2]) - point(tri[0])).norm();
  out.min_area = kDegenerateAreaFraction * area_sum / double(surface.triangles.size());
  out.triangles.reserve(surface.triangles.size());
  double cot_sum = 0;
  for (const auto& tri : surface.triangles) {
    out.triangles.push_back(
        FlattenTriangle(point(tri[0]), point(tri[1]), point(tri[2]), out.min_area, 0.0));
    const FlatTriangle& f = out.triangles.back();
    if (f.degenerate) {
      ++topo.degenerate_triangles;
    } else {
      out.total_area += f.area;
      for (double c : f.cot) cot_sum += std::abs(c);
    }
  }
  const int64_t good = int64_t(surface.triangles.size()) - topo.degenerate_triangles;
  if (good == 0)
    return absl::InvalidArgumentError(
        absl::StrCat("surface has no triangle with a nonzero area (all ", surface.triangles.size(),
                     " are degenerate)"));
  out.spring_weight = kDegenerateSpringFraction * cot_sum / double(3 * good);
  for (FlatTriangle& f : out.triangles)
    if (f.degenerate) f.cot = {out.spring_weight, out.spring_weight, out.spring_weight};
  return out;
}

}  // namespace internal

absl::StatusOr<SurfaceTopology> CheckReformable(const mesh::PolyData& surface) {
  ASSIGN_OR_RETURN(internal::SurfaceAnalysis analysis, internal::AnalyzeSurface(surface));
  return analysis.topology;
}

}  // namespace clearflow::reform
