#include "common/reform/distortion.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "tests/unit/reform/arap_reformation_test_surfaces.h"

namespace clearflow::reform {
namespace {

using testing::Grid;
using testing::GridUv;

// A 6 x 5 grid in the plane z = 0, then tilted out of it by a rotation (the metrics must work in
// each triangle's own plane).
constexpr int kNu = 6, kNv = 5;
const Eigen::Matrix3d kTilt =
    Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();

mesh::PolyData TiltedGrid() {
  return Grid(kNu, kNv,
              [](int i, int j) { return Eigen::Vector3d(kTilt * Eigen::Vector3d(i, 0.5 * j, 0)); });
}

std::vector<Eigen::Vector2d> AffineUv(const Eigen::Matrix2d& a, const Eigen::Vector2d& shift) {
  return GridUv(kNu, kNv, [&](int i, int j) {
    return Eigen::Vector2d(a * Eigen::Vector2d(i, 0.5 * j) + shift);
  });
}

TEST(MeasureDistortion, AffineMapHasItsSingularValues) {
  // Scale and shear: singular values s1, s2 of A, the same in every triangle. After the
  // global area normalisation (c = 1 / sqrt(s1 s2)) the area ratio is exactly 1.
  Eigen::Matrix2d a;
  a << 2.0, 0.7, 0.0, 0.8;
  const Eigen::Vector2d s = Eigen::JacobiSVD<Eigen::Matrix2d>(a).singularValues();
  const DistortionFigures d = MeasureDistortion(TiltedGrid(), AffineUv(a, {3, -1}));
  EXPECT_NEAR(d.area_ratio_mean, 1.0, 1e-6);
  EXPECT_NEAR(d.area_ratio_min, 1.0, 1e-6);
  EXPECT_NEAR(d.area_ratio_max, 1.0, 1e-6);
  EXPECT_NEAR(d.area_symmetric_mean, 1.0, 1e-6);
  EXPECT_NEAR(d.area_symmetric_max, 1.0, 1e-6);
  EXPECT_NEAR(d.conformal_mean, s(0) / s(1), 1e-5);
  EXPECT_NEAR(d.conformal_max, s(0) / s(1), 1e-5);
  EXPECT_EQ(d.flips, 0);
  // A mirror image is all one orientation: still no flips (the majority decides).
  Eigen::Matrix2d mirror = a;
  mirror.row(1) *= -1;
  const DistortionFigures m = MeasureDistortion(TiltedGrid(), AffineUv(mirror, {0, 0}));
  EXPECT_EQ(m.flips, 0);
  EXPECT_NEAR(m.conformal_max, s(0) / s(1), 1e-5);
}

TEST(MeasureDistortion, TwoTrianglesWithDifferentAreaRatios) {
  // Unit square split along (1, 0)-(0, 1); moving (1, 1) to (2, 2) in uv triples the second
  // triangle's area. Total 3D area 1, uv area 2: c^2 = 1/2, ratios 1/2 and 3/2.
  mesh::PolyData s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  s.triangles = {{0, 1, 2}, {1, 3, 2}};
  const std::vector<Eigen::Vector2d> uv = {{0, 0}, {1, 0}, {0, 1}, {2, 2}};
  const DistortionFigures d = MeasureDistortion(s, uv);
  EXPECT_NEAR(d.area_ratio_mean, 1.0, 1e-12);
  EXPECT_NEAR(d.area_ratio_min, 0.5, 1e-12);
  EXPECT_NEAR(d.area_ratio_max, 1.5, 1e-12);
  EXPECT_NEAR(d.area_symmetric_mean, (2.0 + 1.5) / 2, 1e-12);
  EXPECT_NEAR(d.area_symmetric_max, 2.0, 1e-12);
  // Triangle 2's Jacobian maps (1,0)->(1,0) + ... : J = [u3-u1, u2-u1] [x3-x1, x2-x1]^-1.
  Eigen::Matrix2d p, q;
  p << 1, -1, 2, 1;  // columns (2,2)-(1,0), (0,1)-(1,0)
  q << 0, -1, 1, 1;  // columns (1,1)-(1,0), (0,1)-(1,0)
  const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(p * q.inverse()).singularValues();
  EXPECT_NEAR(d.conformal_max, sv(0) / sv(1), 1e-12);
  EXPECT_NEAR(d.conformal_mean, (1.0 + sv(0) / sv(1)) / 2, 1e-12);
  EXPECT_EQ(d.flips, 0);
}

TEST(MeasureDistortion, CountsTrianglesAgainstTheMajority) {
  // A hexagonal fan; the centre moved to (2, 0) in uv lies right of the two rim edges at
  // (1, 0), so exactly those two triangles turn over.
  mesh::PolyData s;
  std::vector<Eigen::Vector2d> uv = {{0, 0}};
  s.points.push_back({0, 0, 0});
  for (int k = 0; k < 6; ++k) {
    const double a = testing::kPi / 3 * k;
    s.points.push_back(Eigen::Vector3f(float(std::cos(a)), float(std::sin(a)), 0.0f));
    uv.emplace_back(std::cos(a), std::sin(a));
  }
  for (int64_t k = 0; k < 6; ++k) s.triangles.push_back({0, 1 + k, 1 + (k + 1) % 6});
  EXPECT_EQ(MeasureDistortion(s, uv).flips, 0);
  uv[0] = {2, 0};
  EXPECT_EQ(MeasureDistortion(s, uv).flips, 2);
}

TEST(MeasureDistortion, DegenerateTrianglesCountInNoFigure) {
  mesh::PolyData s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  s.triangles = {{0, 1, 2}, {0, 3, 1}};  // the second is flat in 3D
  const std::vector<Eigen::Vector2d> uv = {{0, 0}, {1, 0}, {0, 1}, {5, -3}};
  const DistortionFigures d = MeasureDistortion(s, uv);
  EXPECT_TRUE(std::isfinite(d.area_ratio_mean) && std::isfinite(d.conformal_max));
  EXPECT_NEAR(d.conformal_max, 1.0, 1e-12);  // only the first triangle, mapped by a similarity
  EXPECT_EQ(d.flips, 0);
  // Wrong sizes or indices: NaN and flips -1, not a crash.
  EXPECT_TRUE(std::isnan(MeasureDistortion(s, std::span(uv).first(3)).area_ratio_mean));
  s.triangles[1][2] = 7;
  EXPECT_EQ(MeasureDistortion(s, uv).flips, -1);
}

TEST(RigidAlignmentError, RigidCopyIsZeroAndScaleShows) {
  std::vector<Eigen::Vector2d> reference = {{0, 0}, {2, 0}, {2, 1}, {0, 1}, {0.5, 0.3}};
  const Eigen::Rotation2Dd r(1.1);
  std::vector<Eigen::Vector2d> moved, mirrored, scaled;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& p : reference) centroid += p / double(reference.size());
  double rms_radius = 0;
  for (const auto& p : reference) {
    moved.push_back(r * p + Eigen::Vector2d(5, -7));
    mirrored.push_back(r * Eigen::Vector2d(p.x(), -p.y()) + Eigen::Vector2d(-1, 2));
    scaled.push_back(r * (centroid + 1.1 * (p - centroid)) + Eigen::Vector2d(3, 3));
    rms_radius += (p - centroid).squaredNorm() / double(reference.size());
  }
  rms_radius = std::sqrt(rms_radius);
  for (bool reflect : {false, true}) {
    const AlignmentError e = RigidAlignmentError(moved, reference, reflect);
    EXPECT_NEAR(e.rms, 0, 1e-12);
    EXPECT_NEAR(e.max, 0, 1e-12);
  }
  EXPECT_NEAR(RigidAlignmentError(mirrored, reference, true).rms, 0, 1e-12);
  EXPECT_GT(RigidAlignmentError(mirrored, reference, false).rms, 0.1);
  // A copy 1.1 times larger: the best rigid fit keeps the rotation, every point is 0.1 of its
  // distance from the centroid off.
  EXPECT_NEAR(RigidAlignmentError(scaled, reference, false).rms, 0.1 * rms_radius, 1e-12);
  EXPECT_TRUE(std::isnan(RigidAlignmentError(std::span(moved).first(2), reference, false).rms));
  EXPECT_EQ(RigidAlignmentError({}, {}, false).max, 0);
}

}  // namespace
}  // namespace clearflow::reform
