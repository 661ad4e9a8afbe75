#include "common/reform/conformal_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <utility>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "common/status/status_macros.h"

namespace clearflow::reform {
namespace {

constexpr size_t kExactPinSearchLimit = 2048;
using Complex = std::complex<double>;

// What LSCM solves on: the used points (compact indices) plus one virtual point per hole, and
// the surface's triangles plus a fan closing each hole. Free-boundary LSCM on a surface with
// holes has near-null modes beyond the similarities (on a tube, exp(+w) and exp(-w) are both
// conformal onto an annulus, and any mix of them nearly so), which two pins do not remove, and
// the solve returns a folded mix; closed holes leave the disk, where it does not happen. The
// fans change nothing for a flat annulus (they are flat too) and keep the map conformal on
// the real triangles, which are all that MatchArea and the callers look at.
struct LscmDomain {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int64_t, 3>> triangles;
  std::vector<internal::FlatTriangle> flat;
  std::vector<int64_t> outer_loop;  // the only boundary left
};

double LoopLength(const std::vector<Eigen::Vector3d>& points, const std::vector<int64_t>& loop) {
  double length = 0;
  for (size_t e = 0; e < loop.size(); ++e)
    length += (points[size_t(loop[(e + 1) % loop.size()])] - points[size_t(loop[e])]).norm();
  return length;
}

LscmDomain FillHoles(const mesh::PolyData& surface, const internal::SurfaceAnalysis& a) {
  LscmDomain d;
  for (int64_t v : a.used_points) d.points.push_back(surface.points[size_t(v)].cast<double>());
  d.triangles.reserve(surface.triangles.size());
  for (const auto& tri : surface.triangles)
    d.triangles.push_back({a.compact_index[size_t(tri[0])], a.compact_index[size_t(tri[1])],
                           a.compact_index[size_t(tri[2])]});
  d.flat = a.triangles;
  std::vector<std::vector<int64_t>> loops;
  for (const auto& loop : a.boundary_loops) {
    loops.emplace_back();
    for (int64_t v : loop) loops.back().push_back(a.compact_index[size_t(v)]);
  }
  // The longest loop stays open (on a disk with holes, the outer one).
  size_t outer = 0;
  for (size_t l = 1; l < loops.size(); ++l)
    if (LoopLength(d.points, loops[l]) > LoopLength(d.points, loops[outer])) outer = l;
  d.outer_loop = loops[outer];
  for (size_t l = 0; l < loops.size(); ++l) {
    if (l == outer) continue;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int64_t v : loops[l]) centre += d.points[size_t(v)] / double(loops[l].size());
    const int64_t c = int64_t(d.points.size());
    d.points.push_back(centre);
    // The surface runs each boundary edge a -> b; the fan runs it b -> a.
    for (size_t e = 0; e < loops[l].size(); ++e) {
      const int64_t va = loops[l][e], vb = loops[l][(e + 1) % loops[l].size()];
      d.triangles.push_back({vb, va, c});
      d.flat.push_back(internal::FlattenTriangle(d.points[size_t(vb)], d.points[size_t(va)], centre,
                                                 a.min_area, a.spring_weight));
    }
  }
  return d;
}

// The loop point farthest from `from` (the first of equals, so the choice is deterministic).
int64_t Farthest(const LscmDomain& d, int64_t from) {
  int64_t best = d.outer_loop.front();
  double best_d2 = -1;
  for (int64_t v : d.outer_loop) {
    const double d2 = (d.points[size_t(v)] - d.points[size_t(from)]).squaredNorm();
    if (d2 > best_d2) {
      best_d2 = d2;
      best = v;
    }
  }
  return best;
}

// Two boundary points far apart: pinned there, LSCM spreads the layout along the surface's
// longest extent, which keeps the solve well conditioned.
std::pair<int64_t, int64_t> ChoosePins(const LscmDomain& d) {
  const std::vector<int64_t>& loop = d.outer_loop;
  std::pair<int64_t, int64_t> pins{loop.front(), loop[loop.size() / 2]};
  const auto dist2 = [&](int64_t u, int64_t v) {
    return (d.points[size_t(u)] - d.points[size_t(v)]).squaredNorm();
  };
  if (loop.size() <= kExactPinSearchLimit) {
    double best_d2 = -1;
    for (size_t i = 0; i < loop.size(); ++i)
      for (size_t j = i + 1; j < loop.size(); ++j)
        if (dist2(loop[i], loop[j]) > best_d2) {
          best_d2 = dist2(loop[i], loop[j]);
          pins = {loop[i], loop[j]};
        }
  } else {
    // Repeated farthest-point sweeps until the distance stops growing: a diameter lower bound,
    // usually exact.
    pins.first = Farthest(d, loop.front());
    pins.second = Farthest(d, pins.first);
    for (int sweep = 0; sweep < 8; ++sweep) {
      const int64_t next = Farthest(d, pins.second);
      if (dist2(next, pins.second) <= dist2(pins.first, pins.second)) break;
      pins = {pins.second, next};
    }
  }
  if (pins.first == pins.second) pins.second = pins.first == loop.front() ? loop[1] : loop.front();
  return pins;
}

// LSCM's energy E_C = E_D - A is a Hermitian form in z = u + i v: E_C = 1/2 z^H H z with
// H = L + i K, L the Dirichlet part (cot/2 Laplacian weights on each edge) and K real
// antisymmetric from the area part, -1/2 (u_a v_b - u_b v_a) per directed edge a -> b, which
// puts +i/2 at (a, b) and -i/2 at (b, a). One complex n x n system in the pattern of L replaces
// the real 2n x 2n one: a third of the factor's entries and about half its time. Summed with
// weight 1 over all triangles the area part cancels on interior edges, leaving the boundary
// alone; a near-sliver whose cotangents were scaled must scale its area term too (E_D,t >= |A_t|
// keeps H positive semi-definite), and a degenerate triangle has none: then the area terms
// stay per triangle.
std::vector<Eigen::Triplet<Complex>> ConformalTriplets(const LscmDomain& d) {
  bool unit_weights = true;
  for (const internal::FlatTriangle& f : d.flat)
    unit_weights = unit_weights && !f.degenerate && f.cot_scale == 1;
  std::vector<Eigen::Triplet<Complex>> m;
  m.reserve(d.triangles.size() * (unit_weights ? 12 : 18));
  auto add_area_edge = [&](int64_t a, int64_t b, double h) {
    m.emplace_back(a, b, Complex(0, h));
    m.emplace_back(b, a, Complex(0, -h));
  };
  for (size_t t = 0; t < d.triangles.size(); ++t) {
    const internal::FlatTriangle& f = d.flat[t];
    for (int k = 0; k < 3; ++k) {
      const int64_t i = d.triangles[t][size_t((k + 1) % 3)],
                    j = d.triangles[t][size_t((k + 2) % 3)];
      const double w = 0.5 * f.cot[size_t(k)];
      m.emplace_back(i, i, w);
      m.emplace_back(j, j, w);
      m.emplace_back(i, j, -w);
      m.emplace_back(j, i, -w);
      if (!unit_weights && !f.degenerate) add_area_edge(i, j, 0.5 * f.cot_scale);
    }
  }
  if (unit_weights)
    for (size_t e = 0; e < d.outer_loop.size(); ++e)
      add_area_edge(d.outer_loop[e], d.outer_loop[(e + 1) % d.outer_loop.size()], 0.5);
  return m;
}

// Scales the layout about the first pin so that the real triangles' area equals the surface's.
void MatchArea(const mesh::PolyData& surface, const internal::SurfaceAnalysis& a,
               std::vector<Eigen::Vector2d>& uv) {
  double uv_area = 0;
  for (size_t t = 0; t < a.triangles.size(); ++t) {
    if (a.triangles[t].degenerate) continue;
    const auto& tri = surface.triangles[t];
    const Eigen::Vector2d& p0 = uv[size_t(a.compact_index[size_t(tri[0])])];
    const Eigen::Vector2d e1 = uv[size_t(a.compact_index[size_t(tri[1])])] - p0;
    const Eigen::Vector2d e2 = uv[size_t(a.compact_index[size_t(tri[2])])] - p0;
    uv_area += 0.5 * std::abs(e1.x() * e2.y() - e1.y() * e2.x());
  }
  if (!(uv_area > 0) || !std::isfinite(uv_area)) return;
  const double scale = std::sqrt(a.total_area / uv_area);
  for (Eigen::Vector2d& p : uv) p *= scale;
}

}  // namespace

