#include "common/reform/metric_tensor.h"

#include <cmath>
#include <limits>

namespace clearflow::reform {

Eigen::Matrix2d MetricTensor(const Inverse& j_inv) { return j_inv.transpose() * j_inv; }

std::vector<Eigen::Matrix2d> MetricPerPoint(const PointMaps& maps) {
  std::vector<Eigen::Matrix2d> out(maps.inverse.size());
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = maps.valid[i] ? MetricTensor(maps.inverse[i])
                           : Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
  return out;
}

MetricEigen DecomposeMetric(const Eigen::Matrix2d& g) {
  const double a = g(0, 0), c = g(1, 1), b = 0.5 * (g(0, 1) + g(1, 0));
  const double mean = 0.5 * (a + c);
  // hypot avoids the cancellation of sqrt(mean^2 - det) for nearly isotropic tensors.
  const double radius = std::hypot(0.5 * (a - c), b);
  MetricEigen out;
  out.lambda0 = mean + radius;
  out.lambda1 = mean - radius;
  // The major axis makes the angle 0.5 atan2(2b, a - c) in (-90, 90] with the u axis. Adding +0
  // turns b = -0 into +0, so a vertical major axis gives angle +90, not -90.
  const double angle = 0.5 * std::atan2(2 * b + 0.0, a - c);
  out.e0 = Eigen::Vector2d(std::cos(angle), std::sin(angle));
  out.e1 = Eigen::Vector2d(-out.e0.y(), out.e0.x());
  const double det = a * c - b * b;
  out.area_change = det > 0 ? std::sqrt(det) : (std::isnan(det) ? det : 0.0);
  return out;
}

}  // namespace clearflow::reform
