// Parameters shared by every integral curve and surface: the integrator (classic RK4 with a
// fixed step or Dormand-Prince RK45 with error control), the step unit, the stopping limits,
// and the per-curve termination reasons.
#pragma once

#include <cmath>
#include <cstdint>
#include <string_view>

#include "absl/status/status.h"

namespace clearflow::integrate {

enum class Method { kRK4, kRK45 };

// kTime: dx/dt = u, the step is an interval of integration time.
// kLength: VTK's LENGTH_UNIT. The integrator runs on the normalised field dx/ds = u/|u|, so
// a step is an arc length; the integration time follows LengthModeTime.
enum class StepUnit { kTime, kLength };

// How a kLength step obtains its integration time.
//   kQuadrature: integrated with the position, as the augmented system y = (x, t),
//     dy/ds = (u/|u|, 1/|u|), by the same Runge-Kutta stages (RK4: dt = h/6 (1/|u1| + 2/|u2|
//     + 2/|u3| + 1/|u4|)): the method's order, no extra field samples. A time-dependent field
//     is sampled at each stage's own time.
//   kVtkStartSpeed: vtkStreamTracer's rule, dt = h / |u(x_n)| with the speed at the step's
//     start (first order: the time drifts from the particle's where the speed varies along
//     the step); kept to reproduce VTK's output.
enum class LengthModeTime { kQuadrature, kVtkStartSpeed };

enum class Direction { kForward, kBackward, kBoth };

enum class Termination : int {
  kNone = 0,           // not terminated (internal)
  kOutOfDomain = 1,    // left the grid bounds (the curve ends on the boundary)
  kInvalidRegion = 2,  // entered a cell touching a masked point, or non-finite velocity
  kStagnation = 3,     // speed below terminal_speed
  kMaxTime = 4,        // |integration time| reached max_time
  kMaxLength = 5,      // arc length reached max_length
  kMaxSteps = 6,       // max_steps steps taken
  kEndOfData = 7,      // a path line reached the end of the time series
};
std::string_view TerminationName(Termination t);  // "out_of_domain", ...

// The most steps one curve may take; larger requests are InvalidArgument.
inline constexpr int64_t kMaxStepsLimit = 1'000'000;

struct IntegratorParams {
  Method method = Method::kRK4;
  StepUnit step_unit = StepUnit::kTime;
  LengthModeTime length_time = LengthModeTime::kQuadrature;  // kLength only
  double step_size = 0.01;      // RK4: the step; RK45: the initial step (in step_unit)
  double min_step_size = 1e-5;  // RK45 only (in step_unit)
  double max_step_size = 0.5;   // RK45 only (in step_unit)
  // RK45 accepts a step when max_i |err_i| / (abs_tolerance + rel_tolerance * |x_i|) <= 1.
  double abs_tolerance = 1e-6;  // length units
  double rel_tolerance = 1e-6;  // dimensionless
  int64_t max_steps = 2000;
  double max_time = HUGE_VAL;    // |integration time| limit (time units)
  double max_length = HUGE_VAL;  // arc length limit (length units)
  double terminal_speed = 1e-12;  // stagnation below this speed (length / time units)
  // Shorten the last step by bisection so that a curve leaving the domain (or entering an
  // invalid region) ends on the boundary, within boundary_tolerance. Off = VTK's behaviour:
  // the curve ends at the last full step.
  bool end_on_boundary = true;
  double boundary_tolerance = 1e-6;  // length units

  // InvalidArgument naming the member: steps > 0 and finite, min <= step <= max for RK45,
  // tolerances > 0, 1 <= max_steps <= kMaxStepsLimit, limits > 0 and not NaN.
  absl::Status Validate() const;
};

}  // namespace clearflow::integrate
