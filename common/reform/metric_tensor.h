// The metric tensor of a planar reformation (thesis eq. 4.1): at a point of the flat surface,
//   gbar_ij = (dx_k / dxbar_i) (dx_k / dxbar_j) = (J_inv^T J_inv)_ij,   J_inv = dx / dxbar,
// a symmetric positive definite 2x2 tensor in uv coordinates. Its eigenvalues l0 >= l1 are the
// squared 3D lengths of unit uv steps along the eigenvectors e0, e1, so a layout that doubles
// lengths has l0 = l1 = 1/4, and areas relate as dA = dAbar sqrt(l0 l1).
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "common/reform/map_jacobian.h"

namespace clearflow::reform {

struct MetricEigen {
  double lambda0 = 0, lambda1 = 0;  // lambda0 >= lambda1
  // Unit eigenvectors in uv. e0 = (cos a, sin a) with a in (-90, 90] degrees (so e0.x >= 0,
  // and e0 = (0, 1) when vertical); e1 is e0 turned by +90 degrees. An isotropic tensor has
  // e0 = (1, 0). Tensor lines restore the sign continuity this convention gives up.
  Eigen::Vector2d e0 = Eigen::Vector2d::UnitX(), e1 = Eigen::Vector2d::UnitY();
  double area_change = 0;  // sqrt(l0 l1) = sqrt(det g) = dA / dAbar (0 if det g < 0)
};

// g = J_inv^T J_inv.
Eigen::Matrix2d MetricTensor(const Inverse& j_inv);
// One per point of `maps` (NaN where the point's map is invalid).
std::vector<Eigen::Matrix2d> MetricPerPoint(const PointMaps& maps);
// Closed-form decomposition of the symmetric part of `g` (angle from atan2, no iteration, so
// it is exact for diagonal tensors). NaN entries give NaN results.
MetricEigen DecomposeMetric(const Eigen::Matrix2d& g);

}  // namespace clearflow::reform
