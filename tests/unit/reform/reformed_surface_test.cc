#include "common/reform/reformed_surface.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "tests/unit/reform/map_jacobian_test_meshes.h"

namespace clearflow::reform {
namespace {

using testing::CylinderPatch;
using testing::Tuple3;

const mesh::DataArray& Array(const mesh::PolyData& m, const std::string& name) {
  const mesh::DataArray* a = m.FindPointArray(name);
  EXPECT_NE(a, nullptr) << name;
  static const mesh::DataArray kEmpty;
  return a ? *a : kEmpty;
}

void SetTensors(mesh::PolyData& m, const char* name, const std::vector<Eigen::Matrix3d>& t) {
  mesh::DataArray a{name, 9, {}};
  for (const Eigen::Matrix3d& s : t)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a.values.push_back(float(s(r, c)));
  m.point_data.push_back(std::move(a));
}

Eigen::Matrix2d Tuple4(const mesh::DataArray& a, int64_t i) {
  Eigen::Matrix2d s;
  s << a.values[4 * i], a.values[4 * i + 1], a.values[4 * i + 2], a.values[4 * i + 3];
  return s;
}

TEST(ReformedSurface, IsometricUnrollingKeepsTangentVectorsAndDropsNormalOnes) {
  CylinderPatch c = testing::MakeCylinderPatch();
  const size_t n = c.uv.size();
  // Tangent everywhere: along z (all facet normals are horizontal). At the middle column's
  // interior vertices also a circumferential part (tangent (0, 1, 0) there), and a radial
  // (normal) vector in `vorticity`.
  std::vector<Eigen::Vector3d> velocity(n, Eigen::Vector3d(0, 0, 1.5));
  std::vector<Eigen::Vector3d> vorticity(n, Eigen::Vector3d::Zero());
  const int64_t mid[2] = {CylinderPatch::Index(CylinderPatch::kMiddleColumn, 1),
                          CylinderPatch::Index(CylinderPatch::kMiddleColumn, 2)};
  for (int64_t i : mid) {
    velocity[size_t(i)] = {0, 2, 1};
    vorticity[size_t(i)] = {3, 0, 0};
  }
  testing::SetVectors(c.surface, "velocity", velocity);
  testing::SetVectors(c.surface, "vorticity", vorticity);
  c.surface.point_data.push_back({"pressure", 1, std::vector<float>(n, 7.f)});

  const absl::StatusOr<mesh::PolyData> out = ReformedSurface(c.surface, c.uv);
  ASSERT_TRUE(out.ok()) << out.status();
  ASSERT_EQ(out->points.size(), n);
  EXPECT_EQ(out->triangles, c.surface.triangles);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_FLOAT_EQ(out->points[i].x(), float(c.uv[i].x()));
    EXPECT_FLOAT_EQ(out->points[i].y(), float(c.uv[i].y()));
    EXPECT_EQ(out->points[i].z(), 0.f);
  }
  EXPECT_EQ(Array(*out, "pressure").values, std::vector<float>(n, 7.f));
  const mesh::DataArray& area = Array(*out, "metric_area");
  const mesh::DataArray& eig = Array(*out, "metric_eigenvalues");
  const mesh::DataArray& ur = Array(*out, "velocity_reformed");
  const mesh::DataArray& ratio = Array(*out, "tangential_ratio");
  EXPECT_EQ(ratio.values, Array(*out, "velocity_tangential_ratio").values);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(area.values[i], 1, 1e-6) << i;
    EXPECT_NEAR(eig.values[2 * i], 1, 1e-6);
    EXPECT_NEAR(eig.values[2 * i + 1], 1, 1e-6);
    EXPECT_NEAR(Tuple3(ur, int64_t(i)).norm(), velocity[i].norm(), 1e-6) << i;
    EXPECT_EQ(ur.values[3 * i + 2], 0.f);
    EXPECT_NEAR(ratio.values[i], 1, 1e-6) << i;
  }
  // u runs along +y at the middle column: (0, 2, 1) -> (2, 1).
  const mesh::DataArray& wr = Array(*out, "vorticity_reformed");
  const mesh::DataArray& wratio = Array(*out, "vorticity_tangential_ratio");
  for (int64_t i : mid) {
    EXPECT_NEAR(ur.values[3 * i], 2, 1e-6);
    EXPECT_NEAR(ur.values[3 * i + 1], 1, 1e-6);
    EXPECT_LT(Tuple3(wr, i).norm(), 1e-6);
    EXPECT_NEAR(wratio.values[i], 0, 1e-6);
  }
  // Zero vorticity elsewhere: nothing lost, ratio 1.
  EXPECT_EQ(wratio.values[0], 1.f);
  EXPECT_EQ(Tuple3(wr, 0).norm(), 0.0);
}

