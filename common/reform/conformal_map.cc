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

// E = 1/2 x^T M x over x = (u_0, v_0, u_1, v_1, ...) of the used points: per triangle, the
// Dirichlet part puts cot/2 Laplacian weights on each edge for u and for v, and the area part
// -cot_scale/2 (u_a v_b - u_b v_a) per directed edge a -> b (so that a near-sliver, whose
// cotangents are scaled, keeps E_D,t >= |A_t| and the whole stays positive semi-definite).
std::vector<Eigen::Triplet<double>> ConformalTriplets(const mesh::PolyData& surface,
                                                      const internal::SurfaceAnalysis& a) {
  std::vector<Eigen::Triplet<double>> m;
  m.reserve(a.triangles.size() * 24);
  for (size_t t = 0; t < a.triangles.size(); ++t) {
    const internal::FlatTriangle& f = a.triangles[t];
    const auto& tri = surface.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int64_t i = a.compact_index[size_t(tri[size_t((k + 1) % 3)])];
      const int64_t j = a.compact_index[size_t(tri[size_t((k + 2) % 3)])];
      const double w = 0.5 * f.cot[size_t(k)];
      for (int c = 0; c < 2; ++c) {
        m.emplace_back(2 * i + c, 2 * i + c, w);
        m.emplace_back(2 * j + c, 2 * j + c, w);
        m.emplace_back(2 * i + c, 2 * j + c, -w);
        m.emplace_back(2 * j + c, 2 * i + c, -w);
      }
      if (f.degenerate) continue;
      // Edge i -> j: -s/2 (u_i v_j - u_j v_i).
      const double h = 0.5 * f.cot_scale;
      m.emplace_back(2 * i, 2 * j + 1, -h);
      m.emplace_back(2 * j + 1, 2 * i, -h);
      m.emplace_back(2 * j, 2 * i + 1, h);
      m.emplace_back(2 * i + 1, 2 * j, h);
    }
  }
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
  pinned_value(2 * pin_q) = (Point(surface, q) - Point(surface, p)).norm();
  // Free variables keep their order; the four pinned ones move to the right-hand side.
  std::vector<int64_t> free_index(size_t(2 * n));
  int64_t num_free = 0;
  for (int64_t x = 0; x < 2 * n; ++x) {
    const bool pinned = x / 2 == pin_p || x / 2 == pin_q;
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
      const int64_t f = free_index[size_t(2 * v + c)];
      uv[size_t(v)](c) = f < 0 ? pinned_value(2 * v + c) : x(f);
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
