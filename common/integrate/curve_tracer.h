// The integration loop behind every integral curve: RK4 or Dormand-Prince RK45 steps with
// the stopping rules of IntegratorParams, templated on the field so that the per-sample call
// inlines (no virtual dispatch in the hot path), and on a sink that receives the vertices.
//
// RK4:  k1 = g(x), k2 = g(x + h/2 k1), k3 = g(x + h/2 k2), k4 = g(x + h k3),
//       x' = x + h/6 (k1 + 2 k2 + 2 k3 + k4)  (classic Runge-Kutta, Butcher 2008).
// RK45: Dormand & Prince (1980) 5(4) pair with FSAL; error = h |sum (b_i - b*_i) k_i|.
// g(x) = s u(x) for StepUnit::kTime and s u(x)/|u(x)| for kLength (s = +-1 the direction).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "common/integrate/integrator_params.h"
#include "common/integrate/velocity_source.h"

namespace clearflow::integrate {

struct CurveVertex {
  Vec3 position;
  Vec3 velocity;      // u at the vertex
  double time;        // integration time (seed time + signed elapsed time)
  double arc_length;  // signed: negative along a backward curve
};

inline Termination TerminationFromOutcome(SampleOutcome o) {
  return o == SampleOutcome::kInvalidRegion ? Termination::kInvalidRegion
                                            : Termination::kOutOfDomain;
}

// Field: SampleOutcome operator()(const Vec3& p, double t, Vec3* u) const.
template <class Field>
class CurveTracer {
 public:
  CurveTracer(const Field& field, const IntegratorParams& params) : field_(field), p_(params) {
    if constexpr (requires(Vec3* lo, Vec3* hi) { field.Bounds(lo, hi); })
      has_box_ = field.Bounds(&box_lo_, &box_hi_);
  }

  struct StepOut {
    Vec3 x;
    Vec3 u;  // velocity at x
  };
  // Between two steps of one curve: the current vertex, the step proposal and the limits.
  // Trace() is Start, then Plan / Step / Finish until one of them names a termination; the
  // lock-step driver of integral_curves.cc runs the same pieces for several curves at once.
  struct State {
    CurveVertex cur;
    double t0 = 0.0;
    double sign = 1.0;
    double speed = 0.0;  // |u| at cur
    double h = 0.0;      // the step proposal, in step units
    double time_limit = HUGE_VAL;
    double elapsed_eps = 0.0;
    Termination time_reason = Termination::kMaxTime;
    int64_t steps = 0;
    // The planned step (Plan): size, conversion to time and length, the limit it ends at.
    double step = 0.0;
    double planned = 0.0;
    double time_per_unit = 1.0;
    double len_per_unit = 1.0;
    bool clipped = false;
    Termination clip = Termination::kNone;
    // Lock-step boundary bisection (FinishLane / BisectPlan / BisectUpdate / BisectEnd): the
    // probe count so far, -1 when the curve is not bisecting.
    int bisect_it = -1;
    double lo = 0.0, hi = 0.0;
    bool have_best = false;
    int newton = 0;  // failed probes since the last inside one (see ProbeStep)
    Termination bisect_why = Termination::kNone;
    StepOut best;
  };

  // Integrates from (x0, t0) with direction sign (+1 forward, -1 backward) until a stopping
  // rule fires; calls sink(const CurveVertex&) for every vertex, the seed first. A seed that
  // cannot be sampled yields no vertex. `time_limit` caps |elapsed time| (with the reason
  // `time_reason`, e.g. kEndOfData when the data ends first).
  template <class Sink>
  Termination Trace(const Vec3& x0, double t0, double sign, Sink&& sink,
                    double time_limit = HUGE_VAL,
                    Termination time_reason = Termination::kMaxTime) const {
    State s;
    Termination why = Termination::kNone;
    if (!Start(x0, t0, sign, time_limit, time_reason, &s, sink, &why)) return why;
    for (;;) {
      if (!Plan(&s, &why)) return why;
      StepOut out;
      const SampleOutcome o = Step(&s, &out);
      if (!Finish(&s, o, out, sink, &why)) return why;
    }
  }

