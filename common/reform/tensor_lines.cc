#include "common/reform/tensor_lines.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/LU>

#include "absl/strings/str_cat.h"
#include "common/reform/metric_tensor.h"
#include "common/status/field_violation.h"

namespace clearflow::reform {
namespace {

constexpr int kMaxLines = 10000;
constexpr int kHalvings = 4;            // how close a line comes to the boundary: h / 16
constexpr double kInsideSlack = 1e-10;  // barycentric slack, so shared edges are inside

struct FlatTriangle {
  std::array<int64_t, 3> v;
  Eigen::Vector2d p0;
  Eigen::Matrix2d to_bary;  // (b1, b2) = to_bary (p - p0)
};

// The flat triangles with a usable metric at all three corners, behind a uniform grid of their
// bounding boxes (about one triangle per cell), so locating a point costs a few tests.
class FlatField {
 public:
  FlatField(const mesh::PolyData& surface, std::span<const Eigen::Matrix2d> metric)
      : metric_(metric) {
    lo_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    hi_ = -lo_;
    double edge_sum = 0;
    for (const auto& tri : surface.triangles) {
      if (!Usable(surface, tri)) continue;
      std::array<Eigen::Vector2d, 3> p;
      for (int k = 0; k < 3; ++k) p[k] = surface.points[size_t(tri[k])].head<2>().cast<double>();
      Eigen::Matrix2d m;
      m.col(0) = p[1] - p[0];
      m.col(1) = p[2] - p[0];
      const double edge2 =
          std::max({m.col(0).squaredNorm(), m.col(1).squaredNorm(), (p[2] - p[1]).squaredNorm()});
      if (!(std::abs(m.determinant()) > 1e-12 * edge2)) continue;
      tris_.push_back({tri, p[0], m.inverse()});
      for (int k = 0; k < 3; ++k) {
        lo_ = lo_.cwiseMin(p[k]);
        hi_ = hi_.cwiseMax(p[k]);
        edge_sum += (p[(k + 1) % 3] - p[k]).norm();
      }
    }
    if (tris_.empty()) return;
    mean_edge_ = edge_sum / double(3 * tris_.size());
    BuildGrid(surface);
  }

  bool empty() const { return tris_.empty(); }
  double mean_edge() const { return mean_edge_; }
  const Eigen::Vector2d& lo() const { return lo_; }
  const Eigen::Vector2d& hi() const { return hi_; }

  // The interpolated metric at p, or false outside the usable triangles. `hint` is the last
  // triangle found, tried first (consecutive samples of a line mostly share one).
  bool Sample(const Eigen::Vector2d& p, int& hint, Eigen::Matrix2d* g) const {
    if (hint >= 0 && Interpolate(hint, p, g)) return true;
    if (!(p.x() >= lo_.x() && p.y() >= lo_.y() && p.x() <= hi_.x() && p.y() <= hi_.y()))
      return false;
    const int cell = CellOf(p);
    for (int i = cell_start_[size_t(cell)]; i < cell_start_[size_t(cell) + 1]; ++i) {
      const int t = cell_tris_[size_t(i)];
      if (t != hint && Interpolate(t, p, g)) {
        hint = t;
        return true;
      }
    }
    return false;
  }

 private:
  bool Usable(const mesh::PolyData& s, const std::array<int64_t, 3>& tri) const {
    for (int64_t i : tri) {
      if (i < 0 || size_t(i) >= s.points.size() || size_t(i) >= metric_.size()) return false;
      if (!metric_[size_t(i)].allFinite()) return false;
      if (!s.points[size_t(i)].head<2>().allFinite()) return false;
    }
    return true;
  }

  bool Interpolate(int t, const Eigen::Vector2d& p, Eigen::Matrix2d* g) const {
    const FlatTriangle& tri = tris_[size_t(t)];
    const Eigen::Vector2d b12 = tri.to_bary * (p - tri.p0);
    const double b0 = 1.0 - b12.x() - b12.y();
    if (b0 < -kInsideSlack || b12.x() < -kInsideSlack || b12.y() < -kInsideSlack) return false;
    *g = b0 * metric_[size_t(tri.v[0])] + b12.x() * metric_[size_t(tri.v[1])] +
         b12.y() * metric_[size_t(tri.v[2])];
    return true;
  }

  int CellOf(const Eigen::Vector2d& p) const {
    const int ix = std::clamp(int((p.x() - lo_.x()) / cell_size_.x()), 0, nx_ - 1);
    const int iy = std::clamp(int((p.y() - lo_.y()) / cell_size_.y()), 0, ny_ - 1);
    return iy * nx_ + ix;
  }

