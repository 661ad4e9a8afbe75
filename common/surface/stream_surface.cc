#include "common/surface/stream_surface.h"

#include <Eigen/Geometry>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "common/integrate/curve_tracer.h"
#include "common/integrate/operation_progress.h"
#include "common/surface/mesh_quality.h"
#include "common/surface/surface_attributes.h"

namespace clearflow::surface {

using integrate::CurveTracer;
using integrate::CurveVertex;
using integrate::Termination;

absl::Status StreamSurfaceParams::Validate() const {
  if (absl::Status s = integrator.Validate(); !s.ok()) return s;
  if (direction == integrate::Direction::kBoth)
    return absl::InvalidArgumentError("stream surfaces are traced forward or backward, not both");
  if (!std::isfinite(seed_time)) return absl::InvalidArgumentError("seed_time must be finite");
  if (!(front_step_time > 0.0) || !std::isfinite(front_step_time))
    return absl::InvalidArgumentError(
        absl::StrCat("front_step_time must be finite and > 0, got ", front_step_time));
  if (!(max_time > 0.0) || !std::isfinite(max_time))
    return absl::InvalidArgumentError(
        absl::StrCat("max_time must be finite and > 0, got ", max_time));
  if (!(front_step_length > 0.0) || !std::isfinite(front_step_length) || !(max_length > 0.0) ||
      !std::isfinite(max_length))
    return absl::InvalidArgumentError(absl::StrCat(
        "front_step_length and max_length must be finite and > 0, got ", front_step_length,
        " and ", max_length));
  if (front_advance == FrontAdvance::kArcLength && max_length / front_step_length > kMaxFronts)
    return absl::InvalidArgumentError(absl::StrCat(
        "max_length / front_step_length = ", max_length / front_step_length,
        " fronts, limit is ", kMaxFronts));
  if (front_advance == FrontAdvance::kTime && max_time / front_step_time > double(kMaxFronts))
    return absl::InvalidArgumentError(absl::StrCat(
        "max_time / front_step_time = ", max_time / front_step_time, " fronts, limit is ",
        kMaxFronts));
  if (!(max_edge_length > 0.0) || !std::isfinite(max_edge_length))
    return absl::InvalidArgumentError(
        absl::StrCat("max_edge_length must be finite and > 0, got ", max_edge_length));
  if (!(coarsen_ratio > 0.0 && coarsen_ratio <= 0.5))
    return absl::InvalidArgumentError(
        absl::StrCat("coarsen_ratio must be in (0, 0.5], got ", coarsen_ratio));
  if (max_refinement_rounds < 0 || max_refinement_rounds > 30)
    return absl::InvalidArgumentError(absl::StrCat(
        "max_refinement_rounds must be in [0, 30], got ", max_refinement_rounds));
  if (max_vertices < 2 || max_vertices > kMaxSurfaceVertices)
    return absl::InvalidArgumentError(absl::StrCat("max_vertices must be in [2, ",
                                                   kMaxSurfaceVertices, "], got ", max_vertices));
  if (num_threads < 0) return absl::InvalidArgumentError("num_threads must be >= 0");
  return absl::OkStatus();
}

namespace {

// Fronts smaller than this advance on one thread: a parallel region costs more than they do.
constexpr int64_t kMinParallel = 512;
// Neighbours farther apart than sqrt(kTearFactor2) x max_edge_length after refinement tear.
constexpr double kTearFactor2 = 4.0;

struct Particle {
  double q = 0.0;
  Vec3 x = Vec3::Zero();  // state at the current front (the chord start for inserted ones)
  Vec3 u = Vec3::Zero();
  double t = 0.0;
  int64_t vid = -1;    // mesh vertex on the current front; -1 for particles inserted now
  bool segment_start = false;  // no surface between this particle and the previous one
  // After the advance to the next front:
  Vec3 x_new = Vec3::Zero();
  Vec3 u_new = Vec3::Zero();
  double t_new = 0.0;
  bool moved = false;  // reached at least one step further
  bool alive = false;  // reached the next front
  bool removed = false;
  int64_t vid_new = -1;
};

struct MeshBuilder {
  std::vector<Vec3> x, u;
  std::vector<double> q, t;
  std::vector<std::array<int64_t, 3>> tris;
  int64_t Add(const Vec3& pos, const Vec3& vel, double qq, double tt) {
    x.push_back(pos);
    u.push_back(vel);
    q.push_back(qq);
    t.push_back(tt);
    return int64_t(x.size()) - 1;
  }
  void Tri(int64_t a, int64_t b, int64_t c) {
    const double area2 = (x[size_t(b)] - x[size_t(a)]).cross(x[size_t(c)] - x[size_t(a)]).norm();
    if (area2 > 1e-20) tris.push_back({a, b, c});  // skip collapsed triangles
  }
};

// Shortest-diagonal stitching (Hultquist 1992) of the old chain L and the new chain R, whose
// first and last vertices correspond. Triangles run (old, old, new) and (old, new, new), so
// each is counter-clockwise in the (q, xi) parameter plane.
void Zip(const std::vector<int64_t>& L, const std::vector<int64_t>& R, MeshBuilder* m) {
  size_t i = 0, j = 0;
  const size_t n = L.size() - 1, k = R.size() - 1;
  while (i < n || j < k) {
    bool advance_old;
    if (i == n) {
      advance_old = false;
    } else if (j == k) {
      advance_old = true;
    } else {
      const double d_old = (m->x[size_t(L[i + 1])] - m->x[size_t(R[j])]).squaredNorm();
      const double d_new = (m->x[size_t(L[i])] - m->x[size_t(R[j + 1])]).squaredNorm();
      advance_old = d_old <= d_new;
    }
    if (advance_old) {
      m->Tri(L[i], L[i + 1], R[j]);
      ++i;
    } else {
      m->Tri(L[i], R[j + 1], R[j]);
      ++j;
    }
  }
}

// Where and when a particle inserted at q_mid = (q_i + q_i+1) / 2 starts on the previous
// front. The front is the flow map x(q) sampled at the particles' q (the x members), and
// their times t(q) (the t members) are as smooth in q; a Lagrange polynomial in q through up to
// four particles of the segment (i - 1 .. i + 2) estimates both at q_mid to O(dq^4), with the
// same weights. For x, the chord midpoint would cut the front's corners by |x''| dq^2 / 8 and
// the surface would keep that error for good (curvature-aware insertion, after Garth et al.
// 2004). For t: on a time front every particle has the same t, which the interpolation
// returns bit for bit (it sums weighted differences from the first one); on an arc-length
// front the neighbours' times differ, and the new particle's t is its own particle's time at
// this front to O(dq^4). Neighbours whose q spacing differs from this interval's by more
// than 4x are left out, so that uneven spacing cannot make the polynomial overshoot.
struct InsertionStencil {
  size_t lo = 0, hi = 0;  // the particles w[lo..hi] (2 to 4 of them)
  double weight[4] = {0, 0, 0, 0};
};
InsertionStencil InsertionWeights(const std::vector<Particle>& w, size_t i) {
  const double q_mid = 0.5 * (w[i].q + w[i + 1].q);
  const double dq = w[i + 1].q - w[i].q;
  const auto similar = [dq](double gap) { return gap >= 0.25 * dq && gap <= 4.0 * dq; };
  InsertionStencil st;
  st.lo = i;
  st.hi = i + 1;
  if (i > 0 && !w[i].segment_start && similar(w[i].q - w[i - 1].q)) st.lo = i - 1;
  if (i + 2 < w.size() && !w[i + 2].segment_start && similar(w[i + 2].q - w[i + 1].q))
    st.hi = i + 2;
  for (size_t k = st.lo; k <= st.hi; ++k) {
    double weight = 1.0;
    for (size_t j = st.lo; j <= st.hi; ++j)
      if (j != k) weight *= (q_mid - w[j].q) / (w[k].q - w[j].q);
    st.weight[k - st.lo] = weight;
  }
  return st;
}
Vec3 InsertionPoint(const std::vector<Particle>& w, const InsertionStencil& st) {
  Vec3 x = Vec3::Zero();
  for (size_t k = st.lo; k <= st.hi; ++k) x += st.weight[k - st.lo] * w[k].x;
  return x;
}
double InsertionTime(const std::vector<Particle>& w, const InsertionStencil& st) {
  const double t0 = w[st.lo].t;
  double dt = 0.0;
  for (size_t k = st.lo + 1; k <= st.hi; ++k) dt += st.weight[k - st.lo] * (w[k].t - t0);
  return t0 + dt;
}

template <class Field>
class FrontAdvancer {
 public:
  FrontAdvancer(const Field& field, const StreamSurfaceParams& p, double sign, double t0,
                double data_left)
      : field_(field), p_(p), sign_(sign), t0_(t0), data_left_(data_left) {
    local_ = p.integrator;
    local_.max_time = HUGE_VAL;
    local_.max_length = HUGE_VAL;
  }