  // Start, Plan and Finish return true while the curve goes on, else false with the reason
  // in *why (which may be kNone: a caller's time_reason).
  // Samples the seed and emits it.
  template <class Sink>
  bool Start(const Vec3& x0, double t0, double sign, double time_limit, Termination time_reason,
             State* s, Sink& sink, Termination* why) const {
    if (p_.max_time <= time_limit) {
      time_limit = p_.max_time;
      time_reason = Termination::kMaxTime;
    }
    Vec3 u;
    const SampleOutcome o0 = field_(x0, t0, &u);
    if (o0 != SampleOutcome::kInside) return Stop(TerminationFromOutcome(o0), why);
    s->cur = CurveVertex{x0, u, t0, 0.0};
    s->t0 = t0;
    s->sign = sign;
    s->time_limit = time_limit;
    s->time_reason = time_reason;
    s->steps = 0;
    s->bisect_it = -1;
    sink(static_cast<const CurveVertex&>(s->cur));
    s->speed = u.norm();
    if (!(s->speed > p_.terminal_speed) || s->speed == 0.0)
      return Stop(Termination::kStagnation, why);
    if (!(time_limit > 0.0)) return Stop(time_reason, why);
    s->h = p_.step_size;  // in step units, > 0
    s->elapsed_eps = 1e-12 * std::max(1.0, time_limit);
    return true;
  }

  // Plans the next step: its size, clipped to the time and length limits; kMaxSteps when
  // the curve has taken all its steps.
  bool Plan(State* s, Termination* why) const {
    if (s->steps >= p_.max_steps) return Stop(Termination::kMaxSteps, why);
    ++s->steps;
    const bool length_mode = p_.step_unit == StepUnit::kLength;
    // Time per step unit: 1 in time mode, 1/|u(x_n)| in length mode (VTK's rule).
    s->time_per_unit = length_mode ? 1.0 / s->speed : 1.0;
    s->len_per_unit = length_mode ? 1.0 : s->speed;
    double step = s->h;
    s->clipped = false;  // this step ends at a limit, with reason `clip`
    s->clip = Termination::kNone;
    const double remaining_time = s->time_limit - std::abs(s->cur.time - s->t0);
    if (step * s->time_per_unit >= remaining_time - s->elapsed_eps) {
      step = remaining_time / s->time_per_unit;
      s->clip = s->time_reason;
      s->clipped = true;
    }
    const double remaining_len = p_.max_length - std::abs(s->cur.arc_length);
    if (step * s->len_per_unit >= remaining_len) {
      step = remaining_len / s->len_per_unit;
      s->clip = Termination::kMaxLength;
      s->clipped = true;
    }
    s->step = step;
    s->planned = step;
    return true;
  }

  // Takes the planned step (RK45 may shrink s->step and updates the proposal s->h).
  SampleOutcome Step(State* s, StepOut* out) const {
    if (p_.method == Method::kRK4) return Rk4(s->cur, s->sign, s->step, s->time_per_unit, out);
    return Rk45Adaptive(s->cur, s->sign, &s->step, s->time_per_unit, s->clipped, out, &s->h);
  }

  // The planned RK4 steps of K curves at once, stage by stage: each stage of one curve waits
  // on its previous stage's sample, so interleaving independent curves keeps the core busy.
  // Same arithmetic per curve as Step(), so the results are bit-identical.
  template <int K>
  void Rk4Lanes(State* const* s, StepOut* out, SampleOutcome* o) const {
    const CurveVertex* c[K];
    double sign[K], h[K], tpu[K];
    for (int l = 0; l < K; ++l) {
      c[l] = &s[l]->cur;
      sign[l] = s[l]->sign;
      h[l] = s[l]->step;
      tpu[l] = s[l]->time_per_unit;
    }
    Rk4N<K>(c, sign, h, tpu, out, o);
  }

