#include "common/seeding/edmunds.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"

namespace clearflow::seeding {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Polyline2 = std::vector<Vec2>;

std::string Str(const Vec3& p) { return absl::StrCat("(", p.x(), ", ", p.y(), ", ", p.z(), ")"); }

bool SampleAt(const integrate::VelocitySource& source, const Vec3& p, double t, Vec3* u) {
  return source.Sample(p, t, u) == field::SampleOutcome::kInside;
}

// The smallest spacing over the axes that have extent (a 2D dataset's flat axis has none).
double SmallestSpacing(const field::UniformGrid& grid) {
  const math::Index3 dims = grid.Dims();
  double h = HUGE_VAL;
  for (int a = 0; a < 3; ++a)
    if (dims[a] > 1) h = std::min(h, grid.spacing[a]);
  return std::isfinite(h) ? h : grid.spacing.minCoeff();
}

// ---- Edmunds 2011: iso-lines of s on the lattice -------------------------------------------

// s = u . n at the lattice nodes; nullopt where the source has no velocity.
std::vector<std::optional<double>> NodeValues(const integrate::VelocitySource& source,
                                              const SeedingPlane& plane, double t) {
  const std::vector<Vec3> nodes = plane.Nodes();
  std::vector<std::optional<double>> s(nodes.size());
  for (size_t k = 0; k < nodes.size(); ++k) {
    Vec3 u;
    if (SampleAt(source, nodes[k], t, &u)) s[k] = u.dot(plane.normal);
  }
  return s;
}

// Marching squares at level c, the segments chained into polylines in plane coordinates. A
// crossing point is named by the lattice edge it lies on (horizontal edges first, then
// vertical), so two cells that share an edge share the point and chaining is exact.
class IsoLines {
 public:
  IsoLines(const SeedingPlane& plane, const std::vector<std::optional<double>>& s, double c)
      : plane_(plane), s_(s), c_(c), k_(plane.size) {}

  // Each polyline with whether it is closed (a closed one does not repeat its first point).
  std::vector<std::pair<Polyline2, bool>> Extract() {
    for (int j = 0; j + 1 < k_; ++j)
      for (int i = 0; i + 1 < k_; ++i) AddCell(i, j);
    return Chain();
  }

 private:
  bool Above(int i, int j) const { return *s_[size_t(plane_.Index(i, j))] >= c_; }
  int64_t HorizontalEdge(int i, int j) const { return int64_t(j) * (k_ - 1) + i; }
  int64_t VerticalEdge(int i, int j) const {
    return int64_t(k_) * (k_ - 1) + int64_t(i) * (k_ - 1) + j;
  }
  // The crossing on the edge from node a to node b (one above c, one below).
  Vec2 Crossing(int ia, int ja, int ib, int jb) const {
    const double va = *s_[size_t(plane_.Index(ia, ja))], vb = *s_[size_t(plane_.Index(ib, jb))];
    const double w = (c_ - va) / (vb - va);
    return plane_.NodeUv(ia, ja) + w * (plane_.NodeUv(ib, jb) - plane_.NodeUv(ia, ja));
  }
  int64_t Point(int64_t edge, const Vec2& uv) {
    auto [it, inserted] = point_of_edge_.emplace(edge, int64_t(points_.size()));
    if (inserted) points_.push_back(uv), segments_at_.emplace_back();
    return it->second;
  }
  void AddSegment(int64_t a, int64_t b) {
    segments_at_[size_t(a)].push_back(segments_.size());
    segments_at_[size_t(b)].push_back(segments_.size());
    segments_.push_back({a, b});
  }

