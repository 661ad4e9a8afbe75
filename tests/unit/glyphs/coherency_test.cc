#include "common/glyphs/coherency.h"

#include <cmath>

#include <gtest/gtest.h>

namespace clearflow::glyphs {
namespace {

double VectorCoherency(const std::vector<math::Vec3>& vs, CoherencyMeasure m, double scale) {
  CoherencyAccumulator acc(false, m, scale);
  for (const math::Vec3& v : vs) {
    const float f[3] = {float(v.x()), float(v.y()), float(v.z())};
    acc.Add(VectorFeature(f));
  }
  return acc.Value();
}

// A symmetric tensor with eigenvalues l and eigenvectors the columns of r.
std::array<float, 9> Tensor(const math::Vec3& l, const math::Mat3& r) {
  const math::Mat3 t = r * l.asDiagonal() * r.transpose();
  std::array<float, 9> out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[3 * i + j] = float(t(i, j));
  return out;
}

double TensorCoherency(const std::vector<std::array<float, 9>>& ts, CoherencyMeasure m,
                       double scale) {
  CoherencyAccumulator acc(true, m, scale);
  for (const auto& t : ts) acc.Add(TensorFeature(t.data(), 1e-9 * scale));
  return acc.Value();
}

TEST(Coherency, OneSampleAndEqualSamplesAreFullyCoherent) {
  for (CoherencyMeasure m :
       {CoherencyMeasure::kMagnitude, CoherencyMeasure::kOrientation, CoherencyMeasure::kBoth}) {
    EXPECT_DOUBLE_EQ(VectorCoherency({{1, 2, 3}}, m, 5), 1.0);
    EXPECT_NEAR(VectorCoherency({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}}, m, 5), 1.0, 1e-12);
  }
}

TEST(Coherency, VectorMagnitudeIsOneMinusTheNormalizedSpread) {
  // |v| = 1, 2, 4 over a scale of 10: 1 - 3 / 10, whatever the directions.
  EXPECT_NEAR(VectorCoherency({{1, 0, 0}, {0, 2, 0}, {0, 0, -4}}, CoherencyMeasure::kMagnitude, 10),
              0.7, 1e-7);
  // Spread larger than the scale clamps at 0.
  EXPECT_DOUBLE_EQ(VectorCoherency({{0, 0, 0}, {20, 0, 0}}, CoherencyMeasure::kMagnitude, 10), 0.0);
}

TEST(Coherency, VectorOrientationIsTheMeanResultantLength) {
  EXPECT_NEAR(VectorCoherency({{1, 0, 0}, {-3, 0, 0}}, CoherencyMeasure::kOrientation, 3), 0.0, 1e-12);
  // Two unit directions 90 degrees apart: |(1, 1, 0)| / 2.
  EXPECT_NEAR(VectorCoherency({{2, 0, 0}, {0, 5, 0}}, CoherencyMeasure::kOrientation, 5),
              std::sqrt(2.0) / 2, 1e-7);
  // Magnitudes do not matter; zero vectors have no direction and do not count.
  EXPECT_NEAR(VectorCoherency({{1, 0, 0}, {9, 0, 0}, {0, 0, 0}}, CoherencyMeasure::kOrientation, 9),
              1.0, 1e-12);
  // Both: the smaller of the two.
  EXPECT_NEAR(VectorCoherency({{1, 0, 0}, {0, 1, 0}}, CoherencyMeasure::kBoth, 1), std::sqrt(2.0) / 2,
              1e-7);
  EXPECT_NEAR(VectorCoherency({{1, 0, 0}, {4, 0, 0}}, CoherencyMeasure::kBoth, 10), 0.7, 1e-7);
}

TEST(Coherency, TensorEigenvectorsHaveNoSign) {
  const math::Vec3 l(3, 1, -4);
  const math::Mat3 r = math::Mat3::Identity();
  math::Mat3 flipped = r;
  flipped.col(0) *= -1;  // the same tensor: coherency must not see the flip
  const auto t = Tensor(l, r), u = Tensor(l, flipped);
  EXPECT_NEAR(TensorCoherency({t, u}, CoherencyMeasure::kOrientation, 4), 1.0, 1e-6);
  EXPECT_NEAR(TensorCoherency({t, u}, CoherencyMeasure::kMagnitude, 4), 1.0, 1e-6);
}

TEST(Coherency, TensorAxesSpreadEvenlyAreIncoherent) {
  // Major axes along x, y, z in turn: the mean dyad is I/3, mu = 1/3, coherency 0.
  const math::Vec3 l(2, 0, -2);
  math::Mat3 ry, rz;
  ry << 0, 1, 0, 1, 0, 0, 0, 0, 1;  // swaps x and y
  rz << 0, 0, 1, 0, 1, 0, 1, 0, 0;  // swaps x and z
  const auto a = Tensor(l, math::Mat3::Identity()), b = Tensor(l, ry), c = Tensor(l, rz);
  EXPECT_NEAR(TensorCoherency({a, b, c}, CoherencyMeasure::kOrientation, 2), 0.0, 1e-6);
  // The eigenvalues are equal, so in magnitude they are coherent.
  EXPECT_NEAR(TensorCoherency({a, b, c}, CoherencyMeasure::kMagnitude, 2), 1.0, 1e-6);
  EXPECT_NEAR(TensorCoherency({a, b, c}, CoherencyMeasure::kBoth, 2), 0.0, 1e-6);
}

TEST(Coherency, TensorMagnitudeIsTheWorstEigenvalueSpread) {
  const math::Mat3 r = math::Mat3::Identity();
  // l1: 3 vs 3, l2: 1 vs 0, l3: -4 vs -2 -> spread 2 over a scale of 4.
  const auto a = Tensor({3, 1, -4}, r), b = Tensor({3, 0, -2}, r);
  EXPECT_NEAR(TensorCoherency({a, b}, CoherencyMeasure::kMagnitude, 4), 0.5, 1e-6);
  // A 30-degree turn of the major axis about z: mu = cos^2(15 deg) ... exactly (1 + cos 30) / 2.
  const double angle = M_PI / 6;
  math::Mat3 turned;
  turned << std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle), 0, 0, 0, 1;
  const auto c = Tensor({3, 1, -4}, turned);
  CoherencyAccumulator major(true, CoherencyMeasure::kOrientation, 4);
  major.Add(TensorFeature(a.data(), 0));
  major.Add(TensorFeature(c.data(), 0));
  const double mu = (1 + std::cos(angle)) / 2;
  // e3 (z) does not move, so the major axis decides.
  EXPECT_NEAR(major.Value(), (3 * mu - 1) / 2, 1e-6);
}

}  // namespace
}  // namespace clearflow::glyphs
