// reform and reform-family: planar reformation of a session surface and of a family of time
// surfaces (ReformSurface, ReformFamily; Paper D), with the distortion figures, the stack and
// per-point statistics; --out-dir also writes the pictures (metric colour, tensor lines, the
// stack with its opacity transfer function, box plots).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client/cpp/cli/cli_context.h"

namespace clearflow::cli {
namespace {

struct ReformOptions {
  std::vector<std::string> objects;
  std::string session;
  uint32_t iterations = 0;
  double tolerance = 0;
  uint32_t tensor_lines = 0;
  std::string out;
  // reform-family
  std::optional<double> spacing, spacing_per_time;
  std::string opacity_by;
  std::string statistic;
  uint32_t reference = 0;
  uint32_t glyph_stride = 0;
  std::string out_dir;
};

json DistortionJson(const v1::Distortion& d) {
  return {{"area_ratio", {{"mean", d.area_ratio_mean()}, {"min", d.area_ratio_min()},
                          {"max", d.area_ratio_max()}}},
          {"area_symmetric", {{"mean", d.area_symmetric_mean()}, {"max", d.area_symmetric_max()}}},
          {"conformal", {{"mean", d.conformal_mean()}, {"max", d.conformal_max()}}},
          {"flips", d.flips()}};
}

// Every object must lie in --session: the names carry their session, the flag says which one
// the user means, and a mismatch is a mistake worth naming.
absl::Status CheckInSession(const ReformOptions& o) {
  for (const std::string& object : o.objects)
    if (!absl::StartsWith(object, o.session + "/"))
      return absl::InvalidArgumentError(
          absl::StrCat("object '", object, "' is not in --session ", o.session));
  return absl::OkStatus();
}

void FillParams(const ReformOptions& o, v1::ReformParams* params) {
  params->set_max_iterations(o.iterations);
  params->set_tolerance(o.tolerance);
}

// "ARRAY:v0=a0,v1=a1,..." into an item's per-vertex opacity.
absl::Status ParseOpacityBy(const std::string& text, v1::RenderItem* item) {
  const std::vector<std::string> parts = absl::StrSplit(text, absl::MaxSplits(':', 1));
  if (parts.size() != 2 || parts[0].empty() || parts[1].empty())
    return absl::InvalidArgumentError(absl::StrCat(
        "--opacity-by '", text, "': expected ARRAY:v0=a0,v1=a1,... (e.g. vorticity_magnitude:0=0.05,2=0.8)"));
  item->set_opacity_by(parts[0]);
  auto points = ParseControlPoints(parts[1], "--opacity-by", text);
  if (!points.ok()) return points.status();
  for (const auto& [value, opacity] : *points) {
    item->add_opacity_points(value);
    item->add_opacity_points(opacity);
  }
  return absl::OkStatus();
}

// Renders `items` to DIR/NAME.png (a three-quarter view unless `top` asks for a view from +z,
// the natural one of a flat surface).
absl::Status RenderPng(CliContext& c, const std::string& session, std::vector<v1::RenderItem> items,
                       const std::string& path, bool top, double elevation = 30) {
  v1::RenderRequest request;
  request.set_session(session);
  for (auto& item : items) *request.add_items() = std::move(item);
  request.mutable_camera()->set_azimuth_deg(top ? -90 : 35);
  request.mutable_camera()->set_elevation_deg(top ? 89.9 : elevation);
  request.mutable_camera()->set_orthographic(top);
  request.set_width(1024);
  request.set_height(768);
  auto r = c.Client().Render(request);
  if (!r.ok()) return absl::Status(r.status().code(), absl::StrCat(path, ": ", r.status().message()));
  return WriteFile(path, r->png());
}

v1::RenderItem Item(const std::string& object, const std::string& color_by, const std::string& map,
                    bool legend) {
  v1::RenderItem item;
  item.set_object(object);
  item.set_color_by(color_by);
  item.set_color_map(map);
  item.set_legend(legend);
  return item;
}

int RunReform(CliContext& c, const ReformOptions& o) {
  if (absl::Status s = CheckInSession(o); !s.ok()) return Fail(s);
  v1::ReformSurfaceRequest request;
  request.set_object(o.objects[0]);
  FillParams(o, request.mutable_params());
  request.set_tensor_lines(o.tensor_lines);
  request.set_omit_geometry(o.out.empty());
  auto r = c.Client().ReformSurface(request);
  if (!r.ok()) return Fail(r.status());
  if (!o.out.empty()) {
    if (absl::Status s = WriteFile(o.out, r->vtp()); !s.ok()) return Fail(s);
    if (!r->tensor_lines().empty()) {
      const std::filesystem::path p(o.out);
      const std::string lines = (p.parent_path() / (p.stem().string() + "_tensor_lines.vtp")).string();
      if (absl::Status s = WriteFile(lines, r->tensor_lines_vtp()); !s.ok()) return Fail(s);
    }
  }
  if (c.json_output) {
    json out{{"object", r->object()},
             {"iterations", r->iterations()},
             {"converged", r->converged()},
             {"seconds", r->compute_seconds()},
             {"energy", r->energy()}};
    const json distortion = DistortionJson(r->distortion());
    for (const auto& [key, value] : distortion.items()) out[key] = value;
    out["tensor_lines"] = r->tensor_lines().empty() ? json(nullptr) : json(r->tensor_lines());
    out["boundary_loops"] = r->boundary_loops();
    out["stage_seconds"] = {{"conformal", r->conformal_seconds()},
                            {"factorization", r->factorization_seconds()},
                            {"iterations", r->iteration_seconds()}};
    out["out"] = o.out.empty() ? json(nullptr) : json(o.out);
    std::cout << out.dump(2) << std::endl;
  } else {
    const v1::Distortion& d = r->distortion();
    std::printf("%s: %u iterations%s in %.3f s, energy %.4g\n", r->object().c_str(), r->iterations(),
                r->converged() ? "" : " (cap)", r->compute_seconds(), r->energy());
    std::printf("  area ratio mean %.4f min %.4f max %.4f; area sym. mean %.4f max %.4f\n",
                d.area_ratio_mean(), d.area_ratio_min(), d.area_ratio_max(), d.area_symmetric_mean(),
                d.area_symmetric_max());
    std::printf("  conformal mean %.4f max %.4f; flips %llu\n", d.conformal_mean(), d.conformal_max(),
                (unsigned long long)d.flips());
    if (!r->tensor_lines().empty()) std::printf("  tensor lines %s\n", r->tensor_lines().c_str());
    if (!o.out.empty()) std::printf("wrote %s\n", o.out.c_str());
  }
  return 0;
}

int RunReformFamily(CliContext& c, const ReformOptions& o) {
  if (absl::Status s = CheckInSession(o); !s.ok()) return Fail(s);
  if (o.spacing && o.spacing_per_time)
    return Fail(absl::InvalidArgumentError("--spacing and --spacing-per-time exclude each other"));
  v1::ReformFamilyRequest request;
  for (const std::string& object : o.objects) request.add_objects(object);
  FillParams(o, request.mutable_params());
  if (o.spacing) request.set_spacing_distance(*o.spacing);
  if (o.spacing_per_time) request.set_spacing_per_time(*o.spacing_per_time);
  request.set_statistic(o.statistic);
  request.set_reference(o.reference);
  request.set_glyph_stride(o.glyph_stride);
  request.set_omit_geometry(o.out_dir.empty());
  v1::RenderItem stack_item = Item("", o.statistic, "", true);
  if (!o.opacity_by.empty()) {
    if (absl::Status s = ParseOpacityBy(o.opacity_by, &stack_item); !s.ok()) return Fail(s);
  }
  auto r = c.Client().ReformFamily(request);
  if (!r.ok()) return Fail(r.status());
  std::vector<std::string> written;
  if (!o.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec) return Fail(absl::InvalidArgumentError(absl::StrCat("--out-dir ", o.out_dir, ": ", ec.message())));
    const auto write = [&](const std::string& name, const std::string& bytes) -> absl::Status {
      const std::string path = (std::filesystem::path(o.out_dir) / name).string();
      written.push_back(path);
      return WriteFile(path, bytes);
    };
    for (int k = 0; k < r->members_size(); ++k)
      if (absl::Status s = write(absl::StrCat("member_", k, ".vtp"), r->members(k).vtp()); !s.ok())
        return Fail(s);
    if (absl::Status s = write("stack.vtp", r->stack_vtp()); !s.ok()) return Fail(s);
    if (!r->statistics().empty())
      if (absl::Status s = write("statistics.vtp", r->statistics_vtp()); !s.ok()) return Fail(s);
    // The pictures: the stack (coloured by the statistic's array, or by time; transparent by
    // --opacity-by), and the box plots over the reference member (coloured by their mean, with
    // their own legend).
    stack_item.set_object(r->stack());
    if (stack_item.color_by().empty()) stack_item.set_color_by("member_time");
    const std::string stack_png = (std::filesystem::path(o.out_dir) / "stack.png").string();
    if (absl::Status s = RenderPng(c, o.session, {stack_item}, stack_png, false, 20); !s.ok())
      return Fail(s);
    written.push_back(stack_png);
    if (!r->statistics().empty()) {
      const std::string png = (std::filesystem::path(o.out_dir) / "statistics.png").string();
      v1::RenderItem surface = Item(r->members(int(o.reference)).source(), "", "", false);
      surface.set_opacity(0.6);
      if (absl::Status s = RenderPng(c, o.session, {Item(r->statistics(), "", "", true), surface},
                                     png, false);
          !s.ok())
        return Fail(s);
      written.push_back(png);
    }
    const std::string flat_png = (std::filesystem::path(o.out_dir) / "member_0_metric.png").string();
    if (absl::Status s = RenderPng(c, o.session, {Item(r->members(0).object(), "metric_area", "RdBu", true)},
                                   flat_png, true);
        !s.ok())
      return Fail(s);
    written.push_back(flat_png);
  }
  if (c.json_output) {
    json members = json::array();
    for (const auto& m : r->members())
      members.push_back({{"source", m.source()},
                         {"object", m.object()},
                         {"time", std::isfinite(m.time()) ? json(m.time()) : json(nullptr)},
                         {"iterations", m.iterations()},
                         {"area_symmetric_mean", m.distortion().area_symmetric_mean()},
                         {"conformal_mean", m.distortion().conformal_mean()},
                         {"flips", m.distortion().flips()},
                         {"alignment_rms", m.alignment_rms()},
                         {"height", m.height()}});
    std::cout << json{{"members", members},
                      {"stack", r->stack()},
                      {"statistics", r->statistics().empty() ? json(nullptr) : json(r->statistics())},
                      {"family", r->family().empty() ? json(nullptr) : json(r->family())},
                      {"seconds", r->compute_seconds()},
                      {"files", written}}
                     .dump(2)
              << std::endl;
  } else {
    std::printf("%d members reformed and stacked in %.3f s -> %s\n", r->members_size(), r->compute_seconds(),
                r->stack().c_str());
    for (const auto& m : r->members())
      std::printf("  %-48s %3u iterations, area sym. mean %.4f, alignment RMS %.4g, height %.4g\n",
                  m.source().c_str(), m.iterations(), m.distortion().area_symmetric_mean(), m.alignment_rms(),
                  m.height());
    if (!r->statistics().empty()) std::printf("statistics %s\n", r->statistics().c_str());
    for (const std::string& path : written) std::printf("wrote %s\n", path.c_str());
  }
  return 0;
}

void AddCommonOptions(CLI::App* command, ReformOptions& o) {
  command->add_option("--session", o.session, "the session the objects live in (sessions/ID)")->required();
  command->add_option("--iterations", o.iterations, "ARAP local/global iterations at most (default 50, <= 10000)");
  command->add_option("--tolerance", o.tolerance, "stop when the relative energy change is below (default 1e-6)");
}

}  // namespace

