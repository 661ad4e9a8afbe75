#include "common/glyphs/coherency.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace clearflow::glyphs {
namespace {

// (3 mu - 1) / 2 for the largest eigenvalue mu of a mean dyad (trace 1).
double AxisCoherency(const math::Mat3& sum_of_dyads, int64_t count) {
  if (count <= 1) return 1.0;
  Eigen::SelfAdjointEigenSolver<math::Mat3> solver;
  solver.computeDirect(sum_of_dyads / double(count), Eigen::EigenvaluesOnly);
  const double mu = solver.eigenvalues()(2);  // ascending
  return std::clamp((3 * mu - 1) / 2, 0.0, 1.0);
}

}  // namespace

SampleFeature VectorFeature(const float* v) {
  SampleFeature f;
  const math::Vec3 u(v[0], v[1], v[2]);
  const double length = u.norm();
  f.magnitudes = {length, 0, 0};
  if (length > 0 && std::isfinite(length)) {
    f.axis_a = u / length;
    f.directional = true;
  }
  return f;
}

SampleFeature TensorFeature(const float* t, double isotropy_floor) {
  math::Mat3 m;
  m << t[0], t[1], t[2], t[3], t[4], t[5], t[6], t[7], t[8];
  const math::Mat3 symmetric = 0.5 * (m + m.transpose());
  Eigen::SelfAdjointEigenSolver<math::Mat3> solver;
  solver.computeDirect(symmetric);
  const math::Vec3 l = solver.eigenvalues();  // ascending
  SampleFeature f;
  f.magnitudes = {l(2), l(1), l(0)};
  if (l(2) - l(0) > isotropy_floor) {
    f.axis_a = solver.eigenvectors().col(2);
    f.axis_b = solver.eigenvectors().col(0);
    f.directional = true;
  }
  return f;
}

double FeatureScale(const SampleFeature& f, bool tensor) {
  if (!tensor) return f.magnitudes[0];
  return std::max({std::abs(f.magnitudes[0]), std::abs(f.magnitudes[1]),
                   std::abs(f.magnitudes[2])});
}

void CoherencyAccumulator::Add(const SampleFeature& f) {
  const int components = tensor_ ? 3 : 1;
  for (int k = 0; k < components; ++k) {
    if (count_ == 0) {
      min_[k] = max_[k] = f.magnitudes[k];
    } else {
      min_[k] = std::min(min_[k], f.magnitudes[k]);
      max_[k] = std::max(max_[k], f.magnitudes[k]);
    }
  }
  ++count_;
  if (!f.directional) return;
  ++directional_;
  if (tensor_) {
    dyad_a_ += f.axis_a * f.axis_a.transpose();
    dyad_b_ += f.axis_b * f.axis_b.transpose();
  } else {
    sum_a_ += f.axis_a;
  }
}

double CoherencyAccumulator::MagnitudeValue() const {
  if (count_ <= 1 || !(scale_ > 0)) return 1.0;
  double spread = 0;
  for (int k = 0; k < (tensor_ ? 3 : 1); ++k) spread = std::max(spread, max_[k] - min_[k]);
  return std::clamp(1.0 - spread / scale_, 0.0, 1.0);
}

double CoherencyAccumulator::OrientationValue() const {
  if (directional_ <= 1) return 1.0;
  if (!tensor_) return std::clamp(sum_a_.norm() / double(directional_), 0.0, 1.0);
  return std::min(AxisCoherency(dyad_a_, directional_), AxisCoherency(dyad_b_, directional_));
}

double CoherencyAccumulator::Value() const {
  switch (measure_) {
    case CoherencyMeasure::kMagnitude:
      return MagnitudeValue();
    case CoherencyMeasure::kOrientation:
      return OrientationValue();
    case CoherencyMeasure::kBoth:
      break;
  }
  return std::min(MagnitudeValue(), OrientationValue());
}

}  // namespace clearflow::glyphs
