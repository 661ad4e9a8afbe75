// The seeding curves of expressive seeding (Paper E, step 6; thesis Fig. 4.12b), as plane
// coordinates on the similarity tensor field:
//  - curve 0: the tensor line through the point of interest along the MINIMUM eigenvector, so
//    that neighbouring streamlines of its surface are as similar as possible;
//  - for more surfaces: the tensor line through the point along the MAXIMUM eigenvector (towards
//    the most dissimilar streamlines), points spread along it, and a minimum-eigenvector tensor
//    line through each.
// "Spread" here is even in dissimilarity, not in length: the points sit at equal steps of the
// metric length  integral sqrt(t^T T t) ds  of the maximum line (the distance in the MDS space
// the line travels), one of them the point of interest. Where the flow changes pattern the
// metric length grows fast, so surfaces land one per pattern instead of bunching inside one.
#pragma once

#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "common/seeding/seeding_plane.h"
#include "common/seeding/similarity_tensor.h"
#include "common/seeding/tensor_line.h"

namespace clearflow::seeding {

struct SimilarityCurveParams {
  int count = 1;        // surfaces
  double width = 0.1;   // each curve's length (half each way from its point), length units
  double step = 0;      // tensor-line step; 0 = a quarter of the lattice spacing
};

struct SimilarityCurves {
  std::vector<std::vector<Eigen::Vector2d>> curves;  // plane coordinates; curve 0 through (0, 0)
  std::vector<Eigen::Vector2d> centres;              // the point each curve was traced from
  std::vector<Eigen::Vector2d> max_line;             // the maximum-eigenvector line (count > 1)
  // How each curve's ends were reached (TensorLineEndName), e.g. "edge" / "degenerate".
  std::vector<std::pair<std::string, std::string>> stops;
};

// InvalidArgument naming "count" (outside [1, 64]) or "width" (not finite and > 0);
// FailedPrecondition naming "point" when the tensor is undefined there (its streamline and its
// neighbours' are missing: the point is in a solid or at a wall). A curve traced from a
// degenerate point (isotropic tensor: no preferred direction) is the straight segment along the
// plane's u axis, and its stops say "degenerate".
absl::StatusOr<SimilarityCurves> TraceSimilarityCurves(const SimilarityField& field,
                                                       const SeedingPlane& plane,
                                                       const SimilarityCurveParams& params);

}  // namespace clearflow::seeding