  void BuildGrid(const mesh::PolyData& surface) {
    const Eigen::Vector2d extent = (hi_ - lo_).cwiseMax(1e-300);
    const double per_side = std::sqrt(double(tris_.size()));
    const double aspect = std::sqrt(extent.x() / extent.y());
    nx_ = std::clamp(int(std::ceil(per_side * aspect)), 1, 1024);
    ny_ = std::clamp(int(std::ceil(per_side / aspect)), 1, 1024);
    cell_size_ = Eigen::Vector2d(extent.x() / nx_, extent.y() / ny_);
    // Two passes (count, then fill) give a compact cell -> triangles table.
    std::vector<std::array<int, 4>> ranges(tris_.size());
    cell_start_.assign(size_t(nx_) * size_t(ny_) + 1, 0);
    for (size_t t = 0; t < tris_.size(); ++t) {
      Eigen::Vector2d a = tris_[t].p0, b = a;
      for (int64_t v : tris_[t].v) {
        const Eigen::Vector2d p = surface.points[size_t(v)].head<2>().cast<double>();
        a = a.cwiseMin(p);
        b = b.cwiseMax(p);
      }
      const int c0 = CellOf(a), c1 = CellOf(b);
      ranges[t] = {c0 % nx_, c0 / nx_, c1 % nx_, c1 / nx_};
      for (int y = ranges[t][1]; y <= ranges[t][3]; ++y)
        for (int x = ranges[t][0]; x <= ranges[t][2]; ++x) ++cell_start_[size_t(y * nx_ + x) + 1];
    }
    for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    cell_tris_.resize(size_t(cell_start_.back()));
    std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (size_t t = 0; t < tris_.size(); ++t)
      for (int y = ranges[t][1]; y <= ranges[t][3]; ++y)
        for (int x = ranges[t][0]; x <= ranges[t][2]; ++x)
          cell_tris_[size_t(fill[size_t(y * nx_ + x)]++)] = int(t);
  }