  // Ends a step: on a failed step, bisects down to the boundary (end_on_boundary) and ends
  // the curve there; otherwise emits the new vertex and checks stagnation and the limits.
  template <class Sink>
  bool Finish(State* s, SampleOutcome o, const StepOut& out, Sink& sink, Termination* why) const {
    CurveVertex& cur = s->cur;
    const double sign = s->sign;
    const double time_per_unit = s->time_per_unit;
    if (o != SampleOutcome::kInside) {
      *why = TerminationFromOutcome(o);
      if (!p_.end_on_boundary) return false;
      // Search on the step size: lo always succeeds, hi fails. The curve ends within
      // boundary_tolerance (in length) of where the flow leaves the valid domain.
      StartBisection(s, o);
      while (BisectPlan(s)) {
        StepOut trial;
        const SampleOutcome om = p_.method == Method::kRK4
                                     ? Rk4(cur, sign, s->step, time_per_unit, &trial)
                                     : Dp45(cur, sign, s->step, time_per_unit, &trial, nullptr);
        BisectUpdate(s, om, trial);
      }
      BisectEnd(s, sink, why);
      return false;
    }
    if (s->step < s->planned) s->clipped = false;  // RK45 shrank the clipped step
    Emit(cur, sign, out, s->step * time_per_unit, sink);
    s->speed = cur.velocity.norm();
    if (!(s->speed > p_.terminal_speed) || s->speed == 0.0)
      return Stop(Termination::kStagnation, why);
    if (s->clipped) return Stop(s->clip, why);
    return true;
  }

  // Finish for the lock-step driver with RK4: a failed step that must end on the boundary
  // does not bisect here but puts the curve in bisection mode (returns true; s->bisect_it
  // >= 0): the driver then runs one probe per round, batched with the other lanes' steps,
  // via BisectPlan / the lanes' RK4 / BisectUpdate, and BisectEnd emits the last vertex. The
  // probes are exactly those of Finish, so the curve is bit-identical.
  template <class Sink>
  bool FinishLane(State* s, SampleOutcome o, const StepOut& out, Sink& sink,
                  Termination* why) const {
    if (o != SampleOutcome::kInside && p_.end_on_boundary && p_.method == Method::kRK4) {
      StartBisection(s, o);
      return true;
    }
    return Finish(s, o, out, sink, why);
  }
  // The next probe's step in s->step (true), or false when the bracket is small enough.
  bool BisectPlan(State* s) const {
    if (s->bisect_it >= kMaxProbes ||
        !((s->hi - s->lo) * s->len_per_unit > p_.boundary_tolerance))
      return false;
    ++s->bisect_it;
    s->step = ProbeStep(*s);
    return true;
  }
  void BisectUpdate(State* s, SampleOutcome o, const StepOut& out) const {
    if (o == SampleOutcome::kInside) {
      s->lo = s->step;
      s->best = out;
      s->have_best = true;
      s->newton = 0;
    } else {
      s->hi = s->step;
      s->newton = std::min(s->newton + 1, 2);
    }
  }
  // Emits the last inside probe and ends the curve (why = the failed step's reason).
  template <class Sink>
  void BisectEnd(State* s, Sink& sink, Termination* why) const {
    if (s->have_best) Emit(s->cur, s->sign, s->best, s->lo * s->time_per_unit, sink);
    s->bisect_it = -1;
    *why = s->bisect_why;
  }

 private:
  // Probes of one boundary search: bisection alone needs log2(step / tolerance) (~16 for the
  // bench's 0.05 / 1e-6); the predicted probes of ProbeStep usually need 3-4.
  static constexpr int kMaxProbes = 96;

  void StartBisection(State* s, SampleOutcome o) const {
    s->bisect_why = TerminationFromOutcome(o);
    s->bisect_it = 0;
    s->lo = 0.0;
    s->hi = s->step;
    s->have_best = false;
    s->newton = 0;
  }

