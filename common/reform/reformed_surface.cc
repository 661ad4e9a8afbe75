#include "common/reform/reformed_surface.h"

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "common/reform/metric_tensor.h"
#include "common/status/field_violation.h"

namespace clearflow::reform {
namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

// Replaces (or adds) a point array; the values are built first, so no reference into point_data is
// held across a push_back.
void SetArray(mesh::PolyData& poly, std::string name, int components, std::vector<float> values) {
  std::erase_if(poly.point_data, [&](const mesh::DataArray& a) { return a.name == name; });
  poly.point_data.push_back({std::move(name), components, std::move(values)});
}

absl::Status Validate(const mesh::PolyData& source, std::span<const Eigen::Vector2d> uv) {
  if (uv.size() != source.points.size())
    return status::InvalidField(
        "uv", absl::StrCat("must hold one point per surface point: got ", uv.size(), " for ",
                           source.points.size(), " points"));
  for (size_t i = 0; i < uv.size(); ++i)
    if (!uv[i].allFinite())
      return status::InvalidField(
          absl::StrCat("uv[", i, "]"),
          absl::StrCat("must be finite, got (", uv[i].x(), ", ", uv[i].y(), ")"));
  for (const mesh::DataArray& a : source.point_data)
    if (a.components <= 0 || a.values.size() != source.points.size() * size_t(a.components))
      return status::InvalidField(
          absl::StrCat("source.point_data['", a.name, "']"),
          absl::StrCat("must hold one tuple per point: ", a.values.size(), " values with ",
                       a.components, " components for ", source.points.size(), " points"));
  return absl::OkStatus();
}

void AddMetricArrays(const PointMaps& maps, mesh::PolyData& out) {
  const size_t n = maps.valid.size();
  std::vector<float> area(n, kNaNf), eig(2 * n, kNaNf), e0(3 * n, kNaNf), e1(3 * n, kNaNf);
  for (size_t i = 0; i < n; ++i) {
    if (!maps.valid[i]) continue;
    const MetricEigen m = DecomposeMetric(MetricTensor(maps.inverse[i]));
    area[i] = float(m.area_change);
    eig[2 * i] = float(m.lambda0);
    eig[2 * i + 1] = float(m.lambda1);
    for (int c = 0; c < 3; ++c) {
      e0[3 * i + c] = c < 2 ? float(m.e0[c]) : 0.f;
      e1[3 * i + c] = c < 2 ? float(m.e1[c]) : 0.f;
    }
  }
  SetArray(out, "metric_area", 1, std::move(area));
  SetArray(out, "metric_eigenvalues", 2, std::move(eig));
  SetArray(out, "metric_e0", 3, std::move(e0));
  SetArray(out, "metric_e1", 3, std::move(e1));
}

void AddVectorArrays(const mesh::DataArray& a, const PointMaps& maps, mesh::PolyData& out) {
  const size_t n = maps.valid.size();
  std::vector<float> reformed(3 * n, kNaNf), ratio(n, kNaNf);
  for (size_t i = 0; i < n; ++i) {
    if (!maps.valid[i]) continue;
    const Eigen::Vector3d u(a.values[3 * i], a.values[3 * i + 1], a.values[3 * i + 2]);
    const Eigen::Vector2d ubar = ReformVector(maps.forward[i], u);
    reformed[3 * i] = float(ubar.x());
    reformed[3 * i + 1] = float(ubar.y());
    reformed[3 * i + 2] = 0.f;
    ratio[i] = float(TangentialRatio(u, maps.normals[i]));
  }
  if (a.name == "velocity") SetArray(out, "tangential_ratio", 1, ratio);
  SetArray(out, a.name + "_reformed", 3, std::move(reformed));
  SetArray(out, a.name + "_tangential_ratio", 1, std::move(ratio));
}

void AddTensorArrays(const mesh::DataArray& a, const PointMaps& maps, mesh::PolyData& out) {
  const size_t n = maps.valid.size();
  std::vector<float> reformed(4 * n, kNaNf), ratio(n, kNaNf);
  for (size_t i = 0; i < n; ++i) {
    if (!maps.valid[i]) continue;
    Eigen::Matrix3d s;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) s(r, c) = a.values[9 * i + 3 * r + c];
    const Eigen::Matrix2d sbar = ReformMixedTensor(maps.forward[i], s, maps.inverse[i]);
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) reformed[4 * i + 2 * r + c] = float(sbar(r, c));
    ratio[i] = float(TangentialRatio(s, maps.normals[i]));
  }
  SetArray(out, a.name + "_reformed", 4, std::move(reformed));
  SetArray(out, a.name + "_tangential_ratio", 1, std::move(ratio));
}

}  // namespace

Eigen::Vector2d ReformVector(const Forward& forward, const Eigen::Vector3d& u) {
  return forward * u;
}

Eigen::Matrix2d ReformMixedTensor(const Forward& forward, const Eigen::Matrix3d& s,
                                  const Inverse& inverse) {
  return forward * s * inverse;
}

double TangentialRatio(const Eigen::Vector3d& u, const Eigen::Vector3d& normal) {
  const double len = u.norm();
  if (len == 0) return 1.0;
  return (u - u.dot(normal) * normal).norm() / len;
}

double TangentialRatio(const Eigen::Matrix3d& s, const Eigen::Vector3d& normal) {
  const double len = s.norm();
  if (len == 0) return 1.0;
  const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - normal * normal.transpose();
  return (p * s * p).norm() / len;
}

absl::StatusOr<mesh::PolyData> ReformedSurface(const mesh::PolyData& source,
                                               std::span<const Eigen::Vector2d> uv) {
  if (absl::Status s = Validate(source, uv); !s.ok()) return s;
  const PointMaps maps = ComputePointMaps(source, uv);
  mesh::PolyData out = source;  // cells and scalar arrays carry over unchanged
  for (size_t i = 0; i < uv.size(); ++i)
    out.points[i] = math::Vec3f(float(uv[i].x()), float(uv[i].y()), 0.f);
  AddMetricArrays(maps, out);
  for (const mesh::DataArray& a : source.point_data) {
    if (a.components == 3 && a.name != "normals" && a.name != "Normals")
      AddVectorArrays(a, maps, out);
    else if (a.components == 9)
      AddTensorArrays(a, maps, out);
  }
  return out;
}

}  // namespace clearflow::reform