  void AddCell(int i, int j) {
    for (auto [a, b] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}})
      if (!s_[size_t(plane_.Index(i + a, j + b))]) return;  // a missing corner: no iso-line here
    const bool c0 = Above(i, j), c1 = Above(i + 1, j), c2 = Above(i + 1, j + 1),
               c3 = Above(i, j + 1);
    // Edges: 0 bottom (c0 c1), 1 right (c1 c2), 2 top (c3 c2), 3 left (c0 c3).
    std::optional<int64_t> e[4];
    if (c0 != c1) e[0] = Point(HorizontalEdge(i, j), Crossing(i, j, i + 1, j));
    if (c1 != c2) e[1] = Point(VerticalEdge(i + 1, j), Crossing(i + 1, j, i + 1, j + 1));
    if (c3 != c2) e[2] = Point(HorizontalEdge(i, j + 1), Crossing(i, j + 1, i + 1, j + 1));
    if (c0 != c3) e[3] = Point(VerticalEdge(i, j), Crossing(i, j, i, j + 1));
    std::vector<int64_t> crossed;
    for (const auto& x : e)
      if (x) crossed.push_back(*x);
    if (crossed.size() == 2) {
      AddSegment(crossed[0], crossed[1]);
    } else if (crossed.size() == 4) {
      // A saddle (c0 == c2 != c1 == c3): the bilinear centre value says whether c0 and c2 are
      // joined through the middle (then the lines cut off c1 and c3) or separated.
      const double centre =
          0.25 * (*s_[size_t(plane_.Index(i, j))] + *s_[size_t(plane_.Index(i + 1, j))] +
                  *s_[size_t(plane_.Index(i + 1, j + 1))] + *s_[size_t(plane_.Index(i, j + 1))]);
      if ((centre >= c_) == c0) {
        AddSegment(*e[0], *e[1]), AddSegment(*e[2], *e[3]);
      } else {
        AddSegment(*e[0], *e[3]), AddSegment(*e[1], *e[2]);
      }
    }
  }

  // Every point has at most two segments (its edge has at most two cells); walk from each
  // unvisited segment both ways.
  std::vector<std::pair<Polyline2, bool>> Chain() {
    std::vector<bool> used(segments_.size(), false);
    std::vector<std::pair<Polyline2, bool>> out;
    auto walk = [&](int64_t from, size_t seg, std::vector<int64_t>* ids) {
      while (true) {
        used[seg] = true;
        const int64_t next = segments_[seg][0] == from ? segments_[seg][1] : segments_[seg][0];
        ids->push_back(next);
        std::optional<size_t> more;
        for (size_t s : segments_at_[size_t(next)])
          if (!used[s]) more = s;
        if (!more) return;
        from = next, seg = *more;
      }
    };
    for (size_t s = 0; s < segments_.size(); ++s) {
      if (used[s]) continue;
      std::vector<int64_t> forward{segments_[s][0]}, backward;
      walk(segments_[s][0], s, &forward);
      const bool closed = forward.size() > 2 && forward.back() == forward.front();
      if (closed) {
        forward.pop_back();
      } else {
        for (size_t t : segments_at_[size_t(segments_[s][0])])
          if (!used[t]) walk(segments_[s][0], t, &backward);
      }
      Polyline2 line;
      for (auto it = backward.rbegin(); it != backward.rend(); ++it) line.push_back(points_[*it]);
      for (int64_t id : forward) line.push_back(points_[size_t(id)]);
      // A level through a node puts equal points on the node's edges: drop the repeats.
      Polyline2 clean;
      for (const Vec2& p : line)
        if (clean.empty() || (p - clean.back()).norm() > 1e-12 * plane_.half_side)
          clean.push_back(p);
      out.emplace_back(std::move(clean), closed);
    }
    return out;
  }

  const SeedingPlane& plane_;
  const std::vector<std::optional<double>>& s_;
  double c_;
  int k_;
  std::vector<Vec2> points_;
  std::vector<std::vector<size_t>> segments_at_;
  std::vector<std::array<int64_t, 2>> segments_;
  std::unordered_map<int64_t, int64_t> point_of_edge_;
};

// The point of `line` (segments [k, k + 1], and the closing one when closed) nearest `q`.
struct Nearest {
  double distance = HUGE_VAL;
  size_t segment = 0;  // the segment from vertex `segment` to the next one
  Vec2 point = Vec2::Zero();
};

Nearest NearestOn(const Polyline2& line, bool closed, const Vec2& q) {
  Nearest best;
  if (line.size() == 1) return {(line[0] - q).norm(), 0, line[0]};
  const size_t n = line.size(), segments = closed ? n : n - 1;
  for (size_t k = 0; k < segments; ++k) {
    const Vec2 &a = line[k], &b = line[(k + 1) % n];
    const double l2 = (b - a).squaredNorm();
    const double w = l2 > 0 ? std::clamp((q - a).dot(b - a) / l2, 0.0, 1.0) : 0.0;
    const Vec2 x = a + w * (b - a);
    if ((x - q).norm() < best.distance) best = {(x - q).norm(), k, x};
  }
  return best;
}