namespace internal {

absl::StatusOr<std::vector<Eigen::Vector2d>> ConformalMapOfUsedPoints(
    const mesh::PolyData& surface, const SurfaceAnalysis& analysis) {
  const LscmDomain domain = FillHoles(surface, analysis);
  const int64_t n = int64_t(domain.points.size());
  const auto [pin_p, pin_q] = ChoosePins(domain);
  std::vector<Complex> pinned_value(size_t(n), 0.0);
  pinned_value[size_t(pin_q)] =
      (domain.points[size_t(pin_q)] - domain.points[size_t(pin_p)]).norm();
  // Free points keep their order; the two pinned ones move to the right-hand side.
  std::vector<int64_t> free_index(static_cast<size_t>(n));
  int64_t num_free = 0;
  for (int64_t v = 0; v < n; ++v)
    free_index[size_t(v)] = v == pin_p || v == pin_q ? -1 : num_free++;
  std::vector<Eigen::Triplet<Complex>> reduced;
  Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(num_free);
  for (const Eigen::Triplet<Complex>& e : ConformalTriplets(domain)) {
    const int64_t r = free_index[size_t(e.row())], c = free_index[size_t(e.col())];
    if (r < 0) continue;
    if (c < 0) {
      rhs(r) -= e.value() * pinned_value[size_t(e.col())];
    } else if (r >= c) {  // SimplicialLDLT reads the lower triangle only
      reduced.emplace_back(r, c, e.value());
    }
  }
  Eigen::SparseMatrix<Complex> m(num_free, num_free);
  m.setFromTriplets(reduced.begin(), reduced.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<Complex>, Eigen::Lower> ldlt(m);
  if (ldlt.info() != Eigen::Success)
    return absl::InternalError(absl::StrCat("conformal map: the LSCM matrix of surface (", num_free,
                                            " unknowns) did not factorize"));
  const Eigen::VectorXcd z = ldlt.solve(rhs);
  if (ldlt.info() != Eigen::Success || !z.allFinite())
    return absl::InternalError("conformal map: the LSCM solve of surface failed");
  std::vector<Eigen::Vector2d> uv(analysis.used_points.size());  // the virtual points go
  for (size_t v = 0; v < uv.size(); ++v) {
    const int64_t f = free_index[v];
    const Complex value = f < 0 ? pinned_value[v] : z(f);
    uv[v] = {value.real(), value.imag()};
  }
  MatchArea(surface, analysis, uv);
  return uv;
}

std::vector<Eigen::Vector2d> ToInputPoints(const SurfaceAnalysis& analysis,
                                           const std::vector<Eigen::Vector2d>& used_uv) {
  std::vector<Eigen::Vector2d> uv(analysis.compact_index.size(), Eigen::Vector2d::Zero());
  for (size_t v = 0; v < analysis.used_points.size(); ++v)
    uv[size_t(analysis.used_points[v])] = used_uv[v];
  return uv;
}

}  // namespace internal

absl::StatusOr<std::vector<Eigen::Vector2d>> ConformalMap(const mesh::PolyData& surface) {
  ASSIGN_OR_RETURN(internal::SurfaceAnalysis analysis, internal::AnalyzeSurface(surface));
  ASSIGN_OR_RETURN(std::vector<Eigen::Vector2d> uv,
                   internal::ConformalMapOfUsedPoints(surface, analysis));
  return internal::ToInputPoints(analysis, uv);
}

}  // namespace clearflow::reform
