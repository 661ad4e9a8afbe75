#include "server/render/shading_rate.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace clearflow::render {

double PixelsPerUnit(const Vec3f& lo, const Vec3f& hi, const Eigen::Matrix4f& view, const Eigen::Matrix4f& proj,
                     int height) {
  const double half_height = 0.5 * static_cast<double>(height);
  const bool orthographic = proj(3, 3) != 0.0f;  // perspective matrices have (0, 0, -1, 0) as last row
  if (orthographic) return half_height * static_cast<double>(proj(1, 1));
  // Nearest view depth of the box: the view-space z of its corners (the eye looks down -z).
  double nearest = std::numeric_limits<double>::max();
  for (int c = 0; c < 8; ++c) {
    const Vec3f p((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
    nearest = std::min(nearest, -static_cast<double>((view * p.homogeneous()).z()));
  }
  // A box around or behind the eye: some triangle may be arbitrarily close, so call it huge.
  if (!(nearest > 1e-6)) return std::numeric_limits<double>::infinity();
  return half_height * static_cast<double>(proj(1, 1)) / nearest;
}

bool UseVertexLighting(Lighting mode, double mean_triangle_area, double pixels_per_unit) {
  switch (mode) {
    case Lighting::kPerPixel:
      return false;
    case Lighting::kPerVertex:
      return true;
    case Lighting::kAuto:
      break;
  }
  const double pixels = mean_triangle_area * pixels_per_unit * pixels_per_unit;
  return std::isfinite(pixels) && pixels < kVertexLightingMaxPixels;
}

}  // namespace clearflow::render
