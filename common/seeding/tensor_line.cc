#include "common/seeding/tensor_line.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"

namespace clearflow::seeding {
namespace {

enum class Probe { kOk, kOutside, kInvalid, kDegenerate };

struct Direction {
  Probe probe = Probe::kOk;
  Eigen::Vector2d e = Eigen::Vector2d::Zero();  // unit, signed to agree with the reference
  double metric = 0;                            // sqrt(e^T T e): dissimilarity per length
};

Direction Evaluate(const SimilarityField& field, const Eigen::Vector2d& x,
                   const Eigen::Vector2d& reference, const TensorLineParams& params) {
  if (!field.plane.Contains(x)) return {Probe::kOutside};
  const std::optional<Eigen::Matrix2d> t = TensorAt(field, x);
  if (!t) return {Probe::kInvalid};
  const TensorEigen eig = DecomposeTensor(*t);
  if (!(eig.lambda_max > 0) || eig.lambda_max - eig.lambda_min <
                                   params.degenerate_anisotropy * (eig.lambda_max + eig.lambda_min))
    return {Probe::kDegenerate};
  Eigen::Vector2d e = params.eigenvector == Eigenvector::kMin ? eig.e_min : eig.e_max;
  if (e.dot(reference) < 0) e = -e;
  return {Probe::kOk, e, std::sqrt(std::max(0.0, e.dot(*t * e)))};
}

TensorLineEnd EndOf(Probe probe) {
  switch (probe) {
    case Probe::kOutside:
      return TensorLineEnd::kEdge;
    case Probe::kInvalid:
      return TensorLineEnd::kInvalid;
    default:
      return TensorLineEnd::kDegenerate;
  }
}

// Where the ray x + s e (x inside the plane) leaves it: the point, exactly on the boundary, and s.
std::pair<Eigen::Vector2d, double> ClipToEdge(const SeedingPlane& plane, const Eigen::Vector2d& x,
                                              const Eigen::Vector2d& e) {
  double s = INFINITY;
  int axis = 0;
  for (int a = 0; a < 2; ++a) {
    if (e[a] == 0) continue;
    const double bound = e[a] > 0 ? plane.half_side : -plane.half_side;
    const double sa = std::max(0.0, (bound - x[a]) / e[a]);
    if (sa < s) {
      s = sa;
      axis = a;
    }
  }
  Eigen::Vector2d p = x + s * e;
  p[axis] = e[axis] > 0 ? plane.half_side : -plane.half_side;
  p[1 - axis] = std::clamp(p[1 - axis], -plane.half_side, plane.half_side);
  return {p, s};
}

struct HalfLine {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> metric;  // cumulative from the start
  double length = 0;
  TensorLineEnd end = TensorLineEnd::kLength;
};

HalfLine TraceHalf(const SimilarityField& field, const Eigen::Vector2d& start,
                   const Eigen::Vector2d& initial, const TensorLineParams& params, double h) {
  HalfLine out{{start}, {0.0}};
  Eigen::Vector2d x = start, reference = initial;
  double metric = 0;
  auto push = [&](const Eigen::Vector2d& p, double ds, double dm) {
    x = p;
    out.length += ds;
    metric += dm;
    out.points.push_back(p);
    out.metric.push_back(metric);
  };
  for (int step = 0;; ++step) {
    if (out.length >= params.half_length) {
      out.end = TensorLineEnd::kLength;
      return out;
    }
    if (step == params.max_steps) {
      out.end = TensorLineEnd::kSteps;
      return out;
    }
    const double hs = std::min(h, params.half_length - out.length);
    const Direction d1 = Evaluate(field, x, reference, params);
    if (d1.probe != Probe::kOk) {
      out.end = EndOf(d1.probe);
      return out;
    }
    // RK4 on dx/ds = e(x) with the metric as a fourth-order quadrature alongside; each stage's
    // sign follows the stage before it.
    Direction d2 = Evaluate(field, x + 0.5 * hs * d1.e, d1.e, params), d3, d4;
    if (d2.probe == Probe::kOk) d3 = Evaluate(field, x + 0.5 * hs * d2.e, d2.e, params);
    if (d2.probe == Probe::kOk && d3.probe == Probe::kOk)
      d4 = Evaluate(field, x + hs * d3.e, d3.e, params);
    const Probe failed = d2.probe != Probe::kOk   ? d2.probe
                         : d3.probe != Probe::kOk ? d3.probe
                                                  : d4.probe;
    if (failed == Probe::kOk) {
      const Eigen::Vector2d next = x + hs / 6 * (d1.e + 2 * d2.e + 2 * d3.e + d4.e);
      if (field.plane.Contains(next)) {
        const Eigen::Vector2d moved = next - x;
        reference = moved.norm() > 0 ? Eigen::Vector2d(moved.normalized()) : d1.e;
        push(next, hs, hs / 6 * (d1.metric + 2 * d2.metric + 2 * d3.metric + d4.metric));
        continue;
      }
    } else if (failed != Probe::kOutside) {
      {
        out.end = EndOf(failed);
        return out;
      }
    }
    // Near the edge: an Euler step, cut where it leaves the plane.
    const Eigen::Vector2d euler = x + hs * d1.e;
    if (!field.plane.Contains(euler)) {
      const auto [edge, s] = ClipToEdge(field.plane, x, d1.e);
      if (s > 0) push(edge, s, s * d1.metric);
      {
        out.end = TensorLineEnd::kEdge;
        return out;
      }
    }
    if (!TensorAt(field, euler)) {
      out.end = TensorLineEnd::kInvalid;
      return out;
    }
    reference = d1.e;
    push(euler, hs, hs * d1.metric);
  }
}

}  // namespace

std::string_view TensorLineEndName(TensorLineEnd end) {
  switch (end) {
    case TensorLineEnd::kEdge:
      return "edge";
    case TensorLineEnd::kInvalid:
      return "invalid";
    case TensorLineEnd::kDegenerate:
      return "degenerate";
    case TensorLineEnd::kLength:
      return "length";
    case TensorLineEnd::kSteps:
      return "steps";
  }
  return "unknown";
}

absl::Status TensorLineParams::Validate() const {
  if (!(std::isfinite(half_length) && half_length > 0))
    return status::InvalidField("half_length",
                                absl::StrCat("must be finite and > 0, got ", half_length));
  if (!(std::isfinite(step) && step >= 0))
    return status::InvalidField("step",
                                absl::StrCat("must be finite and >= 0 (0: default), got ", step));
  if (!(degenerate_anisotropy >= 0 && degenerate_anisotropy < 1))
    return status::InvalidField("degenerate_anisotropy",
                                absl::StrCat("must be in [0, 1), got ", degenerate_anisotropy));
  if (max_steps < 1)
    return status::InvalidField("max_steps", absl::StrCat("must be >= 1, got ", max_steps));
  return absl::OkStatus();
}

absl::StatusOr<TensorLine> TraceTensorLine(const SimilarityField& field,
                                           const Eigen::Vector2d& start,
                                           const TensorLineParams& params) {
  if (absl::Status s = params.Validate(); !s.ok()) return s;
  if (!start.allFinite() || !field.plane.Contains(start))
    return status::InvalidField(
        "start",
        absl::StrCat("must be finite and inside the plane [-", field.plane.half_side, ", ",
                     field.plane.half_side, "]^2, got (", start.x(), ", ", start.y(), ")"));
  const double h = params.step > 0 ? params.step : 0.25 * field.plane.Spacing();
  TensorLine line;
  // The reference of the first evaluation is the eigenvector itself: DecomposeTensor's sign.
  const std::optional<Eigen::Matrix2d> t0 = TensorAt(field, start);
  Eigen::Vector2d e0 = Eigen::Vector2d::UnitX();
  if (t0) {
    const TensorEigen eig = DecomposeTensor(*t0);
    e0 = params.eigenvector == Eigenvector::kMin ? eig.e_min : eig.e_max;
  }
  const Direction first = Evaluate(field, start, e0, params);
  if (first.probe != Probe::kOk) {
    line.points = {start};
    line.metric_length = {0.0};
    line.backward_end = line.forward_end = EndOf(first.probe);
    return line;
  }
  const HalfLine forward = TraceHalf(field, start, first.e, params, h);
  const HalfLine backward = TraceHalf(field, start, -first.e, params, h);
  const double back_metric = backward.metric.back();
  for (size_t i = backward.points.size(); i-- > 0;) {
    line.points.push_back(backward.points[i]);
    line.metric_length.push_back(back_metric - backward.metric[i]);
  }
  line.start_index = int64_t(backward.points.size()) - 1;
  for (size_t i = 1; i < forward.points.size(); ++i) {
    line.points.push_back(forward.points[i]);
    line.metric_length.push_back(back_metric + forward.metric[i]);
  }
  line.length = backward.length + forward.length;
  line.backward_end = backward.end;
  line.forward_end = forward.end;
  return line;
}

}  // namespace clearflow::seeding