// The piece of `line` within arc length `half` of `at` on each side (a closed loop: within half
// its perimeter), in order.
Polyline2 Trim(const Polyline2& line, bool closed, const Nearest& at, double half) {
  const size_t n = line.size();
  if (n < 2) return line;
  if (closed) {
    double perimeter = 0;
    for (size_t k = 0; k < n; ++k) perimeter += (line[(k + 1) % n] - line[k]).norm();
    half = std::min(half, 0.5 * perimeter);
  }
  // Walks from `at` through the vertices in `step` order (+1: from at.segment + 1, -1: from
  // at.segment) until `half` is spent or an open end is reached.
  auto walk = [&](int step) {
    Polyline2 out;
    Vec2 current = at.point;
    double left = half;
    int64_t next = step > 0 ? int64_t(at.segment) + 1 : int64_t(at.segment);
    for (size_t visited = 0; visited <= n && left > 0; ++visited) {
      if (!closed && (next < 0 || next >= int64_t(n))) break;
      const Vec2& v = line[size_t((next % int64_t(n) + int64_t(n)) % int64_t(n))];
      const double d = (v - current).norm();
      if (d >= left) {
        out.push_back(current + (left / d) * (v - current));
        break;
      }
      out.push_back(v);
      left -= d, current = v, next += step;
    }
    return out;
  };
  Polyline2 backward = walk(-1), forward = walk(+1);
  Polyline2 out(backward.rbegin(), backward.rend());
  out.push_back(at.point);
  out.insert(out.end(), forward.begin(), forward.end());
  Polyline2 clean;
  for (const Vec2& p : out)
    if (clean.empty() || (p - clean.back()).norm() > 1e-12 * (half + 1e-300)) clean.push_back(p);
  return clean;
}

// The levels in slot order: s0, then s0 + k delta for k = +1, -1, +2, -2, ... inside (lo, hi).
std::vector<std::pair<double, int>> Levels(double s0, double lo, double hi, int count) {
  std::vector<std::pair<double, int>> levels{{s0, 0}};
  const double delta = (hi - lo) / (count + 1);
  if (!(delta > 0)) return levels;
  for (int k = 1; k <= count + 1 && int(levels.size()) < count; ++k)
    for (int sign : {+1, -1}) {
      const double c = s0 + sign * k * delta;
      if (c > lo && c < hi && int(levels.size()) < count)
        levels.push_back({c, sign > 0 ? 2 * k - 1 : 2 * k});
    }
  return levels;
}

// ---- Edmunds 2012: the curvature field ------------------------------------------------------

enum class Field { kCurvature, kBinormal };

// The unit direction of `field` at p (sign free), or nullopt where it is undefined.
class Directions {
 public:
  Directions(const integrate::VelocitySource& source, double t) : source_(source), t_(t) {
    const field::UniformGrid& grid = source.Grid();
    min_curvature_ = 1e-3 / std::max((grid.BoundsMax() - grid.BoundsMin()).norm(), 1e-300);
  }

  std::optional<Vec3> At(const Vec3& p, Field field) const {
    Vec3 u;
    if (!SampleAt(source_, p, t_, &u)) return std::nullopt;
    absl::StatusOr<Vec3> kappa = CurvatureVector(source_, p, t_);
    if (!kappa.ok() || !(kappa->norm() >= min_curvature_)) return std::nullopt;
    const Vec3 d = field == Field::kCurvature ? *kappa : Vec3(u.cross(*kappa));
    const double length = d.norm();
    if (!(length > 0) || !std::isfinite(length)) return std::nullopt;
    return Vec3(d / length);
  }
  // At(p) with its sign turned to agree with `previous`.
  std::optional<Vec3> Along(const Vec3& p, Field field, const Vec3& previous) const {
    std::optional<Vec3> d = At(p, field);
    if (d && d->dot(previous) < 0) *d = -*d;
    return d;
  }

 private:
  const integrate::VelocitySource& source_;
  double t_;
  double min_curvature_;
};

// Steps of one trace at most: a curvature line may close on itself, and a width far above the
// grid spacing should cost a bounded time.
constexpr int kMaxTraceSteps = 100000;

// From `start` along `field`, first direction `initial`, RK2 midpoint steps of `step` (the last
// clipped) until arc length `length`, the field is undefined, or kMaxTraceSteps; `start` not
// included.
std::vector<Vec3> Trace(const Directions& directions, Field field, const Vec3& start,
                        const Vec3& initial, double length, double step) {
  std::vector<Vec3> out;
  Vec3 p = start, previous = initial;
  double left = length;
  for (int n = 0; n < kMaxTraceSteps && left > 1e-9 * length; ++n) {
    const double h = std::min(step, left);
    const std::optional<Vec3> d1 = directions.Along(p, field, previous);
    if (!d1) break;
    const std::optional<Vec3> d2 = directions.Along(p + 0.5 * h * *d1, field, *d1);
    if (!d2) break;
    p += h * *d2;
    previous = *d2;
    left -= h;
    out.push_back(p);
  }
  return out;
}

