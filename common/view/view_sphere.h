// View sets: directions spread evenly over the sphere around a scene, as orbit-camera angles.
#pragma once

#include <vector>

namespace clearflow::view {

struct ViewAngles {
  float azimuth_deg = 0;    // about +z from +x, in [0, 360)
  float elevation_deg = 0;  // above the xy plane, in (-90, 90)
};

// n directions on a Fibonacci sphere (golden-angle spiral): direction k has height
// z = 1 - (2k + 1) / n and azimuth k times the golden angle, so every direction stands for an
// equal area of the sphere (n >= 1; none lies on a pole, where the orbit camera's up flips).
std::vector<ViewAngles> FibonacciViews(int n);

}  // namespace clearflow::view
