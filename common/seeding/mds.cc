#include "common/seeding/mds.h"

#include <Spectra/SymEigsSolver.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

#include "Eigen/Eigenvalues"
#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"

namespace clearflow::seeding {
namespace {

// Symmetry tolerance relative to the largest entry: a Hausdorff matrix is
// exactly symmetric, one read from text or summed in another order is symmetric
// to a few ulps.
constexpr double kSymmetryTolerance = 1e-9;
// Lanczos stopping rule: Ritz residual below kLanczosTolerance x the shifted
// Ritz value, which the shift (see ShiftedCentredOp) keeps above ||B||_2:
// residuals of 1e-12 ||B|| give distances right to about 1e-12 of the largest.
constexpr double kLanczosTolerance = 1e-12;
constexpr int kLanczosMaxRestarts = 1000;

int ThreadCount(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

absl::Status Validate(const Eigen::MatrixXd &d, int k) {
  if (k < 1 || k > kMaxMdsDimensions)
    return status::InvalidField("k",
                                absl::StrCat("must be in [1, ", kMaxMdsDimensions, "], got ", k));
  if (d.rows() == 0 || d.rows() != d.cols())
    return status::InvalidField("distances", absl::StrCat("must be a nonempty square matrix, got ",
                                                          d.rows(), " x ", d.cols()));
  const int64_t n = d.rows();
  // Whole-matrix reductions first (vectorised); the loops that name the entry run on failure.
  if (!d.allFinite() || (d.array() < 0).any()) {
    for (int64_t j = 0; j < n; ++j)
      for (int64_t i = 0; i < n; ++i)
        if (!std::isfinite(d(i, j)) || d(i, j) < 0)
          return status::InvalidField(absl::StrCat("distances(", i, ", ", j, ")"),
                                      absl::StrCat("must be finite and >= 0, got ", d(i, j)));
  }
  const double tolerance = kSymmetryTolerance * d.maxCoeff();
  for (int64_t j = 0; j < n; ++j)
    if (d(j, j) > tolerance)
      return status::InvalidField(absl::StrCat("distances(", j, ", ", j, ")"),
                                  absl::StrCat("must be 0 (a diagonal entry), got ", d(j, j)));
  // Tile against transposed tile: a whole-column loop would read d(j, i) one cache line per entry.
  constexpr int64_t kTile = 32;
  for (int64_t jb = 0; jb < n; jb += kTile)
    for (int64_t ib = jb; ib < n; ib += kTile) {
      const int64_t rows = std::min(kTile, n - ib), cols = std::min(kTile, n - jb);
      if ((d.block(ib, jb, rows, cols) - d.block(jb, ib, cols, rows).transpose())
              .cwiseAbs()
              .maxCoeff() <= tolerance)
        continue;
      for (int64_t j = jb; j < jb + cols; ++j)
        for (int64_t i = ib; i < ib + rows; ++i)
          if (std::abs(d(i, j) - d(j, i)) > tolerance)
            return status::InvalidField(
                absl::StrCat("distances(", i, ", ", j, ")"),
                absl::StrCat("must equal distances(", j, ", ", i, ") within ", kSymmetryTolerance,
                             " of the largest entry (the matrix must be symmetric), got ", d(i, j),
                             " and ", d(j, i)));
    }
  return absl::OkStatus();
}

// Row means of D^2 (which, D being symmetric, are its column means: column
// access is contiguous in Eigen's column-major storage), each summed by one
// thread in a fixed order.
Eigen::VectorXd SquaredRowMeans(const Eigen::MatrixXd &d, int threads) {
  const int64_t n = d.rows();
  Eigen::VectorXd r(n);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int64_t i = 0; i < n; ++i) r[i] = d.col(i).squaredNorm() / double(n);
  return r;
}

// y = (B + shift I) x with B = -1/2 (D^2 - r 1^T - 1 r^T + m 1 1^T) applied
// from D, never formed. The shift (an upper bound of ||B||_2) makes every
// wanted eigenvalue of the operator >= ||B||_2: Spectra's convergence test is
// relative to each Ritz value, so without it an eigenvalue near zero (points
// spanning fewer than k dimensions) would have to converge to an absolute
// 1e-22. A shift changes neither the eigenvectors nor the Lanczos convergence
// rate (which depends on ratios of eigenvalue gaps).
class ShiftedCentredOp {
 public:
  using Scalar = double;
  ShiftedCentredOp(const Eigen::MatrixXd &d, const Eigen::VectorXd &r, double shift, int threads)
      : d_(d), r_(r), m_(r.mean()), shift_(shift), threads_(threads) {}
  Eigen::Index rows() const { return d_.rows(); }
  void perform_op(const double *x_in, double *y_out) const {
    const int64_t n = d_.rows();
    Eigen::Map<const Eigen::VectorXd> x(x_in, n);
    Eigen::Map<Eigen::VectorXd> y(y_out, n);
    const double sum_x = x.sum();
    const double r_dot_x = r_.dot(x);
    const Eigen::MatrixXd &d = d_;
    const Eigen::VectorXd &r = r_;
    const double m = m_, shift = shift_;
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int64_t i = 0; i < n; ++i) {
      const double d2x = (d.col(i).array().square() * x.array()).sum();
      y[i] = -0.5 * (d2x - r[i] * sum_x - r_dot_x + m * sum_x) + shift * x[i];
    }
  }

