// glyphs: multi-aspect glyphs with relevance-based transparency and coherency-based pruning
// (ComputeGlyphs, Paper B), and the clutter figures of its three stages.
#include <cstdio>
#include <iostream>
#include <optional>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client/cpp/cli/api_names.h"
#include "client/cpp/cli/cli_context.h"

namespace clearflow::cli {
namespace {

struct GlyphOptions {
  std::string dataset;
  std::string preset;
  std::string main_flow;
  std::vector<std::string> attributes;
  std::vector<std::string> relevance;
  std::string coherency;
  std::optional<double> threshold;
  uint32_t stride = 0, max_radius = 0, time_step = 0;
  std::string session, out;
  bool no_clutter = false;
};

absl::StatusOr<v1::GlyphAttribute> AttributeFromName(const std::string& name, const std::string& flag) {
  if (name == "velocity") return v1::GLYPH_ATTRIBUTE_VELOCITY;
  if (name == "vorticity") return v1::GLYPH_ATTRIBUTE_VORTICITY;
  if (name == "strain") return v1::GLYPH_ATTRIBUTE_STRAIN;
  return absl::InvalidArgumentError(
      absl::StrCat(flag, " '", name, "': expected velocity, vorticity or strain"));
}

absl::StatusOr<v1::CoherencyMeasure> CoherencyFromName(const std::string& name) {
  if (name.empty() || name == "both") return v1::COHERENCY_MEASURE_BOTH;
  if (name == "magnitude") return v1::COHERENCY_MEASURE_MAGNITUDE;
  if (name == "orientation") return v1::COHERENCY_MEASURE_ORIENTATION;
  return absl::InvalidArgumentError(
      absl::StrCat("--coherency '", name, "': expected magnitude, orientation or both"));
}

// "ATTR:DETECTOR:v0=a0,v1=a1,..." into an attribute layout.
absl::StatusOr<v1::GlyphAttributeLayout> ParseRelevance(const std::string& text) {
  const std::vector<std::string> parts = absl::StrSplit(text, absl::MaxSplits(':', 2));
  if (parts.size() != 3 || parts[1].empty() || parts[2].empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--relevance '", text, "': expected ATTR:DETECTOR:v0=a0,v1=a1,... (e.g. vorticity:q:0=0,1=1)"));
  }
  v1::GlyphAttributeLayout layout;
  auto attribute = AttributeFromName(parts[0], "--relevance");
  if (!attribute.ok()) return attribute.status();
  layout.set_attribute(*attribute);
  layout.set_detector(parts[1]);
  auto points = ParseControlPoints(parts[2], "--relevance", text);
  if (!points.ok()) return points.status();
  for (const auto& [value, opacity] : *points) {
    v1::TransferFunctionPoint* p = layout.mutable_relevance()->add_points();
    p->set_value(value);
    p->set_opacity(opacity);
  }
  return layout;
}

json StageJson(const v1::GlyphClutterStage& s) {
  return {{"glyphs", s.glyphs()},
          {"coverage", s.coverage()},
          {"depth_complexity_mean", s.depth_complexity_mean()},
          {"occluded_fraction", s.occluded_fraction()}};
}

int RunGlyphs(CliContext& c, const GlyphOptions& o) {
  v1::ComputeGlyphsRequest request;
  request.set_dataset(o.dataset);
  request.set_time_step(o.time_step);
  request.set_session(o.session);
  if (o.preset == "box") request.set_preset(v1::GLYPH_PRESET_BOX);
  else if (o.preset == "manifold") request.set_preset(v1::GLYPH_PRESET_MANIFOLD);
  else if (!o.preset.empty())
    return Fail(absl::InvalidArgumentError(absl::StrCat("--preset '", o.preset, "': expected box or manifold")));
  if (!o.main_flow.empty()) {
    for (const absl::string_view x : absl::StrSplit(o.main_flow, ',')) {
      double v = 0;
      if (!absl::SimpleAtod(x, &v))
        return Fail(absl::InvalidArgumentError(absl::StrCat("--main-flow '", o.main_flow, "': expected X,Y,Z")));
      request.add_main_flow(v);
    }
  }
  auto measure = CoherencyFromName(o.coherency);
  if (!measure.ok()) return Fail(measure.status());
  request.set_coherency(*measure);
  // The attributes shown: those named by --attribute and by --relevance, in that order; with a
  // preset and no --attribute, all three of the preset (--relevance then replaces one's function).
  std::vector<std::string> shown = o.attributes;
  if (!o.preset.empty() && shown.empty() && !o.relevance.empty()) shown = {"velocity", "vorticity", "strain"};
  for (const std::string& name : shown) {
    auto a = AttributeFromName(name, "--attribute");
    if (!a.ok()) return Fail(a.status());
    bool seen = false;
    for (const auto& l : request.attributes()) seen = seen || l.attribute() == *a;
    if (!seen) request.add_attributes()->set_attribute(*a);
  }
  for (const std::string& text : o.relevance) {
    auto layout = ParseRelevance(text);
    if (!layout.ok()) return Fail(layout.status());
    v1::GlyphAttributeLayout* target = nullptr;
    for (auto& l : *request.mutable_attributes())
      if (l.attribute() == layout->attribute()) target = &l;
    if (target == nullptr) target = request.add_attributes();
    *target = *layout;
  }
  if (o.threshold) request.set_threshold(*o.threshold);
  request.set_stride(o.stride);
  request.set_max_radius(o.max_radius);
  request.set_clutter(!o.no_clutter);
  request.set_omit_geometry(o.out.empty() && !o.session.empty());
  auto r = c.Client().ComputeGlyphs(request);
  if (!r.ok()) return Fail(r.status());
  if (!o.out.empty()) {
    if (absl::Status s = WriteFile(o.out, r->vtp()); !s.ok()) return Fail(s);
  }
  if (c.json_output) {
    json attributes = json::array();
    for (const auto& a : r->attributes()) {
      json tf = json::array();
      for (const auto& p : a.relevance().points()) tf.push_back({p.value(), p.opacity()});
      attributes.push_back({{"attribute", GlyphAttributeName(a.attribute())},
                            {"samples", a.samples()},
                            {"relevant", a.relevant()},
                            {"glyphs", a.glyphs()},
                            {"covered_samples", a.covered_samples()},
                            {"detector", a.detector()},
                            {"relevance", tf},
                            {"coherency", CoherencyMeasureName(a.coherency())},
                            {"seconds", a.seconds()}});
    }
    json out{{"glyphs", r->glyphs()},
             {"attributes", attributes},
             {"threshold", r->threshold()},
             {"stride", r->stride()},
             {"seconds", r->seconds()},
             {"object", r->object().empty() ? json(nullptr) : json(r->object())},
             {"out", o.out.empty() ? json(nullptr) : json(o.out)}};
    out["clutter"] = r->has_clutter() ? json{{"grid", StageJson(r->clutter().grid())},
                                             {"relevance", StageJson(r->clutter().relevance())},
                                             {"pruned", StageJson(r->clutter().pruned())}}
                                      : json(nullptr);
    std::cout << out.dump(2) << std::endl;
  } else {
    std::printf("%llu glyphs (threshold %.3g, stride %u), %.3f s\n", (unsigned long long)r->glyphs(),
                r->threshold(), r->stride(), r->seconds());
    for (const auto& a : r->attributes())
      std::printf("  %-9s %llu relevant of %llu samples (%s) -> %llu glyphs\n", GlyphAttributeName(a.attribute()).c_str(),
                  (unsigned long long)a.relevant(), (unsigned long long)a.samples(), a.detector().c_str(),
                  (unsigned long long)a.glyphs());
    if (r->has_clutter()) {
      const auto line = [](const char* stage, const v1::GlyphClutterStage& s) {
        std::printf("  clutter %-9s %6llu glyphs: coverage %.3f, depth complexity %.2f, occluded %.3f\n", stage,
                    (unsigned long long)s.glyphs(), s.coverage(), s.depth_complexity_mean(), s.occluded_fraction());
      };
      line("grid", r->clutter().grid());
      line("relevance", r->clutter().relevance());
      line("pruned", r->clutter().pruned());
    }
    if (!r->object().empty()) std::printf("object %s\n", r->object().c_str());
    if (!o.out.empty()) std::printf("wrote %s\n", o.out.c_str());
  }
  return 0;
}

}  // namespace

void AddGlyphVerbs(CLI::App& app, CliContext& c, std::vector<Verb>& verbs) {
  auto o = std::make_shared<GlyphOptions>();
  auto* command = app.add_subcommand(
      "glyphs",
      "multi-aspect glyphs (velocity arrows, vorticity glyphs, strain ellipsoids) shown where a relevance "
      "transfer function says, thinned by coherency-based pruning; prints the clutter of each stage");
  command->add_option("dataset", o->dataset, "dataset name, e.g. box/box.vtk or builtin/abc")->required();
  command->add_option("--preset", o->preset, "box | manifold (thesis ch. 5 sec. 2)");
  command->add_option("--main-flow", o->main_flow, "X,Y,Z: the manifold preset's main-flow direction (default 1,0,0)");
  command->add_option("--attribute", o->attributes, "velocity|vorticity|strain (repeatable): the attributes shown");
  command->add_option("--relevance", o->relevance,
                      "ATTR:DETECTOR:v0=a0,v1=a1,... (repeatable): opacity over a detector (q, lambda2, shear, "
                      "velocity_magnitude, ..., a dataset scalar, velocity_along)");
  command->add_option("--coherency", o->coherency, "magnitude | orientation | both (default both)");
  command->add_option("--threshold", o->threshold, "coherency threshold tau in [0, 1] (default 0.9; 1 = regular grid)");
  command->add_option("--stride", o->stride, "sample every N-th grid point (default: longest axis / 32)");
  command->add_option("--max-radius", o->max_radius, "largest region radius in samples, 1..64 (default 8)");
  command->add_option("--time-step", o->time_step, "time step index")->capture_default_str();
  command->add_option("--session", o->session, "keep the glyph set in this session (sessions/ID)");
  command->add_option("--out", o->out, "write the glyph set as .vtp");
  command->add_flag("--no-clutter", o->no_clutter, "skip the clutter figures (three ray-query passes)");
  AddJsonFlag(command, c);
  verbs.push_back({command, [&c, o] { return RunGlyphs(c, *o); }});
}

}  // namespace clearflow::cli
