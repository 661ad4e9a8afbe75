#include "common/integrate/integrator_params.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"

namespace clearflow::integrate {

std::string_view TerminationName(Termination t) {
  switch (t) {
    case Termination::kNone: return "none";
    case Termination::kOutOfDomain: return "out_of_domain";
    case Termination::kInvalidRegion: return "invalid_region";
    case Termination::kStagnation: return "stagnation";
    case Termination::kMaxTime: return "max_time";
    case Termination::kMaxLength: return "max_length";
    case Termination::kMaxSteps: return "max_steps";
    case Termination::kEndOfData: return "end_of_data";
  }
  return "unknown";
}

namespace {

absl::Status Positive(std::string_view name, double v, bool allow_inf) {
  if (!(v > 0.0) || (!allow_inf && !std::isfinite(v)))
    return status::InvalidField(
        name, absl::StrCat("must be ", allow_inf ? "> 0" : "finite and > 0", ", got ", v));
  return absl::OkStatus();
}

}  // namespace

absl::Status IntegratorParams::Validate() const {
  for (auto [name, v] : {std::pair<std::string_view, double>{"step_size", step_size},
                         {"abs_tolerance", abs_tolerance},
                         {"rel_tolerance", rel_tolerance},
                         {"boundary_tolerance", boundary_tolerance}}) {
    if (absl::Status s = Positive(name, v, false); !s.ok()) return s;
  }
  if (absl::Status s = Positive("max_time", max_time, true); !s.ok()) return s;
  if (absl::Status s = Positive("max_length", max_length, true); !s.ok()) return s;
  if (!(terminal_speed >= 0.0) || !std::isfinite(terminal_speed))
    return status::InvalidField("terminal_speed",
                                absl::StrCat("must be finite and >= 0, got ", terminal_speed));
  if (max_steps < 1 || max_steps > kMaxStepsLimit)
    return status::InvalidField(
        "max_steps", absl::StrCat("must be in [1, ", kMaxStepsLimit, "], got ", max_steps));
  if (method == Method::kRK45) {
    if (absl::Status s = Positive("min_step_size", min_step_size, false); !s.ok()) return s;
    if (absl::Status s = Positive("max_step_size", max_step_size, false); !s.ok()) return s;
    if (!(min_step_size <= step_size && step_size <= max_step_size))
      return status::InvalidField(
          "step_size",
          absl::StrCat("must lie in [min_step_size, max_step_size] for RK45, got ", min_step_size,
                       " <= ", step_size, " <= ", max_step_size),
          absl::StrCat("RK45 needs min_step_size <= step_size <= max_step_size, got ",
                       min_step_size, " <= ", step_size, " <= ", max_step_size));
  }
  return absl::OkStatus();
}

}  // namespace clearflow::integrate