TEST(ReformedSurface, UniformScalingDoublesTheTangentialPart) {
  mesh::PolyData plane = testing::PlaneGrid(2, 2);
  testing::SetVectors(plane, "velocity",
                      std::vector<Eigen::Vector3d>(plane.points.size(), {1, 2, 3}));
  const absl::StatusOr<mesh::PolyData> out =
      ReformedSurface(plane, testing::PlaneUv(plane, 2 * Eigen::Matrix2d::Identity()));
  ASSERT_TRUE(out.ok()) << out.status();
  for (int64_t i = 0; i < out->NumPoints(); ++i) {
    EXPECT_NEAR(Array(*out, "metric_area").values[size_t(i)], 0.25, 1e-7);
    EXPECT_LT((Tuple3(Array(*out, "velocity_reformed"), i) - Eigen::Vector3d(2, 4, 0)).norm(),
              1e-6);
    EXPECT_NEAR(Array(*out, "tangential_ratio").values[size_t(i)], std::sqrt(5.0) / std::sqrt(14.0),
                1e-6);
  }
}

TEST(ReformedSurface, RigidRotationHasNoStrainInAnyLayout) {
  // u = w x x has the antisymmetric gradient [w]x; its strain rate (the symmetric part) is 0
  // and a mixed tensor that is 0 stays 0. The gradient itself reforms to the 2x2 rotation
  // block of the plane's layout.
  mesh::PolyData plane = testing::PlaneGrid(2, 2);
  const Eigen::Vector3d w(0.3, -0.2, 0.5);
  Eigen::Matrix3d grad;
  grad << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  const Eigen::Matrix3d strain = 0.5 * (grad + grad.transpose());
  const size_t n = plane.points.size();
  SetTensors(plane, "strain_rate", std::vector<Eigen::Matrix3d>(n, strain));
  SetTensors(plane, "velocity_gradient", std::vector<Eigen::Matrix3d>(n, grad));
  Eigen::Matrix2d a;
  a << 3, 1, 0, 1;  // sheared, stretched
  const absl::StatusOr<mesh::PolyData> out = ReformedSurface(plane, testing::PlaneUv(plane, a));
  ASSERT_TRUE(out.ok()) << out.status();
  const mesh::DataArray& s = Array(*out, "strain_rate_reformed");
  const mesh::DataArray& g = Array(*out, "velocity_gradient_reformed");
  ASSERT_EQ(s.components, 4);
  // J_fwd = A on the plane, J_inv = A^-1: the gradient's xy block conjugated by A.
  const Eigen::Matrix2d expected = a * grad.topLeftCorner<2, 2>() * a.inverse();
  for (size_t i = 0; i < n; ++i) {
    EXPECT_LT(Tuple4(s, int64_t(i)).norm(), 1e-12);
    EXPECT_LT((Tuple4(g, int64_t(i)) - expected).norm(), 1e-6);
  }
}

