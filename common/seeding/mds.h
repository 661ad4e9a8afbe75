// Classical (Torgerson) multidimensional scaling, the step of expressive
// seeding (Paper E, thesis ch. 4 sec. 3) that maps every dense streamline to a
// point of a k-dimensional Euclidean space in which distances approximate the
// streamlines' Hausdorff distances.
//
// B = -1/2 J D^2 J (J = I - 11^T / n, D^2 the entrywise square) and X = V_k
// sqrt(L_k) from the k largest eigenpairs of B. Only those k are needed, so a
// Lanczos solver (Spectra, the algorithm of ARPACK) runs on B without forming
// it or J: B x = -1/2 (D^2 x - r (1.x) - 1 (r.x) + m (1.x) 1) with r the row
// means of D^2 and m their mean, one pass over D per product.
//
// Example:
//   absl::StatusOr<MdsResult> mds = ClassicalMds(hausdorff,
//   kDefaultMdsDimensions); if (!mds.ok()) return mds.status();
//   // mds->coordinates.row(i): streamline i in R^mds->dimensions
#pragma once

#include "Eigen/Core"
#include "absl/status/statusor.h"

namespace clearflow::seeding {

inline constexpr int kMaxMdsDimensions = 32;
// The thesis maps into "a multidimensional Euclidean space" without naming its
// dimension. The similarity tensor only needs the embedding's local stretch, so
// a few dimensions suffice: 2 or 3 would fold distinct motion patterns onto
// each other where the spectrum has more than 3 comparable eigenvalues, while
// each further dimension adds only a small eigenvalue (and its noise) to the
// tensor. 5 keeps the leading structure of Hausdorff matrices of streamlines at
// a cost that stays a few products per dimension (mds_bench prints the share
// kept by each k).
inline constexpr int kDefaultMdsDimensions = 5;
// Below this fraction of the largest eigenvalue an eigenpair is dropped: it is
// the rounding noise of the solver (about 1e-12 of the largest) or a direction
// whose spread is under 3e-5 of the largest one (sqrt(1e-9)), and its
// coordinates would only add noise.
inline constexpr double kMdsEigenvalueFloor = 1e-9;
// At or below this size B is formed and decomposed densely (Eigen's
// SelfAdjointEigenSolver): Lanczos needs n > k + 1 and gains nothing on a
// matrix this small.
inline constexpr int64_t kMdsDenseMaxSize = 64;

struct MdsResult {
  // n x dimensions: row i is point i. Each column is an eigenvector of B scaled
  // by the square root of its eigenvalue, signed so that its largest-magnitude
  // entry is positive.
  Eigen::MatrixXd coordinates;
  // The kept eigenvalues of B, descending, all > kMdsEigenvalueFloor x the
  // largest.
  Eigen::VectorXd eigenvalues;
  // How many eigenpairs were kept: <= k, fewer when B has fewer positive
  // eigenvalues above the floor (points that span fewer than k dimensions; 0
  // when every distance is zero).
  int dimensions = 0;
  // ||D - D_embedded||_F / ||D||_F over all pairs (0 when D is zero): how far
  // the embedded distances are from the input (0 for points of a Euclidean
  // space of <= k dimensions).
  double stress_relative = 0;
  // Sum of the kept eigenvalues squared over ||B||_F^2: the share of B that the
  // rank-k embedding reproduces (1 for Euclidean points in <= k dimensions).
  double captured_fraction = 0;
};

// Classical MDS of the symmetric distance matrix `distances` into at most `k`
// dimensions, on `threads` threads (0: OpenMP's default). The result does not
// depend on the thread count (bitwise): every product row is summed by one
// thread in a fixed order. Errors: InvalidArgument naming "distances" when the
// matrix is empty, not square, has a non-finite or negative entry, a nonzero
// diagonal, or is not symmetric (beyond 1e-9 of its largest entry); naming "k"
// when k is outside [1, kMaxMdsDimensions]. Internal when the eigensolver does
// not converge (not seen on a valid matrix).
absl::StatusOr<MdsResult> ClassicalMds(const Eigen::MatrixXd &distances,
                                       int k = kDefaultMdsDimensions, int threads = 0);

// The double-centred matrix B = -1/2 J D^2 J, formed densely (n^2 doubles): the
// reference of the tests and of small matrices. No validation.
Eigen::MatrixXd DoubleCentre(const Eigen::MatrixXd &distances);

}  // namespace clearflow::seeding
