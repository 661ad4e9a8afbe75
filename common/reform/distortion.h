// Distortion figures of a planar layout of a triangle surface, defined exactly as the CGAL
// anchor computes them (../shared/anchors/algos/arap/cgal_param.cpp, RESULTS.md section 1), and
// the vertex error of a layout against a reference after the best rigid alignment.
#pragma once

#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "common/mesh/poly_data.h"

namespace clearflow::reform {

// Per triangle t: the 3D triangle flattened isometrically into its plane, J_t the 2x2 Jacobian
// of the affine map to uv, s1 >= s2 >= 0 its singular values, after the uv layout is scaled by
// one factor c = sqrt(sum A3 / sum |A2|) so that total uv area equals total 3D area.
//   area ratio     s1 s2 (= scaled |A2| / A3; 1: area preserving): plain mean, min, max
//   area symmetric max(s1 s2, 1 / (s1 s2)): mean, max
//   conformal      s1 / s2 (1: angle preserving): mean, max
//   flips          triangles whose uv orientation is opposite to that of the majority (the sign
//                  of the total signed uv area)
// Triangles with a zero 3D area or s2 = 0 (degenerate in 3D or in uv) count in no mean, min or
// max (as in the anchor), and one degenerate in 3D is no flip. With none left the figures are
// NaN. Preconditions: uv has one entry per surface point and the triangles index points
// (CheckReformable); otherwise every figure is NaN and flips is -1.
struct DistortionFigures {
  double area_ratio_mean = 0, area_ratio_min = 0, area_ratio_max = 0;
  double area_symmetric_mean = 0, area_symmetric_max = 0;
  double conformal_mean = 0, conformal_max = 0;
  int64_t flips = 0;
};

DistortionFigures MeasureDistortion(const mesh::PolyData& surface,
                                    std::span<const Eigen::Vector2d> uv);

struct AlignmentError {
  double rms = 0, max = 0;  // vertex distances, in uv units
};

// Moves uv onto reference by the rigid map (rotation, or rotation or reflection when
// allow_reflection, plus translation; no scale) that minimizes the summed squared distances
// (2D Kabsch / Procrustes, in closed form), then measures each vertex's distance. Different
// sizes give NaN; empty spans give zeros.
AlignmentError RigidAlignmentError(std::span<const Eigen::Vector2d> uv,
                                   std::span<const Eigen::Vector2d> reference,
                                   bool allow_reflection);

}  // namespace clearflow::reform
