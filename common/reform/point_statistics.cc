#include "common/reform/point_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "common/reform/family_members.h"
#include "common/reform/map_jacobian.h"
#include "common/status/field_violation.h"

namespace clearflow::reform {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::string_view kMagnitude = "_magnitude";

// How one member's values are read.
struct ScalarSource {
  const mesh::DataArray* array = nullptr;
  bool magnitude = false;
  const mesh::DataArray* alive = nullptr;

  double Value(size_t i) const {
    if (alive && alive->values[i * size_t(alive->components)] == 0) return kNaN;
    const size_t c = size_t(array->components);
    if (!magnitude) return array->values[i];
    double sum = 0;
    for (size_t k = 0; k < c; ++k)
      sum += double(array->values[c * i + k]) * array->values[c * i + k];
    return std::sqrt(sum);
  }
};

absl::StatusOr<ScalarSource> Resolve(const mesh::PolyData& m, size_t k, std::string_view name) {
  const std::string where = absl::StrCat("members[", k, "].point_data");
  ScalarSource out;
  out.alive = m.FindPointArray("alive");
  if (out.alive && (out.alive->components < 1 || out.alive->NumTuples() != m.NumPoints()))
    return status::InvalidField(absl::StrCat(where, "['alive']"), "must hold one tuple per point");
  if (const mesh::DataArray* a = m.FindPointArray(name)) {
    if (a->components != 1)
      return status::InvalidField(
          absl::StrCat(where, "['", std::string(name), "']"),
          absl::StrCat("must be a scalar, got ", a->components, " components (name '",
                       std::string(name), "_magnitude' for its norm)"));
    out.array = a;
  } else if (name.size() > kMagnitude.size() && name.ends_with(kMagnitude)) {
    out.array = m.FindPointArray(name.substr(0, name.size() - kMagnitude.size()));
    out.magnitude = true;
  }
  if (!out.array)
    return absl::NotFoundError(absl::StrCat(where, " has no array '", std::string(name), "'"));
  if (out.array->components < 1 || out.array->NumTuples() != m.NumPoints())
    return status::InvalidField(absl::StrCat(where, "['", out.array->name, "']"),
                                "must hold one tuple per point");
  return out;
}

// numpy.quantile's default ("linear"): sorted x, position h = (n - 1) p.
double Quantile(const std::vector<double>& sorted, double p) {
  const double h = double(sorted.size() - 1) * p;
  const size_t lo = size_t(std::floor(h));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - double(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

absl::StatusOr<PointStatistics> ComputePointStatistics(std::span<const mesh::PolyData> members,
                                                       std::string_view scalar) {
  std::vector<ScalarSource> sources;
  for (size_t k = 0; k < members.size(); ++k) {
    if (absl::Status s = CheckMemberPoints(k, members[k].points.size(), members[0].points.size());
        !s.ok())
      return s;
    absl::StatusOr<ScalarSource> s = Resolve(members[k], k, scalar);
    if (!s.ok()) return s.status();
    sources.push_back(*s);
  }
  const size_t np = members.empty() ? 0 : members[0].points.size();
  PointStatistics out;
  for (auto* v : {&out.mean, &out.median, &out.variance, &out.q1, &out.q3, &out.iqr})
    v->assign(np, kNaN);
  out.count.assign(np, 0);
  std::vector<double> values;
  for (size_t i = 0; i < np; ++i) {
    values.clear();
    for (const ScalarSource& s : sources)
      if (const double x = s.Value(i); !std::isnan(x)) values.push_back(x);
    if (values.empty()) continue;
    std::sort(values.begin(), values.end());
    const double n = double(values.size());
    double mean = 0;
    for (double x : values) mean += x;
    mean /= n;
    double var = 0;
    for (double x : values) var += (x - mean) * (x - mean);
    out.mean[i] = mean;
    out.variance[i] = var / n;
    out.median[i] = Quantile(values, 0.5);
    out.q1[i] = Quantile(values, 0.25);
    out.q3[i] = Quantile(values, 0.75);
    out.iqr[i] = out.q3[i] - out.q1[i];
    out.count[i] = int(values.size());
  }
  return out;
}

absl::StatusOr<mesh::PolyData> StatisticsGlyphSet(const mesh::PolyData& reference_member,
                                                  const PointStatistics& stats, int stride) {
  if (stride < 1) return status::InvalidField("stride", absl::StrCat("must be >= 1, got ", stride));
  const size_t np = reference_member.points.size();
  for (const auto* v :
       {&stats.mean, &stats.median, &stats.variance, &stats.q1, &stats.q3, &stats.iqr})
    if (v->size() != np)
      return status::InvalidField(
          "stats", absl::StrCat("must hold one entry per reference point: got ", v->size(), " for ",
                                np, " points"));
  if (stats.count.size() != np)
    return status::InvalidField("stats.count",
                                absl::StrCat("must hold one entry per reference point: got ",
                                             stats.count.size(), " for ", np, " points"));

  std::vector<Eigen::Vector3d> normals;
  const mesh::DataArray* given = reference_member.FindPointArray("normals");
  if (!given) given = reference_member.FindPointArray("Normals");
  if (given && given->components == 3 && given->NumTuples() == int64_t(np)) {
    normals.resize(np);
    for (size_t i = 0; i < np; ++i) {
      const Eigen::Vector3d n(given->values[3 * i], given->values[3 * i + 1],
                              given->values[3 * i + 2]);
      normals[i] = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Constant(kNaN);
    }
  } else {
    normals = VertexNormals(reference_member);
  }

  mesh::PolyData out;
  std::vector<size_t> picked;
  for (size_t i = 0; i < np; i += size_t(stride)) picked.push_back(i);
  const size_t n = picked.size();
  std::vector<float> mean(n), median(n), variance(n), std_dev(n), q1(n), q3(n), iqr(n), count(n),
      point_id(n), normal(3 * n);
  for (size_t g = 0; g < n; ++g) {
    const size_t i = picked[g];
    out.points.push_back(reference_member.points[i]);
    out.verts.push_back(int64_t(g));
    mean[g] = float(stats.mean[i]);
    median[g] = float(stats.median[i]);
    variance[g] = float(stats.variance[i]);
    std_dev[g] = float(std::sqrt(stats.variance[i]));
    q1[g] = float(stats.q1[i]);
    q3[g] = float(stats.q3[i]);
    iqr[g] = float(stats.iqr[i]);
    count[g] = float(stats.count[i]);
    point_id[g] = float(i);
    for (int c = 0; c < 3; ++c) normal[3 * g + size_t(c)] = float(normals[i][c]);
  }
  out.point_data = {{"mean", 1, std::move(mean)},
                    {"median", 1, std::move(median)},
                    {"variance", 1, std::move(variance)},
                    {"std_dev", 1, std::move(std_dev)},
                    {"q1", 1, std::move(q1)},
                    {"q3", 1, std::move(q3)},
                    {"iqr", 1, std::move(iqr)},
                    {"count", 1, std::move(count)},
                    {"point_id", 1, std::move(point_id)},
                    {"normals", 3, std::move(normal)}};
  return out;
}

}  // namespace clearflow::reform