  // The next step size to try in (lo, hi). Leaving the grid's box, the curve continued
  // straight from the last inside point x(lo) along its direction g(x(lo)) crosses a face
  // after `reach` step units; the exit is there to O(curvature x reach^2), so from each new
  // inside point the search tries just beyond that crossing (a quarter tolerance), then just
  // short of it, then bisects: near the exit each inside probe squares the error (Newton's
  // method on the face's distance), and the bracket closes in 3-4 probes. Entering an
  // invalid region (no geometry to aim at), or a field without a box: plain bisection.
  double ProbeStep(const State& s) const {
    const double mid = 0.5 * (s.lo + s.hi);
    if (!has_box_ || s.bisect_why != Termination::kOutOfDomain || s.newton > 1) return mid;
    const Vec3& x = s.have_best ? s.best.x : s.cur.position;
    const Vec3 d = Direction(s.have_best ? s.best.u : s.cur.velocity, s.sign);
    double reach = HUGE_VAL;
    for (int a = 0; a < 3; ++a) {
      if (d[a] > 0.0) reach = std::min(reach, (box_hi_[a] - x[a]) / d[a]);
      if (d[a] < 0.0) reach = std::min(reach, (box_lo_[a] - x[a]) / d[a]);
    }
    const double quarter_tol = 0.25 * p_.boundary_tolerance / s.len_per_unit;  // step units
    const double h = s.lo + std::max(0.0, reach) + (s.newton == 0 ? quarter_tol : -quarter_tol);
    return h > s.lo && h < s.hi ? h : mid;
  }

  static bool Stop(Termination reason, Termination* why) {
    *why = reason;
    return false;
  }

  template <class Sink>
  void Emit(CurveVertex& cur, double sign, const StepOut& s, double dt, Sink& sink) const {
    const double seg = (s.x - cur.position).norm();
    cur.arc_length += sign * seg;
    cur.time += sign * dt;
    cur.position = s.x;
    cur.velocity = s.u;
    sink(static_cast<const CurveVertex&>(cur));
  }

  [[gnu::always_inline]] Vec3 Direction(const Vec3& u, double sign) const {
    if (p_.step_unit == StepUnit::kTime) return sign * u;
    const double n = u.norm();
    return n > 0.0 ? Vec3((sign / n) * u) : Vec3::Zero();
  }

  SampleOutcome Rk4(const CurveVertex& c, double sign, double h, double time_per_unit,
                    StepOut* out) const {
    const CurveVertex* cp[1] = {&c};
    SampleOutcome o[1];
    Rk4N<1>(cp, &sign, &h, &time_per_unit, out, o);
    return o[0];
  }

  // K independent RK4 steps; o[l] gets the first failed sample's outcome (out[l] is then
  // unspecified) or kInside.
  template <int K>
  [[gnu::always_inline]] inline void Rk4N(const CurveVertex* const* c, const double* sign,
                                          const double* h, const double* time_per_unit,
                                          StepOut* out, SampleOutcome* o) const {
    if constexpr (K > 1 && requires(const Vec3* p, const bool* a, Vec3* u, SampleOutcome* so) {
                    field_.template SampleLanes<K>(p, a, u, so);
                  }) {
      Rk4Batched<K>(c, sign, h, time_per_unit, out, o);
      return;
    }
    Vec3 k1[K], k2[K], k3[K], u[K];
    double dt[K];
    for (int l = 0; l < K; ++l) {
      dt[l] = sign[l] * h[l] * time_per_unit[l];
      k1[l] = Direction(c[l]->velocity, sign[l]);
      o[l] = field_(c[l]->position + (0.5 * h[l]) * k1[l], c[l]->time + 0.5 * dt[l], &u[l]);
    }
    for (int l = 0; l < K; ++l) {
      if (o[l] != SampleOutcome::kInside) continue;
      k2[l] = Direction(u[l], sign[l]);
      o[l] = field_(c[l]->position + (0.5 * h[l]) * k2[l], c[l]->time + 0.5 * dt[l], &u[l]);
    }
    for (int l = 0; l < K; ++l) {
      if (o[l] != SampleOutcome::kInside) continue;
      k3[l] = Direction(u[l], sign[l]);
      o[l] = field_(c[l]->position + h[l] * k3[l], c[l]->time + dt[l], &u[l]);
    }
    for (int l = 0; l < K; ++l) {
      if (o[l] != SampleOutcome::kInside) continue;
      const Vec3 k4 = Direction(u[l], sign[l]);
      out[l].x = c[l]->position + (h[l] / 6.0) * (k1[l] + 2.0 * (k2[l] + k3[l]) + k4);
      o[l] = field_(out[l].x, c[l]->time + dt[l], &out[l].u);
    }
  }