// The curvature curve through `seed`, width / 2 each way; fewer than 2 points when the field
// is undefined there.
std::vector<Vec3> CurvatureCurve(const Directions& directions, const Vec3& seed, double width,
                                 double step) {
  const std::optional<Vec3> d = directions.At(seed, Field::kCurvature);
  if (!d) return {seed};
  const std::vector<Vec3> forward = Trace(directions, Field::kCurvature, seed, *d, width / 2, step);
  const std::vector<Vec3> backward =
      Trace(directions, Field::kCurvature, seed, -*d, width / 2, step);
  std::vector<Vec3> curve(backward.rbegin(), backward.rend());
  curve.push_back(seed);
  curve.insert(curve.end(), forward.begin(), forward.end());
  return curve;
}

// The points at arc lengths spacing, 2 spacing, ... (up to `count`) along `line` from `start`.
std::vector<Vec3> PointsAtSpacing(const Vec3& start, const std::vector<Vec3>& line, double spacing,
                                  int count) {
  std::vector<Vec3> out;
  Vec3 previous = start;
  double walked = 0;
  for (const Vec3& p : line) {
    const double d = (p - previous).norm();
    while (int(out.size()) < count && walked + d >= (out.size() + 1) * spacing * (1 - 1e-9)) {
      const double w = d > 0 ? std::min(1.0, ((out.size() + 1) * spacing - walked) / d) : 0.0;
      out.push_back(previous + w * (p - previous));
    }
    walked += d, previous = p;
  }
  return out;
}

absl::Status CheckPoint(const integrate::VelocitySource& source, const SeedingPlane& plane,
                        double t) {
  Vec3 u;
  if (!SampleAt(source, plane.centre, t, &u))
    return absl::FailedPreconditionError(
        absl::StrCat("point: the velocity source has no velocity at the point of interest ",
                     Str(plane.centre), " (outside the domain or in a masked region)"));
  return absl::OkStatus();
}

}  // namespace

absl::Status BaselineParams::Validate() const {
  if (count < 1 || count > kMaxBaselineCurves)
    return status::InvalidField(
        "count", absl::StrCat("must be in [1, ", kMaxBaselineCurves, "], got ", count));
  if (!(std::isfinite(width) && width > 0))
    return status::InvalidField("width", absl::StrCat("must be finite and > 0, got ", width));
  if (!(std::isfinite(step) && step >= 0))
    return status::InvalidField("step", absl::StrCat("must be finite and >= 0, got ", step));
  if (!(std::isfinite(spacing) && spacing >= 0))
    return status::InvalidField("spacing", absl::StrCat("must be finite and >= 0, got ", spacing));
  if (!std::isfinite(seed_time))
    return status::InvalidField("seed_time", absl::StrCat("must be finite, got ", seed_time));
  return absl::OkStatus();
}

absl::StatusOr<Eigen::Matrix3d> VelocityGradient(const integrate::VelocitySource& source,
                                                 const Eigen::Vector3d& p, double t) {
  const field::UniformGrid& grid = source.Grid();
  const math::Index3 dims = grid.Dims();
  const double h = 0.5 * SmallestSpacing(grid);
  std::optional<Vec3> centre;  // sampled only when a one-sided difference needs it
  auto at_p = [&]() -> std::optional<Vec3> {
    if (!centre) {
      Vec3 u;
      if (SampleAt(source, p, t, &u)) centre = u;
    }
    return centre;
  };
  Eigen::Matrix3d j = Eigen::Matrix3d::Zero();
  for (int a = 0; a < 3; ++a) {
    if (dims[a] == 1) continue;  // a flat axis: nothing varies along it
    const Vec3 e = h * Vec3::Unit(a);
    Vec3 plus, minus;
    const bool has_plus = SampleAt(source, p + e, t, &plus);
    const bool has_minus = SampleAt(source, p - e, t, &minus);
    if (has_plus && has_minus) {
      j.col(a) = (plus - minus) / (2 * h);
    } else if (has_plus || has_minus) {
      const std::optional<Vec3> u = at_p();
      if (!u)
        return absl::FailedPreconditionError(
            absl::StrCat("no velocity at ", Str(p), " for a one-sided difference"));
      j.col(a) = has_plus ? Vec3((plus - *u) / h) : Vec3((*u - minus) / h);
    } else {
      return absl::FailedPreconditionError(absl::StrCat("no velocity on either side of ", Str(p),
                                                        " along axis ", a, " (h = ", h, ")"));
    }
  }
  return j;
}