  std::span<const Eigen::Matrix2d> metric_;
  std::vector<FlatTriangle> tris_;
  Eigen::Vector2d lo_, hi_, cell_size_;
  double mean_edge_ = 0;
  int nx_ = 1, ny_ = 1;
  std::vector<int> cell_start_, cell_tris_;
};

enum class ProbeState { kOk, kOutside, kDegenerate };
struct Probe {
  ProbeState state = ProbeState::kOutside;
  Eigen::Vector2d dir = Eigen::Vector2d::Zero();  // unit e0, turned to agree with `previous`
  double lambda0 = 0;
};

Probe ProbeDirection(const FlatField& field, const Eigen::Vector2d& p,
                     const Eigen::Vector2d& previous, double isotropy_tolerance, int& hint) {
  Probe out;
  Eigen::Matrix2d g;
  if (!field.Sample(p, hint, &g)) return out;
  const MetricEigen m = DecomposeMetric(g);
  if (!(m.lambda0 - m.lambda1 > isotropy_tolerance * (m.lambda0 + m.lambda1))) {
    out.state = ProbeState::kDegenerate;
    return out;
  }
  out.state = ProbeState::kOk;
  out.dir = m.e0.dot(previous) >= 0 ? m.e0 : Eigen::Vector2d(-m.e0);
  out.lambda0 = m.lambda0;
  return out;
}

struct HalfLine {
  std::vector<Eigen::Vector2d> points;  // after the seed
  std::vector<double> lambda0;
};

// One direction from the seed; `start` is the seed's probe, its dir the direction to go.
HalfLine TraceHalf(const FlatField& field, const Eigen::Vector2d& seed, Probe start, int hint,
                   const TensorLineParams& params, double step, double max_length) {
  HalfLine out;
  Eigen::Vector2d p = seed;
  Probe here = start;
  double length = 0;
  for (int n = 0; n < params.max_steps && length < max_length; ++n) {
    double h = std::min(step, max_length - length);
    bool advanced = false, degenerate = false;
    for (int halving = 0; halving <= kHalvings && !advanced && !degenerate; ++halving, h *= 0.5) {
      int try_hint = hint;
      const Probe mid = ProbeDirection(field, p + 0.5 * h * here.dir, here.dir,
                                       params.isotropy_tolerance, try_hint);
      if (mid.state != ProbeState::kOk) {
        degenerate = mid.state == ProbeState::kDegenerate;
        continue;
      }
      const Eigen::Vector2d next = p + h * mid.dir;
      const Probe there = ProbeDirection(field, next, mid.dir, params.isotropy_tolerance, try_hint);
      if (there.state != ProbeState::kOk) {
        degenerate = there.state == ProbeState::kDegenerate;
        continue;
      }
      p = next;
      here = there;
      hint = try_hint;
      length += h;
      out.points.push_back(p);
      out.lambda0.push_back(there.lambda0);
      advanced = true;
    }
    if (!advanced) break;
  }
  return out;
}

// The radical inverse of i in `base`: the Halton sequence's coordinate.
double RadicalInverse(uint64_t i, uint64_t base) {
  double inv = 1.0 / double(base), f = inv, r = 0;
  for (; i > 0; i /= base, f *= inv) r += f * double(i % base);
  return r;
}

}  // namespace

absl::Status TensorLineParams::Validate() const {
  if (!(step_fraction > 0 && step_fraction <= 1))
    return status::InvalidField("tensor_lines.step_fraction",
                                absl::StrCat("must be in (0, 1], got ", step_fraction));
  if (!(max_length >= 0 && std::isfinite(max_length)))
    return status::InvalidField("tensor_lines.max_length",
                                absl::StrCat("must be finite and >= 0, got ", max_length));
  if (max_steps < 1 || max_steps > 1000000)
    return status::InvalidField("tensor_lines.max_steps",
                                absl::StrCat("must be in [1, 1000000], got ", max_steps));
  if (!(isotropy_tolerance >= 0 && isotropy_tolerance < 1))
    return status::InvalidField("tensor_lines.isotropy_tolerance",
                                absl::StrCat("must be in [0, 1), got ", isotropy_tolerance));
  return absl::OkStatus();
}

absl::StatusOr<mesh::PolyData> MetricTensorLines(const mesh::PolyData& flat_surface,
                                                 std::span<const Eigen::Matrix2d> metric_per_point,
                                                 int num_lines, const TensorLineParams& params) {
  if (num_lines < 0 || num_lines > kMaxLines)
    return status::InvalidField("tensor_lines.num_lines",
                                absl::StrCat("must be in [0, ", kMaxLines, "], got ", num_lines));
  if (metric_per_point.size() != flat_surface.points.size())
    return status::InvalidField(
        "tensor_lines.metric_per_point",
        absl::StrCat("must hold one tensor per point: got ", metric_per_point.size(), " for ",
                     flat_surface.points.size(), " points"));
  if (absl::Status s = params.Validate(); !s.ok()) return s;

  mesh::PolyData out;
  const FlatField field(flat_surface, metric_per_point);
  if (field.empty() || num_lines == 0) {
    out.PointArray("sqrt_eigenvalue", 1);
    out.PointArray("line_id", 1);
    return out;
  }
  const Eigen::Vector2d extent = field.hi() - field.lo();
  const double step = params.step_fraction * field.mean_edge();
  const double max_length = params.max_length > 0 ? params.max_length : extent.norm();
  std::vector<float> sqrt_l0, line_id;
  const uint64_t max_candidates = 64 * uint64_t(num_lines) + 256;
  int lines = 0;
  for (uint64_t i = 1; i <= max_candidates && lines < num_lines; ++i) {
    const Eigen::Vector2d seed =
        field.lo() +
        Eigen::Vector2d(RadicalInverse(i, 2), RadicalInverse(i, 3)).cwiseProduct(extent);
    int hint = -1;
    Eigen::Matrix2d g;
    if (!field.Sample(seed, hint, &g)) continue;
    const Probe start =
        ProbeDirection(field, seed, DecomposeMetric(g).e0, params.isotropy_tolerance, hint);
    if (start.state != ProbeState::kOk) continue;
    const HalfLine ahead = TraceHalf(field, seed, start, hint, params, step, max_length);
    Probe back = start;
    back.dir = -start.dir;
    const HalfLine behind = TraceHalf(field, seed, back, hint, params, step, max_length);
    if (ahead.points.empty() && behind.points.empty()) continue;
    std::vector<int64_t> ids;
    auto add = [&](const Eigen::Vector2d& p, double l0) {
      ids.push_back(out.NumPoints());
      out.points.emplace_back(float(p.x()), float(p.y()), 0.f);
      sqrt_l0.push_back(float(std::sqrt(l0)));
      line_id.push_back(float(lines));
    };
    for (size_t k = behind.points.size(); k-- > 0;) add(behind.points[k], behind.lambda0[k]);
    add(seed, start.lambda0);
    for (size_t k = 0; k < ahead.points.size(); ++k) add(ahead.points[k], ahead.lambda0[k]);
    out.AddLine(ids);
    ++lines;
  }
  out.point_data.push_back({"sqrt_eigenvalue", 1, std::move(sqrt_l0)});
  out.point_data.push_back({"line_id", 1, std::move(line_id)});
  return out;
}

}  // namespace clearflow::reform