  // Advances particle `pt` by dxi of time or arc length (less where the data ends), filling
  // its *_new members.
  void Advance(double /*xi*/, double dxi, Particle* pt) const {
    const bool by_length = p_.front_advance == FrontAdvance::kArcLength;
    const double elapsed = std::abs(pt->t - t0_);
    double limit = by_length ? HUGE_VAL : dxi;
    Termination reason = Termination::kNone;  // kNone = reached the next front
    if (data_left_ - elapsed < limit) {
      limit = std::max(0.0, data_left_ - elapsed);
      reason = Termination::kEndOfData;
    }
    integrate::IntegratorParams ip = local_;
    if (by_length) ip.max_length = dxi;
    CurveTracer<Field> tracer(field_, ip);
    CurveVertex last{pt->x, pt->u, pt->t, 0.0};
    int n = 0;
    const Termination why = tracer.Trace(
        pt->x, pt->t, sign_,
        [&](const CurveVertex& v) {
          last = v;
          ++n;
        },
        limit, reason);
    const Termination reached = by_length ? Termination::kMaxLength : Termination::kNone;
    pt->alive = why == reached && n >= 2;
    // A particle that dies (leaves the domain, meets an invalid region) within a sliver's
    // reach of its front vertex ends there: a vertex that close would make an edge of
    // ~1e-3 x max_edge_length and a needle triangle with its neighbours (the 0.5-degree
    // minimum angle of the ABC bench surface came from those). The surface then stops less
    // than coarsen_ratio x max_edge_length short of the boundary instead of on it.
    const double min_move = p_.coarsen_ratio * p_.max_edge_length;
    pt->moved =
        n >= 2 && (pt->alive || (last.position - pt->x).squaredNorm() >= min_move * min_move);
    pt->x_new = last.position;
    pt->u_new = last.velocity;
    // On a time front every particle gets the front's time exactly.
    pt->t_new = pt->alive && !by_length ? pt->t + sign_ * dxi : last.time;
  }