  // Rk4N for a field that samples K lanes at once (time-independent: FrozenField): the
  // same expressions, each stage's K sample points handed over together.
  template <int K>
  [[gnu::always_inline]] inline void Rk4Batched(const CurveVertex* const* c, const double* sign,
                                                const double* h, const double* time_per_unit,
                                                StepOut* out, SampleOutcome* o) const {
    (void)time_per_unit;
    Vec3 k1[K], k2[K], k3[K], u[K], x[K];
    bool active[K];
    for (int l = 0; l < K; ++l) {
      k1[l] = Direction(c[l]->velocity, sign[l]);
      x[l] = c[l]->position + (0.5 * h[l]) * k1[l];
      active[l] = true;
    }
    field_.template SampleLanes<K>(x, active, u, o);
    for (int l = 0; l < K; ++l) {
      active[l] = o[l] == SampleOutcome::kInside;
      if (!active[l]) continue;
      k2[l] = Direction(u[l], sign[l]);
      x[l] = c[l]->position + (0.5 * h[l]) * k2[l];
    }
    field_.template SampleLanes<K>(x, active, u, o);
    for (int l = 0; l < K; ++l) {
      active[l] = o[l] == SampleOutcome::kInside;
      if (!active[l]) continue;
      k3[l] = Direction(u[l], sign[l]);
      x[l] = c[l]->position + h[l] * k3[l];
    }
    field_.template SampleLanes<K>(x, active, u, o);
    for (int l = 0; l < K; ++l) {
      active[l] = o[l] == SampleOutcome::kInside;
      if (!active[l]) continue;
      const Vec3 k4 = Direction(u[l], sign[l]);
      out[l].x = c[l]->position + (h[l] / 6.0) * (k1[l] + 2.0 * (k2[l] + k3[l]) + k4);
      x[l] = out[l].x;
    }
    Vec3 un[K];
    field_.template SampleLanes<K>(x, active, un, o);
    for (int l = 0; l < K; ++l)
      if (active[l] && o[l] == SampleOutcome::kInside) out[l].u = un[l];
  }

