#include "common/reform/conformal_map.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "common/status/status_macros.h"

namespace clearflow::reform {
namespace {

constexpr size_t kExactPinSearchLimit = 2048;

Eigen::Vector3d Point(const mesh::PolyData& surface, int64_t v) {
  return surface.points[size_t(v)].cast<double>();
}

// The boundary point farthest from `from` (the first of equals, so the choice is deterministic).
int64_t Farthest(const mesh::PolyData& surface, const std::vector<int64_t>& candidates,
                 int64_t from) {
  int64_t best = candidates.front();
  double best_d2 = -1;
  for (int64_t v : candidates) {
    const double d2 = (Point(surface, v) - Point(surface, from)).squaredNorm();
    if (d2 > best_d2) {
      best_d2 = d2;
      best = v;
    }
  }
  return best;
}

// Two boundary points far apart: pinned there, LSCM spreads the layout along the surface's
// longest extent, which keeps the solve well conditioned.
std::pair<int64_t, int64_t> ChoosePins(const mesh::PolyData& surface,
                                       const std::vector<int64_t>& boundary) {
  std::pair<int64_t, int64_t> pins{boundary.front(), boundary.back()};
  if (boundary.size() <= kExactPinSearchLimit) {
    double best_d2 = -1;
    for (size_t i = 0; i < boundary.size(); ++i)
      for (size_t j = i + 1; j < boundary.size(); ++j) {
        const double d2 = (Point(surface, boundary[i]) - Point(surface, boundary[j])).squaredNorm();
        if (d2 > best_d2) {
          best_d2 = d2;
          pins = {boundary[i], boundary[j]};
        }
      }
    return pins;
  }
  // Repeated farthest-point sweeps until the distance stops growing: a diameter lower bound,
  // usually exact.
  pins.first = Farthest(surface, boundary, boundary.front());
  pins.second = Farthest(surface, boundary, pins.first);
  for (int sweep = 0; sweep < 8; ++sweep) {
    const int64_t next = Farthest(surface, boundary, pins.second);
    if ((Point(surface, next) - Point(surface, pins.second)).squaredNorm() <=
        (Point(surface, pins.first) - Point(surface, pins.second)).squaredNorm())
      break;
    pins = {pins.second, next};
  }
  return pins;
}

// E = 1/2 x^T M x over x = (u_0 .. u_n-1, v_0 .. v_n-1) of the used points. The Dirichlet part
// puts cot/2 Laplacian weights on each edge, for u and for v. The area part is
// -1/2 (u_a v_b - u_b v_a) per directed edge a -> b of each triangle; summed with weight 1 over
// all triangles it cancels on interior edges, leaving the boundary loops alone, where u and v
// then couple (the factor is ~1/3 smaller than with coupling everywhere). A near-sliver whose
// cotangents were scaled must scale its area term too (E_D,t >= |A_t| keeps the whole positive
// semi-definite), and a degenerate triangle has none: then the terms stay per triangle.
std::vector<Eigen::Triplet<double>> ConformalTriplets(const mesh::PolyData& surface,
                                                      const internal::SurfaceAnalysis& a) {
  const int64_t n = int64_t(a.used_points.size());
  bool unit_weights = true;
  for (const internal::FlatTriangle& f : a.triangles)
    unit_weights = unit_weights && !f.degenerate && f.cot_scale == 1;
  std::vector<Eigen::Triplet<double>> m;
  m.reserve(a.triangles.size() * (unit_weights ? 12 : 24));
  auto add_area_edge = [&](int64_t i, int64_t j, double h) {  // -h (u_i v_j - u_j v_i)
    m.emplace_back(i, n + j, -h);
    m.emplace_back(n + j, i, -h);
    m.emplace_back(j, n + i, h);
    m.emplace_back(n + i, j, h);
  };
  for (size_t t = 0; t < a.triangles.size(); ++t) {
    const internal::FlatTriangle& f = a.triangles[t];
    const auto& tri = surface.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int64_t i = a.compact_index[size_t(tri[size_t((k + 1) % 3)])];
      const int64_t j = a.compact_index[size_t(tri[size_t((k + 2) % 3)])];
      const double w = 0.5 * f.cot[size_t(k)];
      for (int64_t c : {int64_t{0}, n}) {
        m.emplace_back(c + i, c + i, w);
        m.emplace_back(c + j, c + j, w);
        m.emplace_back(c + i, c + j, -w);
        m.emplace_back(c + j, c + i, -w);
      }
      if (!unit_weights && !f.degenerate) add_area_edge(i, j, 0.5 * f.cot_scale);
    }
  }
  if (unit_weights)
    for (const std::vector<int64_t>& loop : a.boundary_loops)
      for (size_t e = 0; e < loop.size(); ++e)
        add_area_edge(a.compact_index[size_t(loop[e])],
                      a.compact_index[size_t(loop[(e + 1) % loop.size()])], 0.5);
  return m;
}

// Scales the layout about its first pin so that its area equals the surface's.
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
  const int64_t n = int64_t(analysis.used_points.size());
  auto [p, q] = ChoosePins(surface, analysis.boundary_points);
  if (p == q) q = p == analysis.boundary_points.front() ? analysis.boundary_points.back()
                                                         : analysis.boundary_points.front();
  const int64_t pin_p = analysis.compact_index[size_t(p)], pin_q = analysis.compact_index[size_t(q)];
  Eigen::VectorXd pinned_value = Eigen::VectorXd::Zero(2 * n);
  pinned_value(pin_q) = (Point(surface, q) - Point(surface, p)).norm();  // u of q
  // Free variables keep their order; the four pinned ones move to the right-hand side.
  std::vector<int64_t> free_index(size_t(2 * n));
  int64_t num_free = 0;
  for (int64_t x = 0; x < 2 * n; ++x) {
    const bool pinned = x % n == pin_p || x % n == pin_q;
    free_index[size_t(x)] = pinned ? -1 : num_free++;
  }
  std::vector<Eigen::Triplet<double>> reduced;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(num_free);
  for (const Eigen::Triplet<double>& e : ConformalTriplets(surface, analysis)) {
    const int64_t r = free_index[size_t(e.row())], c = free_index[size_t(e.col())];
    if (r < 0) continue;
    if (c < 0) {
      rhs(r) -= e.value() * pinned_value(e.col());
    } else if (r >= c) {  // SimplicialLDLT reads the lower triangle only
      reduced.emplace_back(r, c, e.value());
    }
  }
  Eigen::SparseMatrix<double> m(num_free, num_free);
  m.setFromTriplets(reduced.begin(), reduced.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt(m);
  if (ldlt.info() != Eigen::Success)
    return absl::InternalError(absl::StrCat(
        "conformal map: the LSCM matrix of surface (", num_free, " unknowns) did not factorize"));
  const Eigen::VectorXd x = ldlt.solve(rhs);
  if (ldlt.info() != Eigen::Success || !x.allFinite())
    return absl::InternalError("conformal map: the LSCM solve of surface failed");
  std::vector<Eigen::Vector2d> uv(static_cast<size_t>(n));
  for (int64_t v = 0; v < n; ++v)
    for (int c = 0; c < 2; ++c) {
      const int64_t f = free_index[size_t(c * n + v)];
      uv[size_t(v)](c) = f < 0 ? pinned_value(c * n + v) : x(f);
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
