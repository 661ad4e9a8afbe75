// Curve frames (curve_frames.h): transported normals stay perpendicular and do not twist; stream
// ribbons turn with the fluid, checked against solid-body rotation, where every material vector
// turns rigidly about the axis.
#include "common/math/curve_frames.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace clearflow::math {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

void ExpectUnitAndPerpendicular(const std::vector<Vec3f>& line, const std::vector<Vec3f>& normals) {
  ASSERT_EQ(normals.size(), line.size());
  const std::vector<Vec3f> t = PolylineTangents(line);
  for (size_t i = 0; i < line.size(); ++i) {
    EXPECT_NEAR(normals[i].norm(), 1.0f, 1e-5f) << i;
    EXPECT_NEAR(normals[i].dot(t[i]), 0.0f, 1e-5f) << i;
  }
}

TEST(CurveFrames, StraightLineKeepsItsNormal) {
  std::vector<Vec3f> line;
  for (int i = 0; i < 50; ++i) line.emplace_back(0.1f * i, 0.2f * i, -0.05f * i);
  const Vec3f first(0, 0, 1);
  const std::vector<Vec3f> n = TransportedNormals(line, first);
  ExpectUnitAndPerpendicular(line, n);
  for (const Vec3f& v : n) EXPECT_LT((v - n[0]).norm(), 1e-5f);
  // `first` made perpendicular to the line.
  const Vec3f t = line[1].normalized();
  EXPECT_LT((n[0] - (first - first.dot(t) * t).normalized()).norm(), 1e-5f);
}

TEST(CurveFrames, PlanarCurveKeepsTheOutOfPlaneNormal) {
  std::vector<Vec3f> line;  // a wiggle in the xy plane: the transported out-of-plane normal stays +z
  for (int i = 0; i <= 400; ++i) {
    const float x = 0.01f * i;
    line.emplace_back(x, 0.3f * std::sin(7 * x), 0);
  }
  const std::vector<Vec3f> n = TransportedNormals(line, Vec3f::UnitZ());
  ExpectUnitAndPerpendicular(line, n);
  for (const Vec3f& v : n) EXPECT_GT(v.z(), 0.99999f);
}

TEST(CurveFrames, DegenerateCurvesGiveFiniteNormals) {
  for (const std::vector<Vec3f>& line :
       {std::vector<Vec3f>{}, std::vector<Vec3f>{Vec3f(1, 2, 3)},
        std::vector<Vec3f>{Vec3f(1, 2, 3), Vec3f(1, 2, 3), Vec3f(1, 2, 4), Vec3f(1, 2, 4)}}) {
    const std::vector<Vec3f> n = StreamRibbonNormals(line, {}, {});
    ASSERT_EQ(n.size(), line.size());
    for (const Vec3f& v : n) EXPECT_TRUE(v.allFinite() && std::abs(v.norm() - 1) < 1e-5f);
  }
}

// Solid-body rotation about z at angular velocity w plus axial flow a: u = (-w y, w x, a),
// vorticity (0, 0, 2 w). A fluid element turns rigidly by w t about z, so a ribbon's normal, a
// material vector across the streamline, is its first normal turned by w t(s).
struct SolidBody {
  float w = 1.3f, a = 0.4f;
  Vec3f Velocity(const Vec3f& p) const { return Vec3f(-w * p.y(), w * p.x(), a); }
  Vec3f Vorticity() const { return Vec3f(0, 0, 2 * w); }
};

TEST(CurveFrames, StreamRibbonTurnsWithSolidBodyRotation) {
  const SolidBody flow;
  for (const float radius : {0.0f, 0.7f}) {  // the axis (a straight line) and a helix around it
    std::vector<Vec3f> line, velocity, vorticity;
    std::vector<float> time;
    const int n = 16000;  // the polyline's error shrinks as 1/n^2 (2.9e-3 at 4000 vertices)
    const float t_end = 2 * 2 * kPi / flow.w;  // two turns
    for (int i = 0; i <= n; ++i) {
      const float t = t_end * float(i) / float(n);
      const Vec3f p(radius * std::cos(flow.w * t), radius * std::sin(flow.w * t), flow.a * t);
      line.push_back(p);
      velocity.push_back(flow.Velocity(p));
      vorticity.push_back(flow.Vorticity());
      time.push_back(t);
    }
    const std::vector<Vec3f> normals = StreamRibbonNormals(line, velocity, vorticity);
    ExpectUnitAndPerpendicular(line, normals);
    float worst = 0;
    for (int i = 0; i <= n; ++i) {
      const Vec3f expected = Eigen::AngleAxisf(flow.w * time[size_t(i)], Vec3f::UnitZ()) * normals[0];
      worst = std::max(worst, (normals[size_t(i)] - expected).norm());
    }
    // (A twist rate off by a factor of 2 would be ~5 rad off after these two turns.)
    EXPECT_LT(worst, 2e-3f) << "radius " << radius;
    // Without the vorticity the ribbon does not follow the fluid (on the axis it does not turn).
    const std::vector<Vec3f> flat = StreamRibbonNormals(line, velocity, {});
    const Vec3f expected_end = Eigen::AngleAxisf(flow.w * time.back() * 0.25f, Vec3f::UnitZ()) * flat[0];
    if (radius == 0) {
      EXPECT_GT((flat[size_t(n / 4)] - expected_end).norm(), 0.5f);
    }
  }
}

}  // namespace
}  // namespace clearflow::math