 private:
  const Field& field_;
  const StreamSurfaceParams& p_;
  integrate::IntegratorParams local_;
  double sign_;
  double t0_;
  double data_left_;
};

// The surface, or an empty one once progress says the operation was cancelled (polled per
// front; progress is xi / xi_end).
template <class Field>
IntegralSurface Build(const Field& field, const SeedingCurve& curve, const StreamSurfaceParams& p,
                      double t0, double data_left, integrate::OperationProgress* progress) {
  const double sign = p.direction == integrate::Direction::kBackward ? -1.0 : 1.0;
  const int threads = p.num_threads > 0 ? p.num_threads : omp_get_max_threads();
  const double max_edge2 = p.max_edge_length * p.max_edge_length;
  const double min_edge2 = max_edge2 * p.coarsen_ratio * p.coarsen_ratio;
  MeshBuilder mesh;
  IntegralSurface out;

  // Initial front: the curve's samples, refined until neighbours are <= max_edge_length apart.
  std::vector<double> qs;
  const int ns = curve.Samples();
  for (int i = 0; i < ns; ++i) {
    const double q = double(i) / double(ns - 1);
    if (i > 0) {
      const double q0 = qs.back();
      const double chord = (curve.At(q) - curve.At(q0)).norm();
      const int extra = int(std::min(1e6, std::ceil(chord / p.max_edge_length))) - 1;
      for (int e = 1; e <= extra; ++e) qs.push_back(q0 + (q - q0) * e / (extra + 1));
    }
    qs.push_back(q);
  }
  std::vector<Particle> front;
  bool gap = false;
  for (double q : qs) {
    Particle pt;
    pt.q = q;
    pt.x = curve.At(q);
    pt.t = t0;
    if (field(pt.x, t0, &pt.u) != integrate::SampleOutcome::kInside) {
      gap = true;
      continue;
    }
    pt.segment_start = gap || front.empty();
    gap = false;
    pt.vid = mesh.Add(pt.x, pt.u, q, t0);
    front.push_back(pt);
  }

  FrontAdvancer<Field> adv(field, p, sign, t0, data_left);
  const bool by_length = p.front_advance == FrontAdvance::kArcLength;
  const double xi_end = by_length ? p.max_length : p.max_time;
  const double xi_step = by_length ? p.front_step_length : p.front_step_time;
  double xi = 0.0;
  out.end = SurfaceEnd::kMaxTime;
  while (xi < xi_end * (1 - 1e-12)) {
    progress->Report(xi / xi_end);
    if (progress->Cancelled()) return IntegralSurface();
    if (front.empty()) {
      out.end = SurfaceEnd::kAllTerminated;
      break;
    }
    if (int64_t(mesh.x.size()) >= p.max_vertices) {
      out.end = SurfaceEnd::kVertexBudget;
      break;
    }
    const double dxi = std::min(xi_step, xi_end - xi);
    std::vector<Particle> w = std::move(front);
    {
      const int64_t n = int64_t(w.size());
#pragma omp parallel for schedule(dynamic, 8) num_threads(threads) if (n >= kMinParallel)
      for (int64_t i = 0; i < n; ++i) adv.Advance(xi, dxi, &w[size_t(i)]);
    }
    // Refinement rounds: insert particles at the q midpoints where neighbours diverged.
    for (int round = 0; round < p.max_refinement_rounds; ++round) {
      std::vector<Particle> next;
      std::vector<size_t> fresh;
      next.reserve(w.size() * 2);
      for (size_t i = 0; i < w.size(); ++i) {
        next.push_back(w[i]);
        if (i + 1 == w.size() || w[i + 1].segment_start) continue;
        const Particle& a = w[i];
        const Particle& b = w[i + 1];
        if (!a.moved || !b.moved) continue;
        if ((a.x_new - b.x_new).squaredNorm() <= max_edge2 || b.q - a.q < 1e-12) continue;
        Particle m;
        m.q = 0.5 * (a.q + b.q);
        const InsertionStencil stencil = InsertionWeights(w, i);
        m.x = InsertionPoint(w, stencil);
        m.t = InsertionTime(w, stencil);
        if (field(m.x, m.t, &m.u) != integrate::SampleOutcome::kInside) continue;
        fresh.push_back(next.size());
        next.push_back(m);
      }
      if (fresh.empty()) break;
      const int64_t nf = int64_t(fresh.size());
#pragma omp parallel for schedule(dynamic, 8) num_threads(threads) if (nf >= kMinParallel)
      for (int64_t i = 0; i < nf; ++i) adv.Advance(xi, dxi, &next[fresh[size_t(i)]]);
      w = std::move(next);
    }
    // Neighbours still far apart after the insertion rounds (the q interval is exhausted, or
    // the flow stretches faster than the rounds refine, as in chaotic regions) cannot be
    // stitched faithfully: the front tears there instead of producing long slivers.
    for (size_t i = 0; i + 1 < w.size(); ++i)
      if (w[i].moved && w[i + 1].moved &&
          (w[i].x_new - w[i + 1].x_new).squaredNorm() > kTearFactor2 * max_edge2)
        w[i + 1].segment_start = true;
    // Removal where neighbours converged (never two in a row, never fresh ones).
    for (size_t i = 1; i + 1 < w.size(); ++i) {
      Particle& m = w[i];
      const Particle& a = w[i - 1];
      const Particle& b = w[i + 1];
      if (m.segment_start || b.segment_start || m.vid < 0 || a.removed) continue;
      if (!(a.alive && m.alive && b.alive)) continue;
      if ((a.x_new - b.x_new).squaredNorm() < min_edge2) m.removed = true;
    }
    for (Particle& pt : w)
      if (pt.moved && !pt.removed) pt.vid_new = mesh.Add(pt.x_new, pt.u_new, pt.q, pt.t_new);
    // Stitch between consecutive anchors (particles on both fronts) of each segment.
    std::vector<int64_t> L, R;
    size_t anchor = SIZE_MAX;
    for (size_t i = 0; i < w.size(); ++i) {
      if (w[i].segment_start) anchor = SIZE_MAX;
      if (w[i].vid < 0 || w[i].vid_new < 0) continue;
      if (anchor != SIZE_MAX) {
        L.assign(1, w[anchor].vid);
        R.assign(1, w[anchor].vid_new);
        for (size_t j = anchor + 1; j < i; ++j) {
          if (w[j].vid >= 0) L.push_back(w[j].vid);
          if (w[j].vid_new >= 0) R.push_back(w[j].vid_new);
        }
        L.push_back(w[i].vid);
        R.push_back(w[i].vid_new);
        Zip(L, R, &mesh);
      }
      anchor = i;
    }
    // The next front: living particles; a dead (or stuck) one breaks the segment.
    front.clear();
    bool broken = true;
    for (Particle& pt : w) {
      if (pt.segment_start) broken = true;
      if (pt.removed) continue;
      if (!pt.alive) {
        broken = true;
        continue;
      }
      Particle n;
      n.q = pt.q;
      n.x = pt.x_new;
      n.u = pt.u_new;
      n.t = pt.t_new;
      n.vid = pt.vid_new;
      n.segment_start = broken;
      broken = false;
      front.push_back(n);
    }
    xi += dxi;
    ++out.fronts;
  }
  if (front.empty() && out.end == SurfaceEnd::kMaxTime && xi < xi_end * (1 - 1e-12))
    out.end = SurfaceEnd::kAllTerminated;

  mesh::PolyData& pd = out.mesh;
  const size_t nv = mesh.x.size();
  pd.points.resize(nv);
  for (size_t i = 0; i < nv; ++i) pd.points[i] = mesh.x[i].cast<float>();
  pd.triangles = std::move(mesh.tris);
  pd.PointArray("q", 1);
  pd.PointArray("time", 1);
  pd.PointArray("velocity", 3);
  pd.PointArray("speed", 1);
  for (size_t i = 0; i < nv; ++i) {
    pd.point_data[0].values[i] = float(mesh.q[i]);
    pd.point_data[1].values[i] = float(mesh.t[i]);
    for (int c = 0; c < 3; ++c) pd.point_data[2].values[3 * i + c] = float(mesh.u[i][c]);
    pd.point_data[3].values[i] = float(mesh.u[i].norm());
  }
  ComputeNormals(&pd);
  return out;
}

absl::StatusOr<IntegralSurface> Run(const integrate::VelocitySource& source,
                                    const SeedingCurve& curve, const StreamSurfaceParams& params,
                                    std::span<const integrate::AttributeSpec> attributes,
                                    bool path_surface, const OperationControl* control) {
  if (absl::Status s = params.Validate(); !s.ok()) return s;
  if (absl::Status s = CheckAttributes(source, attributes); !s.ok()) return s;
  integrate::OperationProgress progress(control, path_surface ? "path surface" : "stream surface");
  if (progress.Cancelled()) return CancelledDuring(progress.stage());
  const double sign = params.direction == integrate::Direction::kBackward ? -1.0 : 1.0;
  IntegralSurface out;
  auto go = [&](const auto& src) {
    using Source = std::decay_t<decltype(src)>;
    if (path_surface) {
      const double data_left =
          sign > 0 ? src.EndTime() - params.seed_time : params.seed_time - src.StartTime();
      const integrate::SourceField<Source> field{src};
      out = Build(field, curve, params, params.seed_time, data_left, &progress);
    } else {
      const integrate::FrozenField<Source> field{src, params.seed_time};
      out = Build(field, curve, params, 0.0, HUGE_VAL, &progress);
    }
  };
  if (path_surface && !(params.seed_time >= source.StartTime() &&
                        params.seed_time <= source.EndTime()))
    return absl::InvalidArgumentError(absl::StrCat("seed_time ", params.seed_time,
                                                   " is outside the data's time range [",
                                                   source.StartTime(), ", ", source.EndTime(),
                                                   "]"));
  if (const auto* s = dynamic_cast<const integrate::SteadyVelocitySource*>(&source)) {
    go(*s);
  } else if (const auto* u = dynamic_cast<const integrate::UnsteadyVelocitySource*>(&source)) {
    go(*u);
  } else {
    go(source);
  }
  if (progress.WasCancelled()) return CancelledDuring(progress.stage());
  SampleSurfaceAttributes(source, attributes, &out.mesh);
  progress.Report(1.0);
  return out;
}

}  // namespace

absl::StatusOr<IntegralSurface> StreamSurface(
    const integrate::VelocitySource& source, const SeedingCurve& curve,
    const StreamSurfaceParams& params, std::span<const integrate::AttributeSpec> attributes,
    const OperationControl* control) {
  return Run(source, curve, params, attributes, false, control);
}

absl::StatusOr<IntegralSurface> PathSurface(
    const integrate::VelocitySource& source, const SeedingCurve& curve,
    const StreamSurfaceParams& params, std::span<const integrate::AttributeSpec> attributes,
    const OperationControl* control) {
  return Run(source, curve, params, attributes, true, control);
}

}  // namespace clearflow::surface