absl::StatusOr<Eigen::Vector3d> CurvatureVector(const integrate::VelocitySource& source,
                                                const Eigen::Vector3d& p, double t) {
  Vec3 u;
  if (!SampleAt(source, p, t, &u))
    return absl::FailedPreconditionError(absl::StrCat("no velocity at ", Str(p)));
  const double speed2 = u.squaredNorm();
  if (!(speed2 > 0))
    return absl::FailedPreconditionError(
        absl::StrCat("the velocity at ", Str(p), " is zero: no streamline curvature"));
  absl::StatusOr<Eigen::Matrix3d> grad = VelocityGradient(source, p, t);
  if (!grad.ok()) return grad.status();
  const Vec3 a = *grad * u;
  return Vec3(u.cross(a).cross(u) / (speed2 * speed2));
}

absl::StatusOr<SeedCurves> Edmunds2011Curves(const integrate::VelocitySource& source,
                                             const SeedingPlane& plane,
                                             const BaselineParams& params) {
  if (absl::Status s = params.Validate(); !s.ok()) return s;
  if (absl::Status s = CheckPoint(source, plane, params.seed_time); !s.ok()) return s;
  Vec3 u0;
  SampleAt(source, plane.centre, params.seed_time, &u0);
  const double s0 = u0.dot(plane.normal);
  const std::vector<std::optional<double>> s = NodeValues(source, plane, params.seed_time);
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& v : s)
    if (v) lo = std::min(lo, *v), hi = std::max(hi, *v);
  if (lo > hi)
    return absl::FailedPreconditionError(
        "plane: the velocity source has no velocity at any node of the seeding plane");
  SeedCurves out;
  for (const auto& [level, slot] : Levels(s0, lo, hi, params.count)) {
    std::vector<std::pair<Polyline2, bool>> lines = IsoLines(plane, s, level).Extract();
    const std::pair<Polyline2, bool>* best = nullptr;
    Nearest nearest;
    for (const auto& line : lines) {
      if (line.first.empty()) continue;
      const Nearest n = NearestOn(line.first, line.second, Vec2::Zero());
      if (n.distance < nearest.distance) nearest = n, best = &line;
    }
    Polyline2 trimmed;
    if (best) trimmed = Trim(best->first, best->second, nearest, params.width / 2);
    if (trimmed.size() < 2) continue;
    std::vector<Vec3> curve;
    for (const Vec2& uv : trimmed) curve.push_back(plane.At(uv));
    out.curves.push_back(std::move(curve));
    out.centres.push_back(plane.At(nearest.point));
    out.slots.push_back(slot);
    out.iso_values.push_back(level);
  }
  out.dropped = params.count - int(out.curves.size());  // levels without a line, or not placed
  return out;
}

absl::StatusOr<SeedCurves> Edmunds2012Curves(const integrate::VelocitySource& source,
                                             const SeedingPlane& plane,
                                             const BaselineParams& params) {
  if (absl::Status s = params.Validate(); !s.ok()) return s;
  if (absl::Status s = CheckPoint(source, plane, params.seed_time); !s.ok()) return s;
  const double step = params.step > 0 ? params.step : 0.25 * SmallestSpacing(source.Grid());
  const double spacing = params.spacing > 0 ? params.spacing : 2 * plane.half_side / params.count;
  const Directions directions(source, params.seed_time);

  std::vector<std::pair<Vec3, int>> seeds{{plane.centre, 0}};
  if (params.count > 1) {
    const int more = params.count - 1;
    if (const std::optional<Vec3> b = directions.At(plane.centre, Field::kBinormal)) {
      // Each side as far as all the further seeds could need, should the other side end early.
      const double reach = more * spacing;
      const std::vector<Vec3> ahead = PointsAtSpacing(
          plane.centre, Trace(directions, Field::kBinormal, plane.centre, *b, reach, step), spacing,
          more);
      const std::vector<Vec3> behind = PointsAtSpacing(
          plane.centre, Trace(directions, Field::kBinormal, plane.centre, -*b, reach, step),
          spacing, more);
      for (int k = 1; k <= more && int(seeds.size()) < params.count; ++k) {
        if (k <= int(ahead.size())) seeds.push_back({ahead[size_t(k - 1)], 2 * k - 1});
        if (k <= int(behind.size()) && int(seeds.size()) < params.count)
          seeds.push_back({behind[size_t(k - 1)], 2 * k});
      }
    }
  }
  SeedCurves out;
  for (const auto& [seed, slot] : seeds) {
    std::vector<Vec3> curve = CurvatureCurve(directions, seed, params.width, step);
    if (curve.size() < 2) continue;
    out.curves.push_back(std::move(curve));
    out.centres.push_back(seed);
    out.slots.push_back(slot);
  }
  out.dropped = params.count - int(out.curves.size());
  return out;
}

}  // namespace clearflow::seeding
