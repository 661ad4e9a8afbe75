// Verbs about datasets: datasets, describe, stats, export-field.
#include <cstdio>
#include <iostream>

#include "client/cpp/cli/api_names.h"
#include "client/cpp/cli/cli_context.h"

namespace clearflow::cli {
namespace {

template <typename T>
json Array(const google::protobuf::RepeatedField<T>& values) {
  return json(std::vector<T>(values.begin(), values.end()));
}

json ExtentJson(const v1::Extent& e) { return {{"lo", Array(e.lo())}, {"hi", Array(e.hi())}}; }

// Every page by default; with --page-size (or --page-token) the one page asked for, and in
// --json an object {"datasets": [...], "next_page_token": "..."} instead of the plain array.
int RunDatasets(CliContext& c, const PageOptions& page) {
  auto response = page.one_page() ? c.Client().ListDatasets(page.size, page.token)
                                  : c.Client().ListAllDatasets();
  if (!response.ok()) return Fail(response.status());
  if (c.json_output) {
    json list = json::array();
    for (const auto& d : response->datasets())
      list.push_back({{"name", d.name()},
                      {"format", DatasetFormatName(d.format())},
                      {"description", d.description()},
                      {"file_bytes", d.file_bytes()}});
    const json out =
        page.one_page() ? json{{"datasets", list}, {"next_page_token", response->next_page_token()}}
                        : list;
    std::cout << out.dump(2) << std::endl;
    return 0;
  }
  for (const auto& d : response->datasets())
    std::printf("%-36s %-10s %s\n", d.name().c_str(), DatasetFormatName(d.format()).c_str(),
                d.description().c_str());
  if (page.one_page() && !response->next_page_token().empty())
    std::printf("next_page_token: %s\n", response->next_page_token().c_str());
  return 0;
}

int RunDescribe(CliContext& c, const std::string& name) {
  auto d = c.Client().GetDataset(name);
  if (!d.ok()) return Fail(d.status());
  if (c.json_output) {
    json fields = json::array();
    for (const auto& a : d->arrays())
      fields.push_back({{"name", a.name()},
                        {"kind", ArrayKindName(a.kind())},
                        {"components", a.components()},
                        {"min", a.min()},
                        {"max", a.max()}});
    const json out = {{"name", d->name()},
                      {"format", DatasetFormatName(d->format())},
                      {"dims", Array(d->dims())},
                      {"origin", Array(d->origin())},
                      {"spacing", Array(d->spacing())},
                      {"bounds_min", Array(d->bounds_min())},
                      {"bounds_max", Array(d->bounds_max())},
                      {"extent", ExtentJson(d->extent())},
                      {"whole_extent", ExtentJson(d->whole_extent())},
                      {"ghost_layers", d->ghost_layers()},
                      {"num_points", d->num_points()},
                      {"valid_points", d->valid_points()},
                      {"nonfinite_points", d->nonfinite_points()},
                      {"fields", fields},
                      {"times", Array(d->times())},
                      {"attributes", json(std::vector<std::string>(d->attributes().begin(),
                                                                   d->attributes().end()))}};
    std::cout << out.dump(2) << std::endl;
    return 0;
  }
  std::printf("%s (%s)\n  grid    %lld x %lld x %lld = %lld points, %lld valid\n",
              d->name().c_str(), DatasetFormatName(d->format()).c_str(), (long long)d->dims(0),
              (long long)d->dims(1), (long long)d->dims(2), (long long)d->num_points(),
              (long long)d->valid_points());
  if (d->nonfinite_points() > 0)
    std::printf("  nan     %lld points hold NaN/Inf values (invalid, like valid = 0)\n",
                (long long)d->nonfinite_points());
  std::printf("  bounds  [%g, %g] x [%g, %g] x [%g, %g], spacing %g %g %g\n", d->bounds_min(0),
              d->bounds_max(0), d->bounds_min(1), d->bounds_max(1), d->bounds_min(2),
              d->bounds_max(2), d->spacing(0), d->spacing(1), d->spacing(2));
  std::printf("  steps   %d (t = %g .. %g)\n", d->times_size(), d->times(0),
              d->times(d->times_size() - 1));
  for (const auto& a : d->arrays())
    std::printf("  field   %-16s %-7s range %g .. %g\n", a.name().c_str(),
                ArrayKindName(a.kind()).c_str(), a.min(), a.max());
  return 0;
}

int RunStats(CliContext& c, const std::string& dataset, const std::string& attribute,
             uint32_t step) {
  auto s = c.Client().ComputeAttributeStats(dataset, attribute, step);
  if (!s.ok()) return Fail(s.status());
  if (c.json_output) {
    const json out = {{"dataset", s->dataset()}, {"attribute", s->attribute()},
                      {"step", s->time_step()},  {"time", s->time()},
                      {"count", s->count()},     {"min", s->min()},
                      {"max", s->max()},         {"mean", s->mean()},
                      {"stddev", s->stddev()},   {"compute_seconds", s->compute_seconds()}};
    std::cout << out.dump(2) << std::endl;
    return 0;
  }
  std::printf(
      "%s of %s, step %u (t = %g), %lld valid points\n  min %g  max %g  mean %g  "
      "stddev %g\n",
      s->attribute().c_str(), s->dataset().c_str(), s->time_step(), s->time(),
      (long long)s->count(), s->min(), s->max(), s->mean(), s->stddev());
  return 0;
}

int RunExportField(CliContext& c, const v1::ExportFieldRequest& request, const std::string& out) {
  auto bytes = c.Client().ExportField(request);
  if (!bytes.ok()) return Fail(bytes.status());
  if (absl::Status s = WriteFile(out, *bytes); !s.ok()) return Fail(s);
  if (c.json_output) {
    json attributes = json::array();
    for (const std::string& a : request.attributes()) attributes.push_back(a);
    std::cout << json{{"dataset", request.dataset()},
                      {"step", request.time_step()},
                      {"attributes", attributes},
                      {"out", out},
                      {"bytes", bytes->size()}}
                     .dump(2)
              << std::endl;
  } else {
    std::printf("wrote %s (%zu bytes)\n", out.c_str(), bytes->size());
  }
  return 0;
}

}  // namespace

void AddDatasetVerbs(CLI::App& app, CliContext& c, std::vector<Verb>& verbs) {
  auto* datasets = app.add_subcommand("datasets", "list the datasets the server offers");
  AddJsonFlag(datasets, c);
  auto page = std::make_shared<PageOptions>();
  AddPageOptions(datasets, *page);
  verbs.push_back({datasets, [&c, page] { return RunDatasets(c, *page); }});

  auto name = std::make_shared<std::string>();
  auto* describe = app.add_subcommand("describe", "grid, fields, value ranges and time steps");
  describe->add_option("dataset", *name, "dataset name, e.g. box/box.vtk or builtin/abc")
      ->required();
  AddJsonFlag(describe, c);
  verbs.push_back({describe, [&c, name] { return RunDescribe(c, *name); }});

  auto attribute = std::make_shared<std::string>();
  auto step = std::make_shared<uint32_t>(0);
  auto* stats = app.add_subcommand(
      "stats", "min/max/mean/stddev of a derived attribute over valid points");
  stats->add_option("dataset", *name, "dataset name")->required();
  stats->add_option("--attribute", *attribute,
                    "velocity_magnitude, vorticity_magnitude, strain_norm, q, lambda2, shear, "
                    "helicity or normalized_helicity")
      ->required();
  stats->add_option("--time-step", *step, "time step index (0 for steady data)")->capture_default_str();
  AddJsonFlag(stats, c);
  verbs.push_back({stats, [&c, name, attribute, step] {
                     return RunStats(c, *name, *attribute, *step);
                   }});

  auto request = std::make_shared<v1::ExportFieldRequest>();
  auto attributes = std::make_shared<std::vector<std::string>>();
  auto omit = std::make_shared<bool>(false);
  auto out = std::make_shared<std::string>();
  auto* export_field = app.add_subcommand(
      "export-field", "write a time step with derived attributes as VTK ImageData (.vti)");
  export_field->add_option("dataset", *name, "dataset name")->required();
  export_field->add_option("--attribute", *attributes,
                           "derived attribute to add (repeatable): any stats attribute, or "
                           "vorticity, gradient, strain_rate, rotation");
  export_field->add_option("--time-step", *step, "time step index (0 for steady data)")->capture_default_str();
  export_field->add_flag("--only-derived", *omit, "leave out the dataset's own arrays");
  export_field->add_option("--out", *out, "output .vti path")->required();
  AddJsonFlag(export_field, c);
  verbs.push_back({export_field, [&c, name, step, attributes, omit, out, request] {
                     request->set_dataset(*name);
                     request->set_time_step(*step);
                     for (const std::string& a : *attributes) request->add_attributes(a);
                     request->set_omit_source_arrays(*omit);
                     return RunExportField(c, *request, *out);
                   }});
}

}  // namespace clearflow::cli
