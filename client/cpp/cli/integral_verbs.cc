// Verbs for steady integral structures (streamlines, stream-surface) and the option and
// request helpers every integral verb shares (integral_options.h).
#include <cstdio>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "client/cpp/cli/api_names.h"
#include "client/cpp/cli/cli_context.h"
#include "client/cpp/cli/integral_options.h"

namespace clearflow::cli {

void AddIntegrationOptions(CLI::App* command, IntegrationOptions& o) {
  command->add_option("--integrator", o.integrator, "rk4 (fixed step) or rk45 (Dormand-Prince)")
      ->check(CLI::IsMember({"rk4", "rk45"}))
      ->capture_default_str();
  command->add_option("--step", o.step, "integration step (RK45: initial step); default 0.01");
  command->add_option("--step-unit", o.step_unit,
                      "time: step is integration time; length: step is arc length (VTK)")
      ->check(CLI::IsMember({"time", "length"}))
      ->capture_default_str();
  command->add_option("--max-steps", o.max_steps, "steps per curve; default 2000");
  command->add_option("--max-length", o.max_length, "arc length limit per curve");
  command->add_option("--max-time", o.max_time, "integration time limit per curve");
  command->add_option("--tolerance", o.tolerance, "RK45 absolute and relative tolerance");
  command->add_option("--out", o.out, "output .vtp path (optional with --session)");
  command->add_option("--session", o.session,
                      "keep the result in this session as an object (for render / fetch)");
}

void AddDirectionOption(CLI::App* command, IntegrationOptions& o, bool allow_both) {
  command
      ->add_option("--direction", o.direction,
                   allow_both ? "forward, backward or both" : "forward or backward")
      ->check(allow_both ? CLI::IsMember({"forward", "backward", "both"})
                         : CLI::IsMember({"forward", "backward"}))
      ->capture_default_str();
}

void AddFieldOptions(CLI::App* command, IntegrationOptions& o) {
  command->add_option("--time-step", o.time_step, "time step index of the field")
      ->capture_default_str();
  command->add_option("--attribute", o.attributes,
                      "derived attribute sampled at every vertex (repeatable), e.g. q");
}

absl::Status CheckOutput(const IntegrationOptions& o) {
  if (o.out.empty() && o.session.empty())
    return absl::InvalidArgumentError("--out is required (or --session to keep the result there)");
  return absl::OkStatus();
}

v1::IntegrationParams ToParams(const IntegrationOptions& o) {
  v1::IntegrationParams p;
  p.set_integrator(o.integrator == "rk45" ? v1::INTEGRATOR_RK45 : v1::INTEGRATOR_RK4);
  p.set_step_unit(o.step_unit == "length" ? v1::STEP_UNIT_LENGTH : v1::STEP_UNIT_TIME);
  p.set_direction(o.direction == "both"       ? v1::DIRECTION_BOTH
                  : o.direction == "backward" ? v1::DIRECTION_BACKWARD
                                              : v1::DIRECTION_FORWARD);
  p.set_step_size(o.step);
  p.set_max_steps(o.max_steps);
  p.set_max_length(o.max_length);
  p.set_max_time(o.max_time);
  p.set_abs_tolerance(o.tolerance);
  p.set_rel_tolerance(o.tolerance);
  return p;
}

absl::Status MaybeWriteGeometry(const IntegrationOptions& o, const std::string& vtp) {
  return o.out.empty() ? absl::OkStatus() : WriteFile(o.out, vtp);
}

int PrintCurves(CliContext& c, const std::string& dataset, const char* what,
                const IntegrationOptions& o, const v1::ComputeStreamlinesResponse& r) {
  if (absl::Status s = MaybeWriteGeometry(o, r.vtp()); !s.ok()) return Fail(s);
  if (c.json_output) {
    json t = json::object();
    for (const auto& count : r.terminations()) t[TerminationName(count.reason())] = count.count();
    std::cout << json{{"dataset", dataset},
                      {"curves", r.num_curves()},
                      {"points", r.num_points()},
                      {"terminations", t},
                      {"compute_seconds", r.compute_seconds()},
                      {"object", r.object()},
                      {"out", o.out},
                      {"bytes", r.vtp().size()}}
                     .dump(2)
              << std::endl;
    return 0;
  }
  std::printf("%llu %s, %llu points in %.3f s -> %s\n", (unsigned long long)r.num_curves(), what,
              (unsigned long long)r.num_points(), r.compute_seconds(),
              o.out.empty() ? r.object().c_str() : o.out.c_str());
  for (const auto& t : r.terminations())
    std::printf("  %-16s %llu\n", TerminationName(t.reason()).c_str(),
                (unsigned long long)t.count());
  return 0;
}

int PrintSurface(CliContext& c, const std::string& dataset, const char* what,
                 const IntegrationOptions& o, const v1::ComputeStreamSurfaceResponse& r) {
  if (absl::Status s = MaybeWriteGeometry(o, r.vtp()); !s.ok()) return Fail(s);
  if (c.json_output) {
    std::cout << json{{"dataset", dataset},
                      {"vertices", r.num_vertices()},
                      {"triangles", r.num_triangles()},
                      {"area", r.area()},
                      {"min_angle_degrees", r.min_angle_degrees()},
                      {"angle_p01_degrees", r.angle_p01_degrees()},
                      {"angle_median_degrees", r.angle_median_degrees()},
                      {"max_edge_ratio", r.max_edge_ratio()},
                      {"seed_points_used", r.seed_points_used()},
                      {"compute_seconds", r.compute_seconds()},
                      {"object", r.object()},
                      {"out", o.out},
                      {"bytes", r.vtp().size()}}
                     .dump(2)
              << std::endl;
    return 0;
  }
  std::printf(
      "%s: %u seed points, %llu vertices, %llu triangles, area %g, smallest angle: min %.1f, "
      "1st percentile %.1f, median %.1f deg, %.3f s -> %s\n",
      what, r.seed_points_used(), (unsigned long long)r.num_vertices(),
      (unsigned long long)r.num_triangles(), r.area(), r.min_angle_degrees(),
      r.angle_p01_degrees(), r.angle_median_degrees(), r.compute_seconds(),
      o.out.empty() ? r.object().c_str() : o.out.c_str());
  return 0;
}

namespace {

int RunStreamlines(CliContext& c, const std::string& dataset, const std::string& seeds_path,
                   const IntegrationOptions& o) {
  if (absl::Status s = CheckOutput(o); !s.ok()) return Fail(s);
  v1::ComputeStreamlinesRequest request;
  FillCommonFields(dataset, o, request);
  FillFieldFields(o, request);
  if (absl::Status s = ReadSeedsCsv(seeds_path, request.mutable_seeds()); !s.ok()) return Fail(s);
  auto r = c.Client().ComputeStreamlines(request);
  if (!r.ok()) return Fail(r.status());
  return PrintCurves(c, dataset, "streamlines", o, *r);
}

int RunStreamSurface(CliContext& c, const std::string& dataset, const std::string& seed_line,
                     const std::string& seed_curve, uint32_t seed_points, double length,
                     const std::string& front, const IntegrationOptions& o) {
  if (absl::Status s = CheckOutput(o); !s.ok()) return Fail(s);
  v1::ComputeStreamSurfaceRequest request;
  FillCommonFields(dataset, o, request);
  FillFieldFields(o, request);
  if (seed_line.empty() == seed_curve.empty())
    return Fail(absl::InvalidArgumentError("give one of --seed-line and --seed-curve"));
  if (!seed_curve.empty()) {
    // The curve's vertices in order, one x,y,z a line (the seeds CSV format).
    if (absl::Status s = ReadSeedsCsv(seed_curve, request.mutable_seed_curve()); !s.ok()) return Fail(s);
  } else if (absl::Status s = ParseSeedLine(seed_line, "--seed-line", request.mutable_seed_start(),
                                            request.mutable_seed_end());
             !s.ok()) {
    return Fail(s);
  }
  request.set_seed_points(seed_points);
  SetFrontExtent(front, length, request);
  auto r = c.Client().ComputeStreamSurface(request);
  if (!r.ok()) return Fail(r.status());
  return PrintSurface(c, dataset, "stream surface", o, *r);
}

}  // namespace

void AddIntegralVerbs(CLI::App& app, CliContext& c, std::vector<Verb>& verbs) {
  auto dataset = std::make_shared<std::string>();
  {
    auto options = std::make_shared<IntegrationOptions>();
    auto seeds = std::make_shared<std::string>();
    auto* command = app.add_subcommand(
        "streamlines", "trace streamlines from seeds; writes one polyline per seed (.vtp)");
    command->add_option("dataset", *dataset, "dataset name")->required();
    command->add_option("--seeds", *seeds, "CSV file, one x,y,z seed a line")->required();
    AddIntegrationOptions(command, *options);
    AddDirectionOption(command, *options);
    AddFieldOptions(command, *options);
    AddJsonFlag(command, c);
    verbs.push_back({command, [&c, dataset, seeds, options] {
                       return RunStreamlines(c, *dataset, *seeds, *options);
                     }});
  }
  {
    auto options = std::make_shared<IntegrationOptions>();
    auto seed_line = std::make_shared<std::string>();
    auto seed_curve = std::make_shared<std::string>();
    auto seed_points = std::make_shared<uint32_t>(0);
    auto length = std::make_shared<double>(0.0);
    auto front = std::make_shared<std::string>("length");
    auto* command = app.add_subcommand(
        "stream-surface",
        "stream surface from a seeding line or curve by an adaptive advancing front (.vtp with q, time)");
    command->add_option("dataset", *dataset, "dataset name")->required();
    command->add_option("--seed-line", *seed_line, "x0,y0,z0:x1,y1,z1: a straight seeding line");
    command->add_option("--seed-curve", *seed_curve,
                        "FILE.csv: a curved seeding curve, its vertices in order, one x,y,z a line "
                        "(instead of --seed-line)");
    command->add_option("--seed-points", *seed_points,
                        "particles on the seeding line (the initial front); default 0 = as "
                        "many as make their spacing the fronts' spacing (--step along the "
                        "line, at most 1000)")
        ->capture_default_str();
    command->add_option("--length", *length,
                        "how far the front advances: arc length (--front length) or "
                        "integration time (--front time)")
        ->required();
    command->add_option("--front", *front,
                        "length: fronts of equal arc length (no slivers in shear); time: "
                        "every front is a time line")
        ->check(CLI::IsMember({"length", "time"}))
        ->capture_default_str();
    AddIntegrationOptions(command, *options);
    AddDirectionOption(command, *options);
    AddFieldOptions(command, *options);
    AddJsonFlag(command, c);
    verbs.push_back({command, [&c, dataset, seed_line, seed_curve, seed_points, length, front, options] {
                       return RunStreamSurface(c, *dataset, *seed_line, *seed_curve, *seed_points, *length,
                                               *front, *options);
                     }});
  }
}

}  // namespace clearflow::cli
