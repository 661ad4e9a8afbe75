// Options and request-filling helpers that every integral-structure verb shares
// (integral_verbs.cc: steady structures; family_verbs.cc: time-dependent ones and families).
#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "client/cpp/cli/cli_context.h"
#include "client/cpp/cli/seeds_csv.h"  // ParsePoint, ParseSeedLine, ReadSeedsCsv

namespace clearflow::cli {

// Integration options, as the user typed them.
struct IntegrationOptions {
  std::string integrator = "rk4";
  std::string step_unit = "time";
  std::string direction = "forward";
  double step = 0.0;
  uint32_t max_steps = 0;
  double max_length = 0.0;
  double max_time = 0.0;
  double tolerance = 0.0;
  uint32_t time_step = 0;
  std::vector<std::string> attributes;
  std::string out;
  std::string session;
};

// --integrator --step --step-unit --max-steps --max-length --max-time --tolerance --out
// --session.
void AddIntegrationOptions(CLI::App* command, IntegrationOptions& o);
// --direction (forward, backward, both unless `allow_both` is false).
void AddDirectionOption(CLI::App* command, IntegrationOptions& o, bool allow_both = true);
// --time-step and --attribute: the field step of a steady structure, sampled attributes.
void AddFieldOptions(CLI::App* command, IntegrationOptions& o);

// --out is required unless the result stays in a session.
absl::Status CheckOutput(const IntegrationOptions& o);
v1::IntegrationParams ToParams(const IntegrationOptions& o);

// dataset, session, omit_geometry (no --out) and params, which every integral request has.
template <typename Request>
void FillCommonFields(const std::string& dataset, const IntegrationOptions& o, Request& request) {
  request.set_dataset(dataset);
  request.set_session(o.session);
  request.set_omit_geometry(o.out.empty());
  *request.mutable_params() = ToParams(o);
}
// The field step and sampled attributes of a steady structure's request.
template <typename Request>
void FillFieldFields(const IntegrationOptions& o, Request& request) {
  request.set_time_step(o.time_step);
  for (const std::string& a : o.attributes) request.add_attributes(a);
}

// How far a surface's front advances: --front time sets integration_time, else arc_length.
template <typename Request>
void SetFrontExtent(const std::string& front, double length, Request& request) {
  if (front == "time")
    request.set_integration_time(length);
  else
    request.set_arc_length(length);
}

// Writes the geometry when --out was given (with --session alone it stays on the server).
absl::Status MaybeWriteGeometry(const IntegrationOptions& o, const std::string& vtp);

// Prints a curve-set answer (streamlines, path lines): JSON with counts and terminations, or
// a summary line per reason. `what` names the curves ("streamlines").
int PrintCurves(CliContext& c, const std::string& dataset, const char* what,
                const IntegrationOptions& o, const v1::ComputeStreamlinesResponse& r);
// Prints a surface answer (stream surface, path surface).
int PrintSurface(CliContext& c, const std::string& dataset, const char* what,
                 const IntegrationOptions& o, const v1::ComputeStreamSurfaceResponse& r);

}  // namespace clearflow::cli
