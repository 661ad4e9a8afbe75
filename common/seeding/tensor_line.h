// Tensor lines on the seeding plane (Paper E, thesis ch. 4 sec. 3): curves tangent to the minimum
// (or maximum) eigenvector of the similarity tensor field. The minimum line through the point of
// interest is the first seeding curve (neighbouring streamlines along it are the most similar);
// the maximum line through it carries the seeds of the further curves.
//
// An eigenvector has no sign, so each evaluation (every Runge-Kutta stage) is flipped to agree
// with the previous direction; without it the line would reverse wherever the decomposition's
// sign convention changes.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "Eigen/Core"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/seeding/similarity_tensor.h"

namespace clearflow::seeding {

enum class Eigenvector { kMin, kMax };

// Why one end of a tensor line stopped.
enum class TensorLineEnd {
  kEdge,        // it reached the plane's edge (its last point lies on the boundary)
  kInvalid,     // the next step needed a cell with a missing node
  kDegenerate,  // the tensor became (nearly) isotropic or zero: no direction to follow
  kLength,      // it travelled half_length
  kSteps,       // it took max_steps steps
};
// "edge", "invalid", "degenerate", "length", "steps".
std::string_view TensorLineEndName(TensorLineEnd end);

struct TensorLineParams {
  Eigenvector eigenvector = Eigenvector::kMin;
  double half_length = 0;  // plane length units travelled each way from the start (> 0)
  double step = 0;         // plane length units per RK4 step; 0: 0.25 x the lattice spacing
  // (lambda_max - lambda_min) / (lambda_max + lambda_min) below which the eigenvectors are
  // noise (their direction is undefined at an isotropic point).
  double degenerate_anisotropy = 1e-3;
  int max_steps = 100000;  // per direction
  // InvalidArgument naming "half_length", "step", "degenerate_anisotropy" or "max_steps".
  absl::Status Validate() const;
};

struct TensorLine {
  std::vector<Eigen::Vector2d> points;  // plane coordinates, from the backward end to the forward
  int64_t start_index = 0;              // points[start_index] is the start
  // Cumulative integral of sqrt(t^T T t) ds from points[0] (t the unit tangent): the
  // dissimilarity travelled along the line, in embedding units. One entry per point.
  std::vector<double> metric_length;
  double length = 0;  // arc length of the whole line (both directions), plane units
  TensorLineEnd backward_end = TensorLineEnd::kLength;  // at points.front()
  TensorLineEnd forward_end = TensorLineEnd::kLength;   // at points.back()
};

// The tensor line through `start`, forward along the chosen eigenvector at the start (e_min or
// e_max as DecomposeTensor signs it) and backward against it, each way up to half_length, by
// RK4 on the unit eigenvector field of TensorAt. A start in an invalid cell or at a degenerate
// point gives the start alone with both ends telling why. Near the edge the steps become Euler
// steps, and the step that would leave the plane is cut where it crosses the boundary.
// Errors: those of params.Validate(); InvalidArgument naming "start" when it is not finite or
// outside the plane.
absl::StatusOr<TensorLine> TraceTensorLine(const SimilarityField& field,
                                           const Eigen::Vector2d& start,
                                           const TensorLineParams& params);

}  // namespace clearflow::seeding
