// The occlusion-complexity field of a surface (thesis ch. 4 sec. 2, Fig. 4.6). Most viewers orbit a
// camera about a pivot point, so a point p hides what lies behind it when p sits between the camera
// and the pivot. The degree of occlusion p induces is then the number of times the segment from p
// to the pivot crosses the surface, each crossing weighted by |cos| of the angle between the
// segment and the surface's normal there: a surface met edge-on (Fig. 4.6, p^h) hides almost
// nothing, and the weight keeps such grazing contacts from counting as layers. Two concentric
// spheres seen from outside: every point of the outer sphere gets 1 (the inner sphere lies between
// it and the centre), every point of the inner one 0.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "absl/status/statusor.h"
#include "common/splitting/surface_piece.h"

namespace clearflow::splitting {

// Per point of `piece`: the weighted crossings of the open segment (p, pivot) with the piece's own
// triangles (Embree all-hits queries through visibility::RayScene). Crossings within 1e-4 of the
// piece's diagonal of p are p's own triangles and do not count; a point at the pivot gets 0.
// Parallel over points (OpenMP, `threads` 0 = all). InvalidArgument when the pivot is not finite.
absl::StatusOr<std::vector<double>> ComputeComplexity(const SurfacePiece& piece, const Eigen::Vector3d& pivot,
                                                      int threads = 0);

}  // namespace clearflow::splitting
