// The integration loop behind every integral curve: RK4 or Dormand-Prince RK45 steps with
// the stopping rules of IntegratorParams, templated on the field so that the per-sample call
// inlines (no virtual dispatch in the hot path), and on a sink that receives the vertices.
//
// RK4:  k1 = g(x), k2 = g(x + h/2 k1), k3 = g(x + h/2 k2), k4 = g(x + h k3),
//       x' = x + h/6 (k1 + 2 k2 + 2 k3 + k4)  (classic Runge-Kutta, Butcher 2008).
// RK45: Dormand & Prince (1980) 5(4) pair with FSAL; error = h |sum (b_i - b*_i) k_i|.
// g(x) = s u(x) for StepUnit::kTime and s u(x)/|u(x)| for kLength (s = +-1 the direction).
// Time: in kTime a step of h is h of time. In kLength (LengthModeTime::kQuadrature) the time
// is the last component of the augmented system y = (x, t), dy/ds = (g(x), w(x)) with
// w = 1/|u|, integrated by the same stages: RK4 stage times t + s h/2 w1, t + s h/2 w2,
// t + s h w3 and dt = h/6 (w1 + 2 w2 + 2 w3 + w4); RK45 with its a_ij / b_i (its error
// control stays on x). The w_i come from the samples the position needs anyway.
// kVtkStartSpeed: dt = h w(x_n) for the whole step (VTK's rule).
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
  CurveTracer(const Field& field, const IntegratorParams& params)
      : field_(field),
        p_(params),
        quad_(params.step_unit == StepUnit::kLength &&
              params.length_time == LengthModeTime::kQuadrature) {
    if constexpr (requires(Vec3* lo, Vec3* hi) { field.Bounds(lo, hi); })
      has_box_ = field.Bounds(&box_lo_, &box_hi_);
  }

  struct StepOut {
    Vec3 x;
    Vec3 u;          // velocity at x
    double dt = 0.0;  // the step's integration time, >= 0 (the curve's time moves by sign dt)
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
    // time_per_unit is exact in kTime and kVtkStartSpeed, a prediction with kQuadrature (the
    // step's time is known after the step: see LandOnTimeLimit).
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
    // Time per step unit: 1 in time mode, 1/|u(x_n)| in length mode (VTK's rule; with
    // kQuadrature the prediction the limits are planned with).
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
  bool Finish(State* s, SampleOutcome o, const StepOut& step_out, Sink& sink,
              Termination* why) const {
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
    StepOut out = step_out;
    if (quad_) LandOnTimeLimit(s, &out);
    Emit(s, out, sink);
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
    if (s->have_best) Emit(s, s->best, sink);
    s->bisect_it = -1;
    *why = s->bisect_why;
  }

 private:
  // Probes of one boundary search: bisection alone needs log2(step / tolerance) (~16 for the
  // bench's 0.05 / 1e-6); the predicted probes of ProbeStep usually need 3-4.
  static constexpr int kMaxProbes = 96;
  // Redos of a kQuadrature step that must end on the time limit (LandOnTimeLimit): each
  // shrinks the time mismatch by a factor ~h |grad w| / w, so 2-3 reach rounding.
  static constexpr int kMaxTimeRedos = 4;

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

  // The integration time left before the curve's time limit.
  static double RemainingTime(const State& s) {
    return s.time_limit - std::abs(s.cur.time - s.t0);
  }

  // kQuadrature: a step's time is known only once it is taken, so a step planned to end on
  // the time limit (with the start speed's prediction, Plan) ends a little before or after it,
  // and an unclipped one may pass it. Such a step is redone with its size rescaled by
  // remaining / dt (a secant step through h = 0: dt is nearly proportional to h, and each
  // redo multiplies the mismatch by ~h |grad w| / w) until its time is within elapsed_eps of
  // the limit or kMaxTimeRedos are spent; the curve then ends on the limit (clip =
  // time_reason) and dt is set to the remaining time, so no vertex passes the limit by more
  // than rounding (the label absorbs what mismatch is left, ~1e-9 of the step's time in the
  // worst case). Only the last step of a time-limited curve pays for the redos. A redo that
  // fails (a sample outside the valid domain) keeps the last inside attempt: past the limit,
  // its time is clipped; short of it, the curve goes on and its next step finds the boundary.
  // A redo is never longer than the length limit allows; one that stops there ends the curve
  // on the length limit instead.
  void LandOnTimeLimit(State* s, StepOut* out) const {
    const double remaining = RemainingTime(*s);
    const bool planned_on_limit = s->clipped && s->clip == s->time_reason;
    if (!planned_on_limit && out->dt <= remaining) return;
    const double max_h = (p_.max_length - std::abs(s->cur.arc_length)) / s->len_per_unit;
    double h = s->step;
    bool failed = false;
    for (int it = 0; it < kMaxTimeRedos && std::abs(out->dt - remaining) > s->elapsed_eps;
         ++it) {
      if (!(out->dt > 0.0)) break;
      const double h_new = std::min(h * (remaining / out->dt), max_h);
      if (!(h_new > 0.0) || h_new == h) break;
      StepOut trial;
      const SampleOutcome o =
          p_.method == Method::kRK4
              ? Rk4(s->cur, s->sign, h_new, s->time_per_unit, &trial)
              : Dp45(s->cur, s->sign, h_new, s->time_per_unit, &trial, nullptr);
      if (o != SampleOutcome::kInside) {
        failed = true;
        break;
      }
      h = h_new;
      *out = trial;
    }
    s->step = h;
    if (out->dt < remaining - s->elapsed_eps && (failed || h >= max_h)) {
      s->clipped = h >= max_h;
      s->clip = s->clipped ? Termination::kMaxLength : Termination::kNone;
      return;
    }
    out->dt = remaining;
    s->clipped = true;
    s->clip = s->time_reason;
  }

  template <class Sink>
  void Emit(State* s, const StepOut& out, Sink& sink) const {
    CurveVertex& cur = s->cur;
    const double seg = (out.x - cur.position).norm();
    cur.arc_length += s->sign * seg;
    // kQuadrature: a bisection probe (a shorter step than a planned one) may still pass the
    // limit by the prediction's error; no vertex reports a time beyond it.
    cur.time += s->sign * (quad_ ? std::min(out.dt, RemainingTime(*s)) : out.dt);
    cur.position = out.x;
    cur.velocity = out.u;
    sink(static_cast<const CurveVertex&>(cur));
  }

  [[gnu::always_inline]] Vec3 Direction(const Vec3& u, double sign) const {
    if (p_.step_unit == StepUnit::kTime) return sign * u;
    const double n = u.norm();
    return n > 0.0 ? Vec3((sign / n) * u) : Vec3::Zero();
  }
  // Direction(u, sign) in *k (bit for bit: sign * (1/n) == sign / n for sign = +-1), and the
  // time per arc length w = 1/|u| there (kLength; 0 where u = 0, which a stage can meet only
  // at a stagnation point: the time then does not grow across that stage).
  [[gnu::always_inline]] double Slope(const Vec3& u, double sign, Vec3* k) const {
    if (p_.step_unit == StepUnit::kTime) {
      *k = sign * u;
      return 1.0;
    }
    const double n = u.norm();
    if (!(n > 0.0)) {
      *k = Vec3::Zero();
      return 0.0;
    }
    const double w = 1.0 / n;
    *k = (sign * w) * u;
    return w;
  }
  // The time offset of a stage at step fraction `hh` (= a h) whose time weight is `w` (the
  // stage's sum a_ij w_j): s hh w with kQuadrature; else the fixed-rate `dt_fixed` (= a dt).
  [[gnu::always_inline]] double StageDt(double sign, double hh, double w, double dt_fixed) const {
    return quad_ ? sign * (hh * w) : dt_fixed;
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
    double dt[K], w1[K], w2[K], w3[K];
    for (int l = 0; l < K; ++l) {
      dt[l] = sign[l] * h[l] * time_per_unit[l];
      w1[l] = Slope(c[l]->velocity, sign[l], &k1[l]);
      o[l] = field_(c[l]->position + (0.5 * h[l]) * k1[l],
                    c[l]->time + StageDt(sign[l], 0.5 * h[l], w1[l], 0.5 * dt[l]), &u[l]);
    }
    for (int l = 0; l < K; ++l) {
      if (o[l] != SampleOutcome::kInside) continue;
      w2[l] = Slope(u[l], sign[l], &k2[l]);
      o[l] = field_(c[l]->position + (0.5 * h[l]) * k2[l],
                    c[l]->time + StageDt(sign[l], 0.5 * h[l], w2[l], 0.5 * dt[l]), &u[l]);
    }
    for (int l = 0; l < K; ++l) {
      if (o[l] != SampleOutcome::kInside) continue;
      w3[l] = Slope(u[l], sign[l], &k3[l]);
      o[l] = field_(c[l]->position + h[l] * k3[l],
                    c[l]->time + StageDt(sign[l], h[l], w3[l], dt[l]), &u[l]);
    }
    for (int l = 0; l < K; ++l) {
      if (o[l] != SampleOutcome::kInside) continue;
      Vec3 k4;
      const double w4 = Slope(u[l], sign[l], &k4);
      out[l].x = c[l]->position + (h[l] / 6.0) * (k1[l] + 2.0 * (k2[l] + k3[l]) + k4);
      out[l].dt = Rk4Dt(h[l], time_per_unit[l], w1[l], w2[l], w3[l], w4);
      o[l] = field_(out[l].x, c[l]->time + sign[l] * out[l].dt, &out[l].u);
    }
  }

  // RK4's step time: the quadrature h/6 (w1 + 2 (w2 + w3) + w4), or h x the fixed rate.
  [[gnu::always_inline]] double Rk4Dt(double h, double time_per_unit, double w1, double w2,
                                      double w3, double w4) const {
    return quad_ ? (h / 6.0) * (w1 + 2.0 * (w2 + w3) + w4) : h * time_per_unit;
  }

  // Rk4N for a field that samples K lanes at once (time-independent: FrozenField, so the
  // stage times are not needed; the step's dt is): the same expressions, each stage's K
  // sample points handed over together.
  template <int K>
  [[gnu::always_inline]] inline void Rk4Batched(const CurveVertex* const* c, const double* sign,
                                                const double* h, const double* time_per_unit,
                                                StepOut* out, SampleOutcome* o) const {
    Vec3 k1[K], k2[K], k3[K], u[K], x[K];
    double w1[K], w2[K], w3[K];
    bool active[K];
    for (int l = 0; l < K; ++l) {
      w1[l] = Slope(c[l]->velocity, sign[l], &k1[l]);
      x[l] = c[l]->position + (0.5 * h[l]) * k1[l];
      active[l] = true;
    }
    field_.template SampleLanes<K>(x, active, u, o);
    for (int l = 0; l < K; ++l) {
      active[l] = o[l] == SampleOutcome::kInside;
      if (!active[l]) continue;
      w2[l] = Slope(u[l], sign[l], &k2[l]);
      x[l] = c[l]->position + (0.5 * h[l]) * k2[l];
    }
    field_.template SampleLanes<K>(x, active, u, o);
    for (int l = 0; l < K; ++l) {
      active[l] = o[l] == SampleOutcome::kInside;
      if (!active[l]) continue;
      w3[l] = Slope(u[l], sign[l], &k3[l]);
      x[l] = c[l]->position + h[l] * k3[l];
    }
    field_.template SampleLanes<K>(x, active, u, o);
    for (int l = 0; l < K; ++l) {
      active[l] = o[l] == SampleOutcome::kInside;
      if (!active[l]) continue;
      Vec3 k4;
      const double w4 = Slope(u[l], sign[l], &k4);
      out[l].x = c[l]->position + (h[l] / 6.0) * (k1[l] + 2.0 * (k2[l] + k3[l]) + k4);
      out[l].dt = Rk4Dt(h[l], time_per_unit[l], w1[l], w2[l], w3[l], w4);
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
    Vec3 u, k1, k2, k3, k4, k5, k6;
    const double w1 = Slope(c.velocity, sign, &k1);
    SampleOutcome o = field_(x + h * a21 * k1, t + StageDt(sign, h, a21 * w1, c2 * dt), &u);
    if (o != SampleOutcome::kInside) return o;
    const double w2 = Slope(u, sign, &k2);
    o = field_(x + h * (a31 * k1 + a32 * k2), t + StageDt(sign, h, a31 * w1 + a32 * w2, c3 * dt),
               &u);
    if (o != SampleOutcome::kInside) return o;
    const double w3 = Slope(u, sign, &k3);
    o = field_(x + h * (a41 * k1 + a42 * k2 + a43 * k3),
               t + StageDt(sign, h, a41 * w1 + a42 * w2 + a43 * w3, c4 * dt), &u);
    if (o != SampleOutcome::kInside) return o;
    const double w4 = Slope(u, sign, &k4);
    o = field_(x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4),
               t + StageDt(sign, h, a51 * w1 + a52 * w2 + a53 * w3 + a54 * w4, c5 * dt), &u);
    if (o != SampleOutcome::kInside) return o;
    const double w5 = Slope(u, sign, &k5);
    o = field_(x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5),
               t + StageDt(sign, h, a61 * w1 + a62 * w2 + a63 * w3 + a64 * w4 + a65 * w5, dt),
               &u);
    if (o != SampleOutcome::kInside) return o;
    const double w6 = Slope(u, sign, &k6);
    out->x = x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    out->dt = quad_ ? h * (b1 * w1 + b3 * w3 + b4 * w4 + b5 * w5 + b6 * w6) : h * time_per_unit;
    o = field_(out->x, t + sign * out->dt, &out->u);  // FSAL: k7 = g(x_new)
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
  bool quad_;  // kLength with LengthModeTime::kQuadrature: time is integrated with x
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