TEST(ReformedSurface, SymmetricStrainKeepsItsTangentialTraceAndEigenvalues) {
  // Sbar = J_fwd S J_inv is similar to P S P on the tangent plane, so its trace and
  // eigenvalues survive the reformation, isometric or not.
  Eigen::Matrix3d s;
  s << 2, 0.5, -1, 0.5, -3, 0.25, -1, 0.25, 1.5;
  CylinderPatch c = testing::MakeCylinderPatch();
  SetTensors(c.surface, "strain_rate", std::vector<Eigen::Matrix3d>(c.uv.size(), s));
  const absl::StatusOr<mesh::PolyData> cyl = ReformedSurface(c.surface, c.uv);
  ASSERT_TRUE(cyl.ok()) << cyl.status();
  for (int row : {1, 2}) {  // normal (1, 0, 0): the tangential block is rows/cols y, z
    const int64_t i = CylinderPatch::Index(CylinderPatch::kMiddleColumn, row);
    const Eigen::Matrix2d sbar = Tuple4(Array(*cyl, "strain_rate_reformed"), i);
    EXPECT_NEAR(sbar.trace(), s(1, 1) + s(2, 2), 1e-6);
    // Isometric and orthonormal: the block itself, in the frame (u, v) = (y, z).
    EXPECT_LT((sbar - s.bottomRightCorner<2, 2>()).norm(), 1e-6);
  }

  mesh::PolyData plane = testing::PlaneGrid(2, 2);
  SetTensors(plane, "strain_rate", std::vector<Eigen::Matrix3d>(plane.points.size(), s));
  Eigen::Matrix2d a;
  a << 3, 1, -0.5, 0.75;
  const absl::StatusOr<mesh::PolyData> out = ReformedSurface(plane, testing::PlaneUv(plane, a));
  ASSERT_TRUE(out.ok()) << out.status();
  const Eigen::Vector2d block_eig =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(s.topLeftCorner<2, 2>()).eigenvalues();
  for (int64_t i = 0; i < out->NumPoints(); ++i) {
    const Eigen::Matrix2d sbar = Tuple4(Array(*out, "strain_rate_reformed"), i);
    EXPECT_NEAR(sbar.trace(), s(0, 0) + s(1, 1), 1e-5);
    const Eigen::Vector2cd e = sbar.eigenvalues();
    const double lo = std::min(e[0].real(), e[1].real()), hi = std::max(e[0].real(), e[1].real());
    EXPECT_NEAR(lo, block_eig[0], 1e-5);
    EXPECT_NEAR(hi, block_eig[1], 1e-5);
    // S has a normal part (s_xz, s_yz, s_zz), so the ratio is below 1.
    EXPECT_LT(Array(*out, "strain_rate_tangential_ratio").values[size_t(i)], 0.99);
  }
}

TEST(TangentialRatio, TensorsAreTreatedLikeVectors) {
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d normal_only = Eigen::Matrix3d::Zero();
  normal_only(2, 2) = 4;
  EXPECT_NEAR(TangentialRatio(normal_only, n), 0, 1e-15);
  Eigen::Matrix3d tangent_only = Eigen::Matrix3d::Zero();
  tangent_only.topLeftCorner<2, 2>() << 1, 2, 2, -1;
  EXPECT_NEAR(TangentialRatio(tangent_only, n), 1, 1e-15);
  EXPECT_EQ(TangentialRatio(Eigen::Matrix3d::Zero().eval(), n), 1.0);
  EXPECT_NEAR(TangentialRatio(Eigen::Vector3d(3, 0, 4), n), 0.6, 1e-15);
}

TEST(ReformedSurface, NormalsAreNotReformed) {
  mesh::PolyData plane = testing::PlaneGrid(1, 1);
  testing::SetVectors(plane, "normals",
                      std::vector<Eigen::Vector3d>(plane.points.size(), {0, 0, 1}));
  const absl::StatusOr<mesh::PolyData> out =
      ReformedSurface(plane, testing::PlaneUv(plane, Eigen::Matrix2d::Identity()));
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->FindPointArray("normals_reformed"), nullptr);
  EXPECT_NE(out->FindPointArray("normals"), nullptr);
}

TEST(ReformedSurface, RejectsBadLayouts) {
  mesh::PolyData plane = testing::PlaneGrid(1, 1);
  std::vector<Eigen::Vector2d> uv = testing::PlaneUv(plane, Eigen::Matrix2d::Identity());
  const std::vector<Eigen::Vector2d> short_uv(uv.begin(), uv.end() - 1);
  absl::StatusOr<mesh::PolyData> out = ReformedSurface(plane, short_uv);
  EXPECT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(out.status().message().find("uv"), std::string::npos);
  EXPECT_NE(out.status().message().find("3 for 4"), std::string::npos) << out.status();

  uv[2].y() = std::numeric_limits<double>::quiet_NaN();
  out = ReformedSurface(plane, uv);
  EXPECT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(out.status().message().find("uv[2]"), std::string::npos) << out.status();

  uv[2].y() = 1;
  plane.point_data.push_back({"velocity", 3, std::vector<float>(5, 0.f)});
  out = ReformedSurface(plane, uv);
  EXPECT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(out.status().message().find("velocity"), std::string::npos) << out.status();
}

}  // namespace
}  // namespace clearflow::reform
