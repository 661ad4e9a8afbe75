#include "common/seeding/similarity_tensor.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"

namespace clearflow::seeding {
namespace {

// d X / d axis at node (i, j) along one lattice axis (di, dj = (1, 0) or (0, 1)), or nullopt
// when neither neighbour along it has a streamline.
std::optional<Eigen::VectorXd> AxisDerivative(const SeedingPlane& plane,
                                              const Eigen::MatrixXd& embedding,
                                              std::span<const int64_t> node_row, int i, int j,
                                              int di, int dj) {
  auto row = [&](int a, int b) -> int64_t {
    if (a < 0 || b < 0 || a >= plane.size || b >= plane.size) return -1;
    return node_row[size_t(plane.Index(a, b))];
  };
  const int64_t centre = row(i, j), next = row(i + di, j + dj), prev = row(i - di, j - dj);
  const double h = plane.Spacing();
  if (next >= 0 && prev >= 0)
    return ((embedding.row(next) - embedding.row(prev)) / (2 * h)).transpose();
  if (next >= 0) return ((embedding.row(next) - embedding.row(centre)) / h).transpose();
  if (prev >= 0) return ((embedding.row(centre) - embedding.row(prev)) / h).transpose();
  return std::nullopt;
}

}  // namespace

TensorEigen DecomposeTensor(const Eigen::Matrix2d& t) {
  const double a = t(0, 0), c = t(1, 1), b = 0.5 * (t(0, 1) + t(1, 0));
  const double mean = 0.5 * (a + c), radius = std::hypot(0.5 * (a - c), b);
  TensorEigen out;
  out.lambda_min = mean - radius;
  out.lambda_max = mean + radius;
  // The principal axis at angle theta, tan(2 theta) = 2b / (a - c), theta in (-pi/2, pi/2]:
  // stable for any ratio of b to a - c, and atan2(0, 0) = 0 gives the isotropic convention.
  const double theta = 0.5 * std::atan2(2 * b, a - c);
  out.e_max = {std::cos(theta), std::sin(theta)};
  out.e_min = {-out.e_max.y(), out.e_max.x()};
  return out;
}

absl::StatusOr<SimilarityField> ComputeSimilarityField(const SeedingPlane& plane,
                                                       const Eigen::MatrixXd& embedding,
                                                       std::span<const int64_t> node_row) {
  const int64_t nodes = plane.NumNodes();
  if (int64_t(node_row.size()) != nodes)
    return status::InvalidField("node_row", absl::StrCat("must have one entry per lattice node (",
                                                         nodes, "), got ", node_row.size()));
  for (int64_t n = 0; n < nodes; ++n) {
    const int64_t r = node_row[size_t(n)];
    if (r < -1 || r >= embedding.rows())
      return status::InvalidField(
          absl::StrCat("node_row[", n, "]"),
          absl::StrCat("must be -1 or an embedding row in [0, ", embedding.rows(), "), got ", r));
    if (r >= 0 && !embedding.row(r).allFinite())
      return status::InvalidField(absl::StrCat("embedding row ", r),
                                  absl::StrCat("must be finite (lattice node ", n, ")"));
  }
  SimilarityField field;
  field.plane = plane;
  field.tensor.assign(size_t(nodes), Eigen::Matrix2d::Zero());
  field.lambda_min.assign(size_t(nodes), 0.0);
  field.lambda_max.assign(size_t(nodes), 0.0);
  field.e_min.assign(size_t(nodes), Eigen::Vector2d::UnitY());
  field.e_max.assign(size_t(nodes), Eigen::Vector2d::UnitX());
  field.valid.assign(size_t(nodes), 0);
  for (int j = 0; j < plane.size; ++j)
    for (int i = 0; i < plane.size; ++i) {
      const size_t n = size_t(plane.Index(i, j));
      if (node_row[n] < 0) continue;
      const std::optional<Eigen::VectorXd> du =
          AxisDerivative(plane, embedding, node_row, i, j, 1, 0);
      const std::optional<Eigen::VectorXd> dv =
          AxisDerivative(plane, embedding, node_row, i, j, 0, 1);
      if (!du || !dv) continue;
      Eigen::Matrix2d t;
      t(0, 0) = du->squaredNorm();
      t(1, 1) = dv->squaredNorm();
      t(0, 1) = t(1, 0) = du->dot(*dv);
      const TensorEigen eig = DecomposeTensor(t);
      field.tensor[n] = t;
      field.lambda_min[n] = eig.lambda_min;
      field.lambda_max[n] = eig.lambda_max;
      field.e_min[n] = eig.e_min;
      field.e_max[n] = eig.e_max;
      field.valid[n] = 1;
    }
  return field;
}

std::optional<Eigen::Matrix2d> TensorAt(const SimilarityField& field, const Eigen::Vector2d& uv) {
  const SeedingPlane& plane = field.plane;
  if (!uv.allFinite() || !plane.Contains(uv) || int64_t(field.valid.size()) != plane.NumNodes())
    return std::nullopt;
  const double h = plane.Spacing();
  const double fu = (uv.x() + plane.half_side) / h, fv = (uv.y() + plane.half_side) / h;
  const int i = std::clamp(int(std::floor(fu)), 0, plane.size - 2);
  const int j = std::clamp(int(std::floor(fv)), 0, plane.size - 2);
  const double s = std::clamp(fu - i, 0.0, 1.0), t = std::clamp(fv - j, 0.0, 1.0);
  const size_t n00 = size_t(plane.Index(i, j)), n10 = size_t(plane.Index(i + 1, j));
  const size_t n01 = size_t(plane.Index(i, j + 1)), n11 = size_t(plane.Index(i + 1, j + 1));
  if (!(field.valid[n00] && field.valid[n10] && field.valid[n01] && field.valid[n11]))
    return std::nullopt;
  return ((1 - s) * (1 - t)) * field.tensor[n00] + (s * (1 - t)) * field.tensor[n10] +
         ((1 - s) * t) * field.tensor[n01] + (s * t) * field.tensor[n11];
}

mesh::PolyData PlaneToPolyData(const SeedingPlane& plane, const SimilarityField& field) {
  mesh::PolyData out;
  const int64_t nodes = plane.NumNodes();
  const bool matches = int64_t(field.valid.size()) == nodes && field.plane.size == plane.size;
  out.points.reserve(size_t(nodes));
  for (int j = 0; j < plane.size; ++j)
    for (int i = 0; i < plane.size; ++i) out.points.push_back(plane.Node(i, j).cast<float>());
  auto valid = [&](int i, int j) { return matches && field.valid[size_t(plane.Index(i, j))]; };
  for (int j = 0; j + 1 < plane.size; ++j)
    for (int i = 0; i + 1 < plane.size; ++i) {
      if (!(valid(i, j) && valid(i + 1, j) && valid(i, j + 1) && valid(i + 1, j + 1))) continue;
      const int64_t a = plane.Index(i, j), b = plane.Index(i + 1, j);
      const int64_t c = plane.Index(i + 1, j + 1), d = plane.Index(i, j + 1);
      out.triangles.push_back({a, b, c});  // counter-clockwise around the normal
      out.triangles.push_back({a, c, d});
    }
  // Each array is filled before the next is added: PointArray may move the earlier ones.
  auto fill_scalar = [&](const char* name, auto value) {
    mesh::DataArray& array = out.PointArray(name, 1);
    for (int64_t n = 0; n < nodes; ++n) array.values[size_t(n)] = matches ? float(value(n)) : 0.f;
  };
  fill_scalar("lambda_min", [&](int64_t n) { return field.lambda_min[size_t(n)]; });
  fill_scalar("lambda_max", [&](int64_t n) { return field.lambda_max[size_t(n)]; });
  fill_scalar("valid", [&](int64_t n) { return double(field.valid[size_t(n)]); });
  auto fill_vector = [&](const char* name, const std::vector<Eigen::Vector2d>& e) {
    mesh::DataArray& array = out.PointArray(name, 3);
    for (int64_t n = 0; n < nodes; ++n) {
      const Eigen::Vector3d w =
          matches && field.valid[size_t(n)]
              ? Eigen::Vector3d(e[size_t(n)].x() * plane.axis_u + e[size_t(n)].y() * plane.axis_v)
              : Eigen::Vector3d::Zero();
      for (int c = 0; c < 3; ++c) array.values[size_t(3 * n + c)] = float(w[c]);
    }
  };
  fill_vector("e_min", field.e_min);
  fill_vector("e_max", field.e_max);
  return out;
}

}  // namespace clearflow::seeding