void AddReformVerbs(CLI::App& app, CliContext& c, std::vector<Verb>& verbs) {
  {
    auto o = std::make_shared<ReformOptions>();
    auto* command = app.add_subcommand(
        "reform",
        "lay a session surface flat with as little distortion as possible (ARAP from a conformal start): "
        "distortion figures, metric tensor, transformed vectors; stored as OBJECT/reformed");
    command->add_option("object", o->objects, "the surface (sessions/ID/objects/N)")->required()->expected(1);
    AddCommonOptions(command, *o);
    command->add_option("--tensor-lines", o->tensor_lines,
                        "trace this many tensor lines of the metric on the flat surface (OBJECT/tensor_lines)");
    command->add_option("--out", o->out, "write the flat surface (.vtp; tensor lines beside it as *_tensor_lines.vtp)");
    AddJsonFlag(command, c);
    verbs.push_back({command, [&c, o] { return RunReform(c, *o); }});
  }
  {
    auto o = std::make_shared<ReformOptions>();
    auto* command = app.add_subcommand(
        "reform-family",
        "reform every member of a family of time surfaces, stack them (each aligned to the previous one) "
        "and summarize a scalar per point as box plots");
    command->add_option("objects", o->objects, "the members in order, or one family (sessions/ID/families/N)")
        ->required();
    AddCommonOptions(command, *o);
    command->add_option("--spacing", o->spacing, "distance between stacked members");
    command->add_option("--spacing-per-time", o->spacing_per_time,
                        "distance per unit of time between members (instead of --spacing)");
    command->add_option("--opacity-by", o->opacity_by,
                        "ARRAY:v0=a0,v1=a1,...: the stack picture's per-vertex opacity transfer function");
    command->add_option("--statistic", o->statistic,
                        "per-point statistics of this scalar over the members (a point array; "
                        "NAME_magnitude for a vector's length)");
    command->add_option("--reference", o->reference, "the member the box plots stand on (index, default 0)");
    command->add_option("--glyph-stride", o->glyph_stride, "a box plot every N-th point (default: about 400)");
    command->add_option("--out-dir", o->out_dir,
                        "write member_K.vtp, stack.vtp, statistics.vtp and the pictures stack.png, "
                        "statistics.png, member_0_metric.png");
    AddJsonFlag(command, c);
    verbs.push_back({command, [&c, o] { return RunReformFamily(c, *o); }});
  }
}

}  // namespace clearflow::cli
