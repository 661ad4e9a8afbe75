// Verbs for time-dependent integral structures: pathlines, path-surface (one .vtp each) and
// the families streaklines, timelines, streak-surface, time-surfaces (one mesh per output
// time: written as <out>_<k>.vtp plus <out>.pvd, a collection ParaView opens as a series).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <tuple>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/cpp/cli/cli_context.h"
#include "client/cpp/cli/integral_options.h"
#include "common/status/status_macros.h"

namespace clearflow::cli {
namespace {

// "t0,t1,t2" (explicit, increasing) or "START:END:COUNT" (evenly spaced, inclusive).
absl::StatusOr<v1::TimeList> ParseTimeList(const std::string& text, const std::string& option) {
  v1::TimeList list;
  if (absl::StrContains(text, ':')) {
    std::vector<absl::string_view> parts = absl::StrSplit(text, ':');
    double start, end;
    uint32_t count;
    if (parts.size() != 3 || !absl::SimpleAtod(parts[0], &start) ||
        !absl::SimpleAtod(parts[1], &end) || !absl::SimpleAtoi(parts[2], &count))
      return absl::InvalidArgumentError(
          absl::StrCat(option, ": expected START:END:COUNT or t0,t1,..., got '", text, "'"));
    list.set_start(start);
    list.set_end(end);
    list.set_count(count);
    return list;
  }
  for (absl::string_view part : absl::StrSplit(text, ',')) {
    double t;
    if (!absl::SimpleAtod(absl::StripAsciiWhitespace(part), &t))
      return absl::InvalidArgumentError(
          absl::StrCat(option, ": '", part, "' is not a number (expected t0,t1,... or "
                       "START:END:COUNT)"));
    list.add_times(t);
  }
  return list;
}

// <out> without a .vtp / .pvd suffix: members go to <base>_<k>.vtp, the collection to
// <base>.pvd.
std::string FamilyBase(const std::string& out) {
  for (const char* suffix : {".vtp", ".pvd"})
    if (absl::EndsWith(out, suffix)) return out.substr(0, out.size() - 4);
  return out;
}

// Writes every member and the .pvd that lists them with their times (file names relative
// to the .pvd's folder, so the set can be moved as a whole). Returns the member paths.
absl::StatusOr<std::vector<std::string>> WriteFamily(const std::string& out,
                                                     const v1::ComputeFamilyResponse& r) {
  const std::string base = FamilyBase(out);
  std::vector<std::string> paths;
  std::string pvd =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
      "byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (int k = 0; k < r.members_size(); ++k) {
    const std::string path = absl::StrCat(base, "_", k, ".vtp");
    if (absl::Status s = WriteFile(path, r.members(k).vtp()); !s.ok()) return s;
    absl::StrAppend(&pvd,
                    absl::StrFormat("    <DataSet timestep=\"%.17g\" part=\"0\" file=\"%s\"/>\n",
                                    r.members(k).time(),
                                    std::filesystem::path(path).filename().string()));
    paths.push_back(path);
  }
  pvd += "  </Collection>\n</VTKFile>\n";
  if (absl::Status s = WriteFile(base + ".pvd", pvd); !s.ok()) return s;
  return paths;
}

int PrintFamily(CliContext& c, const std::string& dataset, const char* kind,
                const IntegrationOptions& o, const v1::ComputeFamilyResponse& r) {
  std::vector<std::string> paths(size_t(r.members_size()));
  if (!o.out.empty()) {
    auto written = WriteFamily(o.out, r);
    if (!written.ok()) return Fail(written.status());
    paths = *written;
  }
  const std::string pvd = o.out.empty() ? "" : FamilyBase(o.out) + ".pvd";
  if (c.json_output) {
    json members = json::array();
    for (int k = 0; k < r.members_size(); ++k) {
      const v1::FamilyMember& m = r.members(k);
      members.push_back({{"time", m.time()},
                         {"points", m.num_points()},
                         {"lines", m.num_lines()},
                         {"triangles", m.num_triangles()},
                         {"alive", m.alive()},
                         {"ended", m.ended()},
                         {"object", m.object()},
                         {"out", paths[size_t(k)]},
                         {"bytes", m.vtp().size()}});
    }
    std::cout << json{{"dataset", dataset},
                      {"kind", kind},
                      {"members", members},
                      {"compute_seconds", r.compute_seconds()},
                      {"pvd", pvd},
                      {"family", r.family()}}
                     .dump(2)
              << std::endl;
    return 0;
  }
  std::printf("%s: %d members in %.3f s%s%s\n", kind, r.members_size(), r.compute_seconds(),
              pvd.empty() ? "" : " -> ", pvd.c_str());
  for (const v1::FamilyMember& m : r.members())
    std::printf("  t=%-10g %8llu points %8llu lines %8llu triangles  alive %llu ended %llu %s\n",
                m.time(), (unsigned long long)m.num_points(), (unsigned long long)m.num_lines(),
                (unsigned long long)m.num_triangles(), (unsigned long long)m.alive(),
                (unsigned long long)m.ended(), m.object().c_str());
  return 0;
}

// What the family verbs take besides the integration options.
struct FamilyOptions {
  std::string seeds;          // CSV path (path lines, streak lines)
  std::string seed_line;      // x0,y0,z0:x1,y1,z1
  uint32_t seed_points = 0;   // 0 = the server's default (see AddSeedLine)
  double seed_time = NAN;     // NaN = the dataset's first time
  double length = 0;          // path surface
  std::string front = "length";
  std::string release_times, output_times;
  std::string origin, edge_p, edge_q;
  uint32_t res_p = 0, res_q = 0;
  double max_edge = 0;  // surface families: refinement edge length, 0 = none
};

// --attribute for the time-dependent surfaces: sampled at each vertex's time.
void AddTimedAttributes(CLI::App* command, IntegrationOptions& o) {
  command->add_option("--attribute", o.attributes,
                      "derived attribute sampled at every vertex at its time, blended between "
                      "the two dataset steps around it (repeatable: vorticity, q, strain_rate, "
                      "...)");
}

void AddMaxEdge(CLI::App* command, FamilyOptions& f) {
  command->add_option("--max-edge", f.max_edge,
                      "refine: insert seeds (at the seed time, so every member keeps the same "
                      "vertices) where neighbours end farther apart than this; 0 = none");
}

template <typename Request>
void SetSeedTime(const FamilyOptions& f, Request& request) {
  if (!std::isnan(f.seed_time)) request.set_seed_time(f.seed_time);
}

absl::Status FillTimes(const std::string& text, const char* option, v1::TimeList* list) {
  ASSIGN_OR_RETURN(*list, ParseTimeList(text, option));
  return absl::OkStatus();
}

template <typename Request>
absl::Status FillSeedLine(const FamilyOptions& f, Request& request) {
  RETURN_IF_ERROR(ParseSeedLine(f.seed_line, "--seed-line", request.mutable_seed_start(),
                                request.mutable_seed_end()));
  request.set_seed_points(f.seed_points);
  return absl::OkStatus();
}

// What every verb does before sending: check --out/--session, fill the common fields, then
// the verb's own (`fill`, whose errors name the option). One error path for all of them.
template <typename Request, typename Fill>
absl::Status PrepareRequest(const std::string& dataset, const IntegrationOptions& o,
                            Request& request, Fill fill) {
  RETURN_IF_ERROR(CheckOutput(o));
  FillCommonFields(dataset, o, request);
  return fill();
}

int RunPathlines(CliContext& c, const std::string& dataset, const FamilyOptions& f,
                 const IntegrationOptions& o) {
  v1::ComputePathlinesRequest request;
  if (absl::Status s = PrepareRequest(dataset, o, request, [&] {
        SetSeedTime(f, request);
        return ReadSeedsCsv(f.seeds, request.mutable_seeds());
      });
      !s.ok())
    return Fail(s);
  auto r = c.Client().ComputePathlines(request);
  if (!r.ok()) return Fail(r.status());
  return PrintCurves(c, dataset, "path lines", o, *r);
}

int RunPathSurface(CliContext& c, const std::string& dataset, const FamilyOptions& f,
                   const IntegrationOptions& o) {
  v1::ComputePathSurfaceRequest request;
  if (absl::Status s = PrepareRequest(dataset, o, request, [&] {
        SetSeedTime(f, request);
        RETURN_IF_ERROR(FillSeedLine(f, request));
        SetFrontExtent(f.front, f.length, request);
        for (const std::string& a : o.attributes) request.add_attributes(a);
        return absl::OkStatus();
      });
      !s.ok())
    return Fail(s);
  auto r = c.Client().ComputePathSurface(request);
  if (!r.ok()) return Fail(r.status());
  return PrintSurface(c, dataset, "path surface", o, *r);
}

int RunStreaklines(CliContext& c, const std::string& dataset, const FamilyOptions& f,
                   const IntegrationOptions& o) {
  v1::ComputeStreaklinesRequest request;
  if (absl::Status s = PrepareRequest(dataset, o, request, [&] {
        RETURN_IF_ERROR(ReadSeedsCsv(f.seeds, request.mutable_seeds()));
        RETURN_IF_ERROR(
            FillTimes(f.release_times, "--release-times", request.mutable_release_times()));
        return FillTimes(f.output_times, "--output-times", request.mutable_output_times());
      });
      !s.ok())
    return Fail(s);
  auto r = c.Client().ComputeStreaklines(request);
  if (!r.ok()) return Fail(r.status());
  return PrintFamily(c, dataset, "streaklines", o, *r);
}

int RunTimelines(CliContext& c, const std::string& dataset, const FamilyOptions& f,
                 const IntegrationOptions& o) {
  v1::ComputeTimelinesRequest request;
  if (absl::Status s = PrepareRequest(dataset, o, request, [&] {
        SetSeedTime(f, request);
        RETURN_IF_ERROR(FillSeedLine(f, request));
        return FillTimes(f.output_times, "--output-times", request.mutable_output_times());
      });
      !s.ok())
    return Fail(s);
  auto r = c.Client().ComputeTimelines(request);
  if (!r.ok()) return Fail(r.status());
  return PrintFamily(c, dataset, "timelines", o, *r);
}

int RunStreakSurface(CliContext& c, const std::string& dataset, const FamilyOptions& f,
                     const IntegrationOptions& o) {
  v1::ComputeStreakSurfacesRequest request;
  if (absl::Status s = PrepareRequest(dataset, o, request, [&] {
        RETURN_IF_ERROR(FillSeedLine(f, request));
        request.set_max_edge_length(f.max_edge);
        for (const std::string& a : o.attributes) request.add_attributes(a);
        RETURN_IF_ERROR(
            FillTimes(f.release_times, "--release-times", request.mutable_release_times()));
        return FillTimes(f.output_times, "--output-times", request.mutable_output_times());
      });
      !s.ok())
    return Fail(s);
  auto r = c.Client().ComputeStreakSurfaces(request);
  if (!r.ok()) return Fail(r.status());
  return PrintFamily(c, dataset, "streak-surface", o, *r);
}

int RunTimeSurfaces(CliContext& c, const std::string& dataset, const FamilyOptions& f,
                    const IntegrationOptions& o) {
  v1::ComputeTimeSurfacesRequest request;
  if (absl::Status s = PrepareRequest(dataset, o, request, [&] {
        SetSeedTime(f, request);
        for (const auto& [text, option, target] :
             {std::tuple{&f.origin, "--origin", request.mutable_origin()},
              std::tuple{&f.edge_p, "--edge-p", request.mutable_edge_p()},
              std::tuple{&f.edge_q, "--edge-q", request.mutable_edge_q()}}) {
          ASSIGN_OR_RETURN(*target, ParsePoint(*text, option));
        }
        request.set_res_p(f.res_p);
        request.set_res_q(f.res_q);
        request.set_max_edge_length(f.max_edge);
        for (const std::string& a : o.attributes) request.add_attributes(a);
        return FillTimes(f.output_times, "--output-times", request.mutable_output_times());
      });
      !s.ok())
    return Fail(s);
  auto r = c.Client().ComputeTimeSurfaces(request);
  if (!r.ok()) return Fail(r.status());
  return PrintFamily(c, dataset, "time-surfaces", o, *r);
}

using Runner = int (*)(CliContext&, const std::string&, const FamilyOptions&,
                       const IntegrationOptions&);

// One verb: dataset argument, the integration options, then what `add` adds.
template <typename AddOptions>
void AddVerb(CLI::App& app, CliContext& c, std::vector<Verb>& verbs, const char* name,
             const char* help, Runner run, AddOptions add) {
  auto dataset = std::make_shared<std::string>();
  auto f = std::make_shared<FamilyOptions>();
  auto o = std::make_shared<IntegrationOptions>();
  CLI::App* command = app.add_subcommand(name, help);
  command
      ->add_option("dataset", *dataset, "dataset name (time-dependent, e.g. builtin/double_gyre)")
      ->required();
  add(command, *f, *o);
  AddIntegrationOptions(command, *o);
  AddJsonFlag(command, c);
  verbs.push_back({command, [&c, dataset, f, o, run] { return run(c, *dataset, *f, *o); }});
}

void AddSeedTime(CLI::App* command, FamilyOptions& f) {
  command->add_option("--seed-time", f.seed_time,
                      "release time (dataset time units); default the dataset's first time");
}

// `fitted`: the seeding line starts a front (path surfaces), whose default count follows the
// front spacing; otherwise the default is 100.
void AddSeedLine(CLI::App* command, FamilyOptions& f, bool fitted = false) {
  command->add_option("--seed-line", f.seed_line, "x0,y0,z0:x1,y1,z1")->required();
  command->add_option("--seed-points", f.seed_points,
                      fitted ? "particles on the seeding line; default 0 = as many as make their "
                               "spacing the fronts' spacing (as stream-surface, at most 1000)"
                             : "particles on the seeding line; default 100");
}

void AddReleaseTimes(CLI::App* command, FamilyOptions& f) {
  command
      ->add_option("--release-times", f.release_times,
                   "t0,t1,... or START:END:COUNT: a particle leaves each seed at each time")
      ->required();
}

void AddOutputTimes(CLI::App* command, FamilyOptions& f) {
  command
      ->add_option("--output-times", f.output_times,
                   "t0,t1,... or START:END:COUNT: one member (.vtp) per time")
      ->required();
}

}  // namespace

