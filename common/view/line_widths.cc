#include "common/view/line_widths.h"

#include <cmath>

namespace clearflow::view {

float SceneDiagonal(std::span<const mesh::PolyData* const> items) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
  for (const mesh::PolyData* item : items)
    for (const auto& p : item->points)
      if (p.allFinite()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return lo.allFinite() ? (hi - lo).norm() : 1.0f;
}

}  // namespace clearflow::view
