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
  std::vector<std::pair<int64_t, double>> pin_coupling;  // (row, K(row, pin)) of the free rows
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
  for (int64_t r = 1; r < n; ++r)
    if (pin_column[size_t(r)] != 0) sys.pin_coupling.emplace_back(r - 1, pin_column[size_t(r)]);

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
    return absl::InternalError(absl::StrCat("planar reformation: the cotangent Laplacian of "
                                            "surface (", n - 1, " unknowns) did not factorize"));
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
    const double norm = std::hypot(cos_part, sin_part);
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

// Global step: gathers the right-hand side per point and solves K uv = b for u and v at once.
absl::Status GlobalStep(const ArapSystem& sys, const std::vector<Eigen::Vector2d>& corner_rhs,
                        int threads, std::vector<Eigen::Vector2d>& uv) {
  const int64_t n = int64_t(uv.size());
  Eigen::MatrixX2d rhs(n - 1, 2);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int64_t v = 1; v < n; ++v) {
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (int64_t i = sys.corner_offsets[size_t(v)]; i < sys.corner_offsets[size_t(v) + 1]; ++i)
      b += corner_rhs[size_t(sys.corner_list[size_t(i)])];
    rhs.row(v - 1) = b.transpose();
  }
  for (const auto& [row, k] : sys.pin_coupling) rhs.row(row) -= k * uv[0].transpose();
  const Eigen::MatrixX2d x = sys.ldlt.solve(rhs);
  if (sys.ldlt.info() != Eigen::Success || !x.allFinite())
    return absl::InternalError("planar reformation: the global solve of surface failed");
  for (int64_t v = 1; v < n; ++v) uv[size_t(v)] = x.row(v - 1).transpose();
  return absl::OkStatus();
}

}  // namespace

absl::Status ReformParams::Validate() const {
  if (max_iterations < 1 || max_iterations > 10000)
    return absl::InvalidArgumentError(absl::StrCat(
        "params.max_iterations must be in [1, 10000], got ", max_iterations));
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
  const int threads = params.num_threads > 0 ? params.num_threads : omp_get_max_threads();
  Reformation out;
  Clock::time_point start = Clock::now();
  ASSIGN_OR_RETURN(internal::SurfaceAnalysis analysis, internal::AnalyzeSurface(surface));
  out.topology = analysis.topology;
  ASSIGN_OR_RETURN(std::vector<Eigen::Vector2d> uv,
                   internal::ConformalMapOfUsedPoints(surface, analysis));
  out.seconds_conformal = SecondsSince(start);

  start = Clock::now();
  ArapSystem sys;
  RETURN_IF_ERROR(BuildSystem(surface, analysis, sys));  // >= 3 used points
  out.seconds_factorization = SecondsSince(start);

  start = Clock::now();
  std::vector<Eigen::Vector2d> corner_rhs(3 * analysis.triangles.size());
  std::vector<double> energy(analysis.triangles.size());
  double e = LocalStep(analysis, sys, uv, threads, corner_rhs, energy);
  const double floor = kIsometryEnergyFraction * analysis.total_area;
  const double tiny = std::numeric_limits<double>::min();
  while (out.iterations < params.max_iterations && !out.converged) {
    RETURN_IF_ERROR(GlobalStep(sys, corner_rhs, threads, uv));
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
