// The similarity tensor field of expressive seeding (Paper E, thesis ch. 4 sec. 3): the seeding
// plane's lattice nodes map to the MDS embedding of their streamlines, (u, v) -> R^k; its
// Jacobian J (k x 2, by finite differences on the lattice) gives T = J^T J, a 2 x 2 tensor per
// length^2 whose minimum eigenvector points towards the most similar neighbouring streamline.
//
// Nodes without a streamline (seeds inside a solid, or leaving the domain at once) are missing:
// a derivative takes the central difference where both neighbours along its axis exist, the
// one-sided one where only one does, and the node is invalid when neither does.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "common/mesh/poly_data.h"
#include "common/seeding/seeding_plane.h"

namespace clearflow::seeding {

// The spectral decomposition of a symmetric 2 x 2 tensor: lambda_min <= lambda_max, unit
// eigenvectors with e_min = (-e_max.y, e_max.x) and e_max.x >= 0. An isotropic tensor (any
// direction is an eigenvector) gets e_max = (1, 0), e_min = (0, 1).
struct TensorEigen {
  double lambda_min = 0;
  double lambda_max = 0;
  Eigen::Vector2d e_min = Eigen::Vector2d::UnitY();
  Eigen::Vector2d e_max = Eigen::Vector2d::UnitX();
};
TensorEigen DecomposeTensor(const Eigen::Matrix2d& t);

// One entry per lattice node (index plane.Index(i, j)); invalid nodes hold a zero tensor, zero
// eigenvalues and the isotropic eigenvectors.
struct SimilarityField {
  SeedingPlane plane;                   // the lattice the field lives on (a copy)
  std::vector<Eigen::Matrix2d> tensor;  // T = J^T J, per length^2 (u, v are lengths)
  std::vector<double> lambda_min, lambda_max;
  std::vector<Eigen::Vector2d> e_min, e_max;  // in plane coordinates (u, v)
  std::vector<uint8_t> valid;                 // 1 where the node has a tensor
};

// The field of the map node -> embedding.row(node_row[node]) (node_row[node] = -1: no streamline).
// Errors: InvalidArgument naming "node_row" when its size is not plane.NumNodes() or an entry is
// outside [-1, embedding.rows()), "embedding" when an entry used is not finite.
absl::StatusOr<SimilarityField> ComputeSimilarityField(const SeedingPlane& plane,
                                                       const Eigen::MatrixXd& embedding,
                                                       std::span<const int64_t> node_row);

// The tensor at plane coordinates uv, bilinear in each component over the lattice cell holding
// uv (a cell edge or node belongs to both sides: the lower-left cell is taken, the last one at
// the plane's upper edges). nullopt when uv is outside the plane or a corner of the cell is
// invalid.
std::optional<Eigen::Matrix2d> TensorAt(const SimilarityField& field, const Eigen::Vector2d& uv);

// The plane as a triangulated grid at its 3-D position: every lattice node is a point (index
// plane.Index(i, j)), and each cell whose four corners are valid becomes two triangles, so the
// holes show where streamlines are missing. Point arrays: "lambda_min", "lambda_max" (1
// component), "e_min", "e_max" (3 components: the eigenvectors mapped into 3-D with axis_u and
// axis_v) and "valid" (0 or 1). `field` must have been computed on `plane`'s lattice (same size;
// a mismatching field is treated as all invalid).
mesh::PolyData PlaneToPolyData(const SeedingPlane& plane, const SimilarityField& field);

}  // namespace clearflow::seeding
