// Landmark MDS (de Silva & Tenenbaum 2004): classical MDS of the distances among L landmark points,
// then every other point placed by distance-based triangulation from its distances to the
// landmarks alone. Expressive seeding uses it when the dense streamlines are many: the exact
// Hausdorff matrix costs n^2 / 2 curve pairs, the landmark columns n x L (2,025 streamlines and 169
// landmarks: 12x fewer pairs). For points of a Euclidean space of at most k dimensions spanned by
// the landmarks it reproduces classical MDS exactly (up to a rigid motion); otherwise the
// embedding of the non-landmarks is the least-squares fit of their distances to the landmarks.
//
//   x_a = -1/2 L# (delta_a - delta_mean),  L# row j = v_j^T / sqrt(lambda_j),
// with (lambda_j, v_j) the landmark MDS eigenpairs, delta_a the squared distances from a to the
// landmarks and delta_mean the mean column of the landmarks' squared distances.
#pragma once

#include <cstdint>
#include <span>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "common/seeding/mds.h"

namespace clearflow::seeding {

// `to_landmarks`: n x L distances from every point to every landmark; `landmarks[l]`: the row of
// landmark l (so to_landmarks(landmarks[l], :) are the landmarks' own distances). The result has
// n rows; eigenvalues and dimensions are the landmark MDS's. InvalidArgument naming
// "to_landmarks" (non-finite or negative entries, fewer than 2 landmarks, a landmark row out of
// range) or the errors of ClassicalMds.
absl::StatusOr<MdsResult> LandmarkMds(const Eigen::MatrixXd& to_landmarks, std::span<const int64_t> landmarks,
                                      int k = kDefaultMdsDimensions, int threads = 0);

}  // namespace clearflow::seeding
