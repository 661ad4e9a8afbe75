#include "common/view/view_sphere.h"

#include <cmath>
#include <numbers>

namespace clearflow::view {

std::vector<ViewAngles> FibonacciViews(int n) {
  std::vector<ViewAngles> views;
  if (n < 1) return views;
  const double golden_angle_deg = 180.0 * (3.0 - std::sqrt(5.0));  // 137.5 degrees
  for (int k = 0; k < n; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / n;
    ViewAngles v;
    v.azimuth_deg = float(std::fmod(k * golden_angle_deg, 360.0));
    v.elevation_deg = float(std::asin(z) * 180.0 / std::numbers::pi);
    views.push_back(v);
  }
  return views;
}

}  // namespace clearflow::view