void AddFamilyVerbs(CLI::App& app, CliContext& c, std::vector<Verb>& verbs) {
  AddVerb(app, c, verbs, "pathlines",
          "path lines through the time-dependent field from seeds released at --seed-time "
          "(.vtp, one polyline per seed; on steady data they equal streamlines)",
          RunPathlines, [](CLI::App* command, FamilyOptions& f, IntegrationOptions& o) {
            command->add_option("--seeds", f.seeds, "CSV file, one x,y,z seed a line")
                ->required();
            AddSeedTime(command, f);
            AddDirectionOption(command, o);
          });
  AddVerb(app, c, verbs, "path-surface",
          "path surface: a seeding line's front advected through the time-dependent field "
          "(.vtp with q, time)",
          RunPathSurface, [](CLI::App* command, FamilyOptions& f, IntegrationOptions& o) {
            AddSeedLine(command, f, /*fitted=*/true);
            AddSeedTime(command, f);
            command
                ->add_option("--length", f.length,
                             "how far the front advances: arc length (--front length) or "
                             "integration time (--front time)")
                ->required();
            command->add_option("--front", f.front, "length or time (as stream-surface)")
                ->check(CLI::IsMember({"length", "time"}))
                ->capture_default_str();
            AddDirectionOption(command, o, /*allow_both=*/false);
            AddTimedAttributes(command, o);
          });
  AddVerb(app, c, verbs, "streaklines",
          "streak lines: every seed releases particles at --release-times; one .vtp per "
          "--output-times entry plus a .pvd",
          RunStreaklines, [](CLI::App* command, FamilyOptions& f, IntegrationOptions&) {
            command->add_option("--seeds", f.seeds, "CSV file, one x,y,z seed a line")
                ->required();
            AddReleaseTimes(command, f);
            AddOutputTimes(command, f);
          });
  AddVerb(app, c, verbs, "timelines",
          "time lines: a seeding line released at --seed-time; one .vtp per --output-times "
          "entry plus a .pvd",
          RunTimelines, [](CLI::App* command, FamilyOptions& f, IntegrationOptions&) {
            AddSeedLine(command, f);
            AddSeedTime(command, f);
            AddOutputTimes(command, f);
          });
  AddVerb(app, c, verbs, "streak-surface",
          "streak surface: a seeding line releasing a row at each --release-times entry; one "
          ".vtp per --output-times entry plus a .pvd",
          RunStreakSurface, [](CLI::App* command, FamilyOptions& f, IntegrationOptions& o) {
            AddSeedLine(command, f);
            AddReleaseTimes(command, f);
            AddOutputTimes(command, f);
            AddMaxEdge(command, f);
            AddTimedAttributes(command, o);
          });
  AddVerb(app, c, verbs, "time-surfaces",
          "time surfaces from a seeding patch released at --seed-time; one .vtp per "
          "--output-times entry (same vertices in the same order) plus a .pvd",
          RunTimeSurfaces, [](CLI::App* command, FamilyOptions& f, IntegrationOptions& o) {
            command->add_option("--origin", f.origin, "patch corner x,y,z")->required();
            command->add_option("--edge-p", f.edge_p, "first patch edge vector x,y,z")
                ->required();
            command->add_option("--edge-q", f.edge_q, "second patch edge vector x,y,z")
                ->required();
            command->add_option("--res-p", f.res_p, "points along --edge-p (>= 2); default 20");
            command->add_option("--res-q", f.res_q, "points along --edge-q (>= 2); default 20");
            AddSeedTime(command, f);
            AddOutputTimes(command, f);
            AddMaxEdge(command, f);
            AddTimedAttributes(command, o);
          });
}

}  // namespace clearflow::cli
