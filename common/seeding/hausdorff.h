// Exact Hausdorff distances between streamlines taken as point sets (the dissimilarity of expressive
// seeding, Paper E, thesis ch. 4 sec. 3): the directed distance h(A -> B) = max over a in A of the
// distance from a to its nearest point of B, and the symmetric n x n matrix of max(h(A->B), h(B->A)).
//
// The fast matrix is the Taha & Hanbury (2015) early break, and it returns exactly the brute-force
// doubles (bitwise): both take the same squared distance per point pair, a minimum or a maximum of
// a set of doubles does not depend on the order it is taken in, and the early break drops only the
// points whose nearest distance is provably below the running maximum. See hausdorff.cc for each
// pruning rule and why it cannot change a bit.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "Eigen/Core"
#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace clearflow::seeding {

// Limits of HausdorffMatrix (the matrix alone takes n^2 x 8 bytes: 8.6 GB at the curve limit).
inline constexpr int64_t kMaxCurves = 32768;
inline constexpr int64_t kMaxTotalPoints = int64_t{1} << 28;
inline constexpr int64_t kMaxPointsPerCurve = int64_t{1} << 24;

// n curves in one point array, VTK style: curve i is points[offsets[i] .. offsets[i + 1]).
// Only the points count (a curve is a point set here; its order and segments do not matter).
struct CurveSet {
  std::vector<Eigen::Vector3d> points;
  std::vector<int64_t> offsets{0};

  int64_t size() const { return int64_t(offsets.size()) - 1; }
  void Add(std::span<const Eigen::Vector3d> curve) {
    points.insert(points.end(), curve.begin(), curve.end());
    offsets.push_back(int64_t(points.size()));
  }
  std::span<const Eigen::Vector3d> Curve(int64_t i) const {
    return {points.data() + offsets[i], size_t(offsets[i + 1] - offsets[i])};
  }
};

// InvalidArgument naming the curve (and point) when offsets are malformed (offsets[0] != 0,
// decreasing, or not ending at points.size()), a curve is empty, a point is not finite, or a limit
// above is exceeded.
absl::Status ValidateCurves(const CurveSet& curves);

// h(a -> b), exact (early break). InvalidArgument when a or b is empty or has a non-finite point
// (a is curve 0, b curve 1 in the message).
absl::StatusOr<double> DirectedHausdorff(std::span<const Eigen::Vector3d> a,
                                         std::span<const Eigen::Vector3d> b);

// The symmetric Hausdorff matrix: entry (i, j) = max(h(i -> j), h(j -> i)), zero diagonal, exactly
// symmetric. Parallel over pairs (OpenMP, dynamic schedule) on `threads` threads (0: OpenMP's
// default); the result does not depend on the thread count. Errors: those of ValidateCurves.
absl::StatusOr<Eigen::MatrixXd> HausdorffMatrix(const CurveSet& curves, int threads = 0);

// The columns `columns` of HausdorffMatrix (n x columns.size(), entry (i, c) = the symmetric
// distance between curve i and curve columns[c]), bitwise equal to the matrix's entries (each
// pair is taken in the matrix's order). For landmark MDS, which needs distances to a few curves
// only. InvalidArgument for a column index outside [0, n), or the errors of ValidateCurves.
absl::StatusOr<Eigen::MatrixXd> HausdorffColumns(const CurveSet& curves, std::span<const int64_t> columns,
                                                 int threads = 0);

// The same matrix by visiting every point pair once (both directions in one sweep, like the
// anchor's one_pass mode): the reference of the tests and the bench. Bitwise equal to
// HausdorffMatrix.
absl::StatusOr<Eigen::MatrixXd> HausdorffMatrixBruteForce(const CurveSet& curves, int threads = 0);

}  // namespace clearflow::seeding