 private:
  const Eigen::MatrixXd &d_;
  const Eigen::VectorXd &r_;
  double m_, shift_;
  int threads_;
};

struct EigenPairs {
  Eigen::VectorXd values;   // descending
  Eigen::MatrixXd vectors;  // unit columns
};

EigenPairs DenseTopK(const Eigen::MatrixXd &d, int k) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(DoubleCentre(d));
  const int64_t n = d.rows();
  const int kept = int(std::min<int64_t>(k, n));
  // Ascending order from Eigen: the last `kept` reversed.
  EigenPairs out{solver.eigenvalues().tail(kept).reverse(),
                 solver.eigenvectors().rightCols(kept).rowwise().reverse()};
  return out;
}

absl::StatusOr<EigenPairs> LanczosTopK(const Eigen::MatrixXd &d, const Eigen::VectorXd &r, int k,
                                       int threads) {
  // ||B||_2 <= 1/2 ||D^2||_2 (||J||_2 = 1), and the spectral radius of the
  // symmetric D^2 is at most its largest row sum, n max(r). Twice that bound
  // keeps every shifted eigenvalue >= it.
  const int64_t n = d.rows();
  const double shift = double(n) * r.maxCoeff();
  ShiftedCentredOp op(d, r, shift, threads);
  const int ncv = int(std::min<int64_t>(n, std::max(2 * k + 1, 20)));
  Spectra::SymEigsSolver<ShiftedCentredOp> solver(op, k, ncv);
  // Spectra reports misuse and breakdowns by exceptions; common/ returns them
  // as a Status.
  try {
    solver.init();
    solver.compute(Spectra::SortRule::LargestAlge, kLanczosMaxRestarts, kLanczosTolerance,
                   Spectra::SortRule::LargestAlge);
  } catch (const std::exception &e) {
    return absl::InternalError(
        absl::StrCat("classical MDS: the Lanczos solver failed: ", e.what()));
  }
  if (solver.info() != Spectra::CompInfo::Successful)
    return absl::InternalError(absl::StrCat("classical MDS: Lanczos did not converge to ", k,
                                            " eigenpairs of the ", n, " x ", n, " matrix"));
  EigenPairs out{solver.eigenvalues().array() - shift, solver.eigenvectors()};
  return out;
}