  // One Dormand-Prince step of size h; *err (if given) gets the scaled error norm.
  SampleOutcome Dp45(const CurveVertex& c, double sign, double h, double time_per_unit,
                     StepOut* out, double* err) const {
    static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
    static constexpr double a21 = 1.0 / 5;
    static constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
    static constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
    static constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                            a54 = -212.0 / 729;
    static constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                            a64 = 49.0 / 176, a65 = -5103.0 / 18656;
    static constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192,
                            b5 = -2187.0 / 6784, b6 = 11.0 / 84;
    // e_i = b_i - b*_i (b* the embedded 4th-order weights).
    static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                            e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
    const double dt = sign * h * time_per_unit;
    const Vec3& x = c.position;
    const double t = c.time;
    Vec3 u;
    const Vec3 k1 = Direction(c.velocity, sign);
    SampleOutcome o = field_(x + h * a21 * k1, t + c2 * dt, &u);
    if (o != SampleOutcome::kInside) return o;
    const Vec3 k2 = Direction(u, sign);
    o = field_(x + h * (a31 * k1 + a32 * k2), t + c3 * dt, &u);
    if (o != SampleOutcome::kInside) return o;
    const Vec3 k3 = Direction(u, sign);
    o = field_(x + h * (a41 * k1 + a42 * k2 + a43 * k3), t + c4 * dt, &u);
    if (o != SampleOutcome::kInside) return o;
    const Vec3 k4 = Direction(u, sign);
    o = field_(x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4), t + c5 * dt, &u);
    if (o != SampleOutcome::kInside) return o;
    const Vec3 k5 = Direction(u, sign);
    o = field_(x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5), t + dt, &u);
    if (o != SampleOutcome::kInside) return o;
    const Vec3 k6 = Direction(u, sign);
    out->x = x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    o = field_(out->x, t + dt, &out->u);  // FSAL: k7 = g(x_new)
    if (o != SampleOutcome::kInside) return o;
    if (err) {
      const Vec3 k7 = Direction(out->u, sign);
      const Vec3 e = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
      double m = 0.0;
      for (int i = 0; i < 3; ++i) {
        const double scale =
            p_.abs_tolerance + p_.rel_tolerance * std::max(std::abs(x[i]), std::abs(out->x[i]));
        m = std::max(m, std::abs(e[i]) / scale);
      }
      *err = m;
    }
    return SampleOutcome::kInside;
  }

  // Tries steps from *step down until the error is accepted (or min_step_size is reached);
  // *step becomes the step taken, *h_next the proposal for the next step.
  SampleOutcome Rk45Adaptive(const CurveVertex& c, double sign, double* step,
                             double time_per_unit, bool clipped, StepOut* out,
                             double* h_next) const {
    double h = *step;
    for (;;) {
      double err = 0.0;
      const SampleOutcome o = Dp45(c, sign, h, time_per_unit, out, &err);
      if (o != SampleOutcome::kInside) {
        *step = h;
        return o;
      }
      const bool at_min = h <= p_.min_step_size * (1.0 + 1e-12);
      if (err <= 1.0 || at_min) {
        const double grow = err > 0.0 ? std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0) : 5.0;
        *step = h;
        // A step clipped to a limit is the last one; keep the proposal unchanged then.
        if (!clipped) *h_next = std::clamp(h * grow, p_.min_step_size, p_.max_step_size);
        return SampleOutcome::kInside;
      }
      const double shrink = std::clamp(0.9 * std::pow(err, -0.25), 0.1, 0.9);
      h = std::max(p_.min_step_size, h * shrink);
    }
  }

  const Field& field_;
  const IntegratorParams& p_;
  bool has_box_ = false;  // the field's domain box (Field::Bounds), for ProbeStep
  Vec3 box_lo_ = Vec3::Zero(), box_hi_ = Vec3::Zero();
};

// Adapters from a source to the Field concept.
template <class Source>
struct SourceField {  // time-dependent: u(p, t)
  const Source& source;
  [[gnu::always_inline]] SampleOutcome operator()(const Vec3& p, double t, Vec3* u) const {
    return source.Sample(p, t, u);
  }
  // The box outside which Sample answers kOutsideDomain (its grid's bounds).
  bool Bounds(Vec3* lo, Vec3* hi) const {
    *lo = source.Grid().BoundsMin();
    *hi = source.Grid().BoundsMax();
    return true;
  }
};
template <class Source>
struct FrozenField {  // a streamline: u(p, t_seed) whatever the integration time
  const Source& source;
  double t_frozen;
  [[gnu::always_inline]] SampleOutcome operator()(const Vec3& p, double /*t*/, Vec3* u) const {
    return source.Sample(p, t_frozen, u);
  }
  bool Bounds(Vec3* lo, Vec3* hi) const {
    *lo = source.Grid().BoundsMin();
    *hi = source.Grid().BoundsMax();
    return true;
  }
  // Lock-step sampling where the source has it (a steady grid: all lanes' cells located and
  // prefetched, then interpolated); one call per lane otherwise.
  template <int K>
  [[gnu::always_inline]] void SampleLanes(const Vec3* p, const bool* active, Vec3* u,
                                          SampleOutcome* o) const {
    if constexpr (requires { source.template SampleLanes<K>(p, active, u, o); }) {
      source.template SampleLanes<K>(p, active, u, o);
    } else {
      for (int l = 0; l < K; ++l)
        if (active[l]) o[l] = source.Sample(p[l], t_frozen, &u[l]);
    }
  }
};

}  // namespace clearflow::integrate
