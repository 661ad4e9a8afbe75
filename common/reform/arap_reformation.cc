#include "common/reform/arap_reformation.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>
#include <utility>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "absl/strings/str_cat.h"
#include "common/reform/conformal_map.h"
#include "common/status/status_macros.h"

namespace clearflow::reform {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What stays fixed over the iterations. Point 0 (compact index) is pinned at its starting uv:
// rows and columns of the other points are shifted down by one.
struct ArapSystem {
  std::vector<std::array<int64_t, 3>> corners;  // compact point of each triangle corner
  std::vector<double> rest_term;                // 1/2 sum_e cot_e |x_i - x_j|^2 per triangle
  // Corners of each point (CSR, in triangle order): the right-hand side gathers them in this
  // fixed order, so the sums do not depend on the threads.
  std::vector<int64_t> corner_offsets, corner_list;
  std::vector<double> pin_coupling;  // K(row, pin) of the free rows
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;
};

// The cotangent Laplacian of E = 1/2 sum_t sum_e cot_e |du_e - R_t dx_e|^2: K(i, i) = sum of
// the cot weights of the edges at i, K(i, j) = -(cot weights of edge ij), the same for u and v.
absl::Status BuildSystem(const mesh::PolyData& surface, const internal::SurfaceAnalysis& a,
                         ArapSystem& sys) {
  const int64_t n = int64_t(a.used_points.size());
  const size_t num_tri = a.triangles.size();
  sys.corners.resize(num_tri);
  sys.rest_term.assign(num_tri, 0.0);
  std::vector<Eigen::Triplet<double>> lower;
  lower.reserve(num_tri * 9);
  std::vector<double> pin_column(size_t(n), 0.0);
  for (size_t t = 0; t < num_tri; ++t) {
    const internal::FlatTriangle& f = a.triangles[t];
    for (int k = 0; k < 3; ++k)
      sys.corners[t][size_t(k)] = a.compact_index[size_t(surface.triangles[t][size_t(k)])];
    for (int k = 0; k < 3; ++k) {
      const int ka = (k + 1) % 3, kb = (k + 2) % 3;
      const int64_t i = sys.corners[t][size_t(ka)], j = sys.corners[t][size_t(kb)];
      const double w = f.cot[size_t(k)];
      sys.rest_term[t] += 0.5 * w * (f.x[size_t(ka)] - f.x[size_t(kb)]).squaredNorm();
      for (const auto& [r, c, v] : {std::tuple{i, i, w}, std::tuple{j, j, w},
                                    std::tuple{std::max(i, j), std::min(i, j), -w}}) {
        if (c == 0) {
          if (r != 0) pin_column[size_t(r)] += v;
        } else {
          lower.emplace_back(r - 1, c - 1, v);
        }
      }
    }
  }
  sys.pin_coupling.assign(pin_column.begin() + 1, pin_column.end());

  sys.corner_offsets.assign(size_t(n) + 1, 0);
  for (const auto& c : sys.corners)
    for (int64_t v : c) ++sys.corner_offsets[size_t(v) + 1];
  std::partial_sum(sys.corner_offsets.begin(), sys.corner_offsets.end(),
                   sys.corner_offsets.begin());
  sys.corner_list.resize(3 * num_tri);
  std::vector<int64_t> fill(sys.corner_offsets.begin(), sys.corner_offsets.end() - 1);
  for (size_t t = 0; t < num_tri; ++t)
    for (int k = 0; k < 3; ++k)
      sys.corner_list[size_t(fill[size_t(sys.corners[t][size_t(k)])]++)] = int64_t(3 * t) + k;

  Eigen::SparseMatrix<double> k_free(n - 1, n - 1);
  k_free.setFromTriplets(lower.begin(), lower.end());
  sys.ldlt.compute(k_free);
  if (sys.ldlt.info() != Eigen::Success)
    return absl::InternalError(
        absl::StrCat("planar reformation: the cotangent Laplacian of surface (", n - 1,
                     " unknowns) did not factorize"));
  return absl::OkStatus();
}

// Local step and energy in one pass: each triangle's best rotation for the current uv, its
// energy with that rotation, and its three corner terms of the next right-hand side,
// b_i = sum_t sum_{edges ij of t} cot_e R_t (x_i - x_j). Returns the total energy.
double LocalStep(const internal::SurfaceAnalysis& a, const ArapSystem& sys,
                 const std::vector<Eigen::Vector2d>& uv, int threads,
                 std::vector<Eigen::Vector2d>& corner_rhs, std::vector<double>& energy) {
  const int64_t num_tri = int64_t(a.triangles.size());
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int64_t t = 0; t < num_tri; ++t) {
    const internal::FlatTriangle& f = a.triangles[size_t(t)];
    const auto& c = sys.corners[size_t(t)];
    for (int k = 0; k < 3; ++k) corner_rhs[size_t(3 * t + k)].setZero();
    if (f.degenerate) {
      energy[size_t(t)] = 0;
      continue;
    }
    // S = sum_e cot_e du_e dx_e^T; <S, R(theta)> = cos(theta) (S00 + S11) + sin(theta) (S10 - S01)
    // is largest at the angle of (S00 + S11, S10 - S01): the SVD's U V^T when det S >= 0 and
    // U diag(1, -1) V^T when det S < 0, without the SVD.
    Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
    double uv_term = 0;
    for (int k = 0; k < 3; ++k) {
      const int ka = (k + 1) % 3, kb = (k + 2) % 3;
      const Eigen::Vector2d du = uv[size_t(c[size_t(ka)])] - uv[size_t(c[size_t(kb)])];
      const Eigen::Vector2d dx = f.x[size_t(ka)] - f.x[size_t(kb)];
      s += f.cot[size_t(k)] * du * dx.transpose();
      uv_term += 0.5 * f.cot[size_t(k)] * du.squaredNorm();
    }
    const double cos_part = s(0, 0) + s(1, 1), sin_part = s(1, 0) - s(0, 1);
    const double norm = std::sqrt(cos_part * cos_part + sin_part * sin_part);
    Eigen::Matrix2d r = Eigen::Matrix2d::Identity();
    if (norm > 0) r << cos_part / norm, -sin_part / norm, sin_part / norm, cos_part / norm;
    energy[size_t(t)] = std::max(0.0, uv_term - norm + sys.rest_term[size_t(t)]);
    for (int k = 0; k < 3; ++k) {
      const int ka = (k + 1) % 3, kb = (k + 2) % 3;
      const Eigen::Vector2d target = f.cot[size_t(k)] * (r * (f.x[size_t(ka)] - f.x[size_t(kb)]));
      corner_rhs[size_t(3 * t + ka)] += target;
      corner_rhs[size_t(3 * t + kb)] -= target;
    }
  }
  return std::accumulate(energy.begin(), energy.end(), 0.0);
}