// sum over i < j of (|x_i - x_j| - d_ij)^2 and of d_ij^2, per row then in row
// order.
double RelativeStress(const Eigen::MatrixXd &d, const Eigen::MatrixXd &x, int threads) {
  const int64_t n = d.rows();
  const Eigen::MatrixXd xt = x.transpose();  // columns are points: contiguous per point
  std::vector<double> err(size_t(n), 0.0), ref(size_t(n), 0.0);
#pragma omp parallel for schedule(dynamic, 16) num_threads(threads)
  for (int64_t j = 0; j < n; ++j) {
    double e = 0, s = 0;
    for (int64_t i = j + 1; i < n; ++i) {
      const double dij = d(i, j);
      const double delta = (xt.col(i) - xt.col(j)).norm() - dij;
      e += delta * delta;
      s += dij * dij;
    }
    err[size_t(j)] = e;
    ref[size_t(j)] = s;
  }
  double e = 0, s = 0;
  for (int64_t j = 0; j < n; ++j) {
    e += err[size_t(j)];
    s += ref[size_t(j)];
  }
  return s > 0 ? std::sqrt(e / s) : 0.0;
}

// ||B||_F^2 from D, one pass, per column then in column order.
double CentredSquaredNorm(const Eigen::MatrixXd &d, const Eigen::VectorXd &r, int threads) {
  const int64_t n = d.rows();
  const double m = r.mean();
  std::vector<double> col(size_t(n), 0.0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int64_t j = 0; j < n; ++j) {
    const double c = m - r[j];
    col[size_t(j)] = (0.5 * (d.col(j).array().square() - r.array() + c)).square().sum();
  }
  double s = 0;
  for (double c : col) s += c;
  return s;
}

}  // namespace

Eigen::MatrixXd DoubleCentre(const Eigen::MatrixXd &distances) {
  const Eigen::MatrixXd d2 = distances.array().square().matrix();
  const Eigen::VectorXd r = d2.colwise().mean().transpose();
  const double m = r.mean();
  Eigen::MatrixXd b = d2;
  b.colwise() -= r;
  b.rowwise() -= r.transpose();
  b.array() += m;
  b *= -0.5;
  return b;
}

absl::StatusOr<MdsResult> ClassicalMds(const Eigen::MatrixXd &distances, int k, int threads) {
  if (absl::Status s = Validate(distances, k); !s.ok()) return s;
  threads = ThreadCount(threads);
  const int64_t n = distances.rows();
  const Eigen::VectorXd r = SquaredRowMeans(distances, threads);
  EigenPairs pairs;
  if (!(r.maxCoeff() > 0)) {
    // Every distance is zero: B = 0 has no positive eigenvalue (and Lanczos
    // would break down).
  } else if (n <= kMdsDenseMaxSize) {
    pairs = DenseTopK(distances, k);
  } else {
    absl::StatusOr<EigenPairs> lanczos = LanczosTopK(distances, r, k, threads);
    if (!lanczos.ok()) return lanczos.status();
    pairs = *std::move(lanczos);
  }
  MdsResult result;
  const double largest = pairs.values.size() ? pairs.values[0] : 0.0;
  int kept = 0;
  while (kept < pairs.values.size() && largest > 0 &&
         pairs.values[kept] > kMdsEigenvalueFloor * largest)
    ++kept;
  result.dimensions = kept;
  result.eigenvalues = pairs.values.head(kept);
  result.coordinates.resize(n, kept);
  for (int c = 0; c < kept; ++c) {
    Eigen::Index arg = 0;
    pairs.vectors.col(c).cwiseAbs().maxCoeff(&arg);
    const double sign = pairs.vectors(arg, c) < 0 ? -1.0 : 1.0;
    result.coordinates.col(c) = sign * std::sqrt(pairs.values[c]) * pairs.vectors.col(c);
  }
  result.stress_relative = RelativeStress(distances, result.coordinates, threads);
  const double b_norm2 = CentredSquaredNorm(distances, r, threads);
  result.captured_fraction =
      b_norm2 > 0 ? result.eigenvalues.squaredNorm() / b_norm2 : (kept == 0 ? 1.0 : 0.0);
  return result;
}

}  // namespace clearflow::seeding
