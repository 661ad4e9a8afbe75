#include "common/io/dataset_reader.h"

#include <filesystem>
#include <mutex>
#include <optional>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "common/io/nrrd_reader.h"
#include "common/io/pvd_reader.h"
#include "common/io/vti_reader.h"
#include "common/io/vtk_legacy_reader.h"

namespace clearflow::io {
namespace {

std::string Extension(const std::string& path) {
  return absl::AsciiStrToLower(std::filesystem::path(path).extension().string());
}

bool SameGrid(const field::UniformGrid& a, const field::UniformGrid& b) {
  return a.origin == b.origin && a.spacing == b.spacing && a.extent == b.extent &&
         a.whole_extent == b.whole_extent;
}

// `name` and `first_name` are the files as messages call them (FileScope::Name).
absl::Status CheckLike(const field::Snapshot& first, const field::Snapshot& s,
                       const std::string& name, const std::string& first_name) {
  if (!SameGrid(first.grid, s.grid)) {
    const math::Index3 d0 = first.grid.Dims(), d = s.grid.Dims();
    return absl::InvalidArgumentError(absl::StrCat(
        name, ": its grid (", d.x(), "x", d.y(), "x", d.z(), ", origin ", s.grid.origin.x(), " ",
        s.grid.origin.y(), " ", s.grid.origin.z(), ", spacing ", s.grid.spacing.x(), " ",
        s.grid.spacing.y(), " ", s.grid.spacing.z(), ") differs from the first step's (", d0.x(),
        "x", d0.y(), "x", d0.z(), ", origin ", first.grid.origin.x(), " ", first.grid.origin.y(),
        " ", first.grid.origin.z(), ", spacing ", first.grid.spacing.x(), " ",
        first.grid.spacing.y(), " ", first.grid.spacing.z(), ", file ", first_name,
        "); every step of a series must share one grid"));
  }
  for (const field::PointArray& a : first.arrays) {
    const field::PointArray* b = s.FindArray(a.name);
    if (!b || b->kind != a.kind)
      return absl::InvalidArgumentError(absl::StrCat(
          name, ": has no ", std::string(field::ArrayKindName(a.kind)), " array '", a.name,
          "', which the first step (", first_name, ") has; every step needs the same arrays"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<field::Snapshot> ReadSnapshot(const std::string& path, const FileScope& scope) {
  const std::string ext = Extension(path);
  const std::string name = scope.Name(path);
  if (ext == ".nrrd" || ext == ".nhdr") return ReadNrrd(path, scope);  // may read a second file
  if (ext == ".pvd")
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": a .pvd is a time series; open it with OpenDataset"));
  if (ext != ".vtk" && ext != ".vti")
    return absl::InvalidArgumentError(absl::StrCat(
        name, ": unknown extension \"", ext, "\" (expected .vtk, .vti, .nrrd, .nhdr or .pvd)"));
  absl::StatusOr<std::string> bytes = scope.ReadBytes(path);
  if (!bytes.ok()) return bytes.status();
  return ext == ".vtk" ? ParseVtkLegacy(*bytes, name) : ParseVti(*bytes, name);
}

absl::StatusOr<std::shared_ptr<field::TimeSeries>> OpenDataset(const std::string& path,
                                                               size_t cache_budget_bytes) {
  OpenDatasetOptions options;
  options.cache_budget_bytes = cache_budget_bytes;
  return OpenDataset(path, options);
}

absl::StatusOr<std::shared_ptr<field::TimeSeries>> OpenDataset(const std::string& path,
                                                               const OpenDatasetOptions& options) {
  const FileScope& scope = options.scope;
  auto read = [on_read = options.on_file_read, scope](const std::string& p) {
    if (on_read) on_read(p);
    return ReadSnapshot(p, scope);
  };
  const std::string name = scope.Name(path);
  if (Extension(path) != ".pvd") {
    absl::StatusOr<field::Snapshot> snap = read(path);
    if (!snap.ok()) return snap.status();
    return field::TimeSeries::FromSnapshot(*std::move(snap));
  }
  absl::StatusOr<std::vector<PvdEntry>> entries = ReadPvd(path, scope);
  if (!entries.ok()) return entries.status();
  absl::StatusOr<field::Snapshot> first = read(entries->front().path);
  if (!first.ok())
    return absl::Status(first.status().code(),
                        absl::StrCat(name, ": first step: ", first.status().message()));
  // The reference for later steps keeps only the grid and array names/kinds, not the values.
  auto reference = std::make_shared<field::Snapshot>();
  reference->grid = first->grid;
  for (const field::PointArray& a : first->arrays)
    reference->arrays.push_back({a.name, a.kind, {}});
  // The eagerly read first step, handed over on its first Load.
  struct Pending {
    std::mutex mutex;
    std::optional<field::Snapshot> snapshot;
  };
  auto pending = std::make_shared<Pending>();
  pending->snapshot = *std::move(first);
  const std::string first_name = scope.Name(entries->front().path);

  std::vector<field::TimeSeries::Step> steps;
  for (size_t i = 0; i < entries->size(); ++i) {
    const PvdEntry& e = (*entries)[i];
    field::TimeSeries::Step step;
    step.time = e.time;
    step.load = [read, file = e.path, file_name = scope.Name(e.path), reference, first_name,
                 pending, is_first = i == 0]() -> absl::StatusOr<field::Snapshot> {
      if (is_first) {
        std::lock_guard<std::mutex> lock(pending->mutex);
        if (pending->snapshot) {
          field::Snapshot s = *std::move(pending->snapshot);
          pending->snapshot.reset();
          return s;
        }
      }
      absl::StatusOr<field::Snapshot> s = read(file);
      if (!s.ok()) return s.status();
      if (absl::Status st = CheckLike(*reference, *s, file_name, first_name); !st.ok())
        return st;
      return s;
    };
    steps.push_back(std::move(step));
  }
  absl::StatusOr<std::shared_ptr<field::TimeSeries>> series =
      field::TimeSeries::Make(std::move(steps), options.cache_budget_bytes);
  if (!series.ok())
    return absl::Status(series.status().code(),
                        absl::StrCat(name, ": ", series.status().message()));
  return series;
}

}  // namespace clearflow::io