// x = K^-1 b for u and v together, K = P^T L D L^T P from the factorization. Eigen's solve
// walks the factor once per right-hand side; one walk with a 2-vector per row halves the memory
// traffic, which is what the solve is bound by. `y` holds b in the factor's order on entry.
void SolveInPlace(const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower>& ldlt,
                  std::vector<Eigen::Vector2d>& y) {
  const Eigen::SparseMatrix<double>& l = ldlt.matrixL().nestedExpression();  // unit lower
  const Eigen::VectorXd& d = ldlt.vectorD();
  const int64_t n = l.outerSize();
  for (int64_t j = 0; j < n; ++j) {
    const Eigen::Vector2d yj = y[size_t(j)];
    for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it)
      y[size_t(it.index())] -= it.value() * yj;
  }
  for (int64_t j = 0; j < n; ++j) y[size_t(j)] /= d(j);
  for (int64_t j = n - 1; j >= 0; --j) {
    Eigen::Vector2d yj = y[size_t(j)];
    for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it)
      yj -= it.value() * y[size_t(it.index())];
    y[size_t(j)] = yj;
  }
}

// Global step: gathers the right-hand side per point and solves K uv = b for u and v at once.
absl::Status GlobalStep(const ArapSystem& sys, const std::vector<Eigen::Vector2d>& corner_rhs,
                        int threads, std::vector<Eigen::Vector2d>& uv,
                        std::vector<Eigen::Vector2d>& work) {
  const int64_t n = int64_t(uv.size());
  const auto& perm = sys.ldlt.permutationP().indices();  // empty: the identity
  const auto slot = [&](int64_t row) { return perm.size() > 0 ? int64_t(perm(row)) : row; };
  work.resize(size_t(n - 1));
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int64_t v = 1; v < n; ++v) {
    Eigen::Vector2d b = -sys.pin_coupling[size_t(v - 1)] * uv[0];
    for (int64_t i = sys.corner_offsets[size_t(v)]; i < sys.corner_offsets[size_t(v) + 1]; ++i)
      b += corner_rhs[size_t(sys.corner_list[size_t(i)])];
    work[size_t(slot(v - 1))] = b;
  }
  SolveInPlace(sys.ldlt, work);
  for (int64_t v = 1; v < n; ++v) {
    uv[size_t(v)] = work[size_t(slot(v - 1))];
    if (!uv[size_t(v)].allFinite())
      return absl::InternalError("planar reformation: the global solve of surface failed");
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ReformParams::Validate() const {
  if (max_iterations < 1 || max_iterations > 10000)
    return absl::InvalidArgumentError(
        absl::StrCat("params.max_iterations must be in [1, 10000], got ", max_iterations));
  if (!std::isfinite(tolerance) || tolerance < 0 || tolerance >= 1)
    return absl::InvalidArgumentError(
        absl::StrCat("params.tolerance must be finite and in [0, 1), got ", tolerance));
  if (num_threads < 0)
    return absl::InvalidArgumentError(
        absl::StrCat("params.num_threads must be >= 0 (0: OpenMP's default), got ", num_threads));
  return absl::OkStatus();
}

absl::StatusOr<Reformation> ReformPlanar(const mesh::PolyData& surface,
                                         const ReformParams& params) {
  RETURN_IF_ERROR(params.Validate());
  const int threads =
      params.num_threads > 0
          ? params.num_threads
          : int(std::clamp<int64_t>(int64_t(surface.triangles.size()) / kTrianglesPerThread, 1,
                                    omp_get_max_threads()));
  Reformation out;
  ASSIGN_OR_RETURN(internal::SurfaceAnalysis analysis, internal::AnalyzeSurface(surface));
  out.topology = analysis.topology;
  // The LSCM start and the ARAP matrix do not depend on each other: with two threads they are
  // factorized side by side (the LSCM one, on twice the unknowns, takes longer).
  absl::StatusOr<std::vector<Eigen::Vector2d>> conformal;
  absl::Status factorized;
  ArapSystem sys;
#pragma omp parallel sections num_threads(std::min(threads, 2))
  {
#pragma omp section
    {
      const Clock::time_point start = Clock::now();
      conformal = internal::ConformalMapOfUsedPoints(surface, analysis);
      out.seconds_conformal = SecondsSince(start);
    }
#pragma omp section
    {
      const Clock::time_point start = Clock::now();
      factorized = BuildSystem(surface, analysis, sys);  // >= 3 used points
      out.seconds_factorization = SecondsSince(start);
    }
  }
  RETURN_IF_ERROR(conformal.status());
  RETURN_IF_ERROR(factorized);
  std::vector<Eigen::Vector2d> uv = *std::move(conformal);

  const Clock::time_point start = Clock::now();
  std::vector<Eigen::Vector2d> corner_rhs(3 * analysis.triangles.size());
  std::vector<double> energy(analysis.triangles.size());
  std::vector<Eigen::Vector2d> work;
  double e = LocalStep(analysis, sys, uv, threads, corner_rhs, energy);
  const double floor = kIsometryEnergyFraction * analysis.total_area;
  const double tiny = std::numeric_limits<double>::min();
  while (out.iterations < params.max_iterations && !out.converged) {
    RETURN_IF_ERROR(GlobalStep(sys, corner_rhs, threads, uv, work));
    const double e_prev = e;
    e = LocalStep(analysis, sys, uv, threads, corner_rhs, energy);
    ++out.iterations;
    out.converged = std::abs(e_prev - e) / std::max(e_prev, tiny) < params.tolerance || e < floor;
  }
  out.seconds_iterations = SecondsSince(start);
  out.energy = e;
  out.uv = internal::ToInputPoints(analysis, uv);
  return out;
}

}  // namespace clearflow::reform
