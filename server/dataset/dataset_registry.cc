#include "server/dataset/dataset_registry.h"

#include <algorithm>
#include <set>

#include "absl/strings/str_cat.h"
#include "common/analytic/analytic_flow.h"
#include "common/analytic/sampling.h"
#include "common/io/contained_path.h"
#include "common/io/dataset_reader.h"
#include "common/io/file_scope.h"
#include "common/io/pvd_reader.h"
#include "common/status/field_violation.h"
#include "server/dataset/dataset_name.h"

namespace clearflow::server {

namespace fs = std::filesystem;

namespace {
// Debian's abseil has its own string_view type; common/ uses std::string_view.
std::string_view Std(absl::string_view s) { return std::string_view(s.data(), s.size()); }
}  // namespace

DatasetRegistry::DatasetRegistry(Options options) : options_(std::move(options)) {}

std::vector<DatasetEntry> DatasetRegistry::List() const {
  std::vector<DatasetEntry> out;
  for (const std::string& flow_name : analytic::AnalyticFlowNames()) {
    const analytic::AnalyticFlow* flow = analytic::FindAnalyticFlow(Std(flow_name));
    out.push_back({absl::StrCat(kBuiltinPrefix, flow_name), "builtin",
                   flow ? flow->description() : "", 0});
  }
  if (options_.data_root.empty()) return out;
  std::error_code ec;
  absl::StatusOr<io::FileScope> scope = io::FileScope::InsideRoot(options_.data_root);
  if (!scope.ok()) return out;
  const fs::path& root = scope->root();
  std::vector<fs::path> files;
  std::set<fs::path> referenced;  // step files of collections (canonical)
  for (auto it = fs::recursive_directory_iterator(
           root, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    std::error_code file_ec;  // not `ec`: an error there (a dangling symlink) ends the walk
    if (!it->is_regular_file(file_ec) || FormatOfPath(it->path()).empty()) continue;
    // A symlink leading out of the root is not listed (Open refuses it; its size is not ours
    // to tell).
    const fs::path real = fs::canonical(it->path(), file_ec);
    if (file_ec || !io::IsInsideRoot(root, real)) continue;
    files.push_back(it->path());
    if (FormatOfPath(it->path()) == "pvd") {
      if (auto entries = io::ReadPvd(it->path().string(), *scope); entries.ok())
        for (const io::PvdEntry& e : *entries) referenced.insert(e.path);
    }
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    if (referenced.count(fs::canonical(file, ec))) continue;  // listed through its .pvd
    DatasetEntry entry;
    entry.name = fs::relative(file, root, ec).generic_string();
    entry.format = FormatOfPath(file);
    entry.file_bytes = fs::file_size(file, ec);
    entry.description = absl::StrCat(entry.format, " file, ", entry.file_bytes, " bytes");
    out.push_back(std::move(entry));
  }
  return out;
}

absl::StatusOr<std::string> DatasetRegistry::Format(absl::string_view name) const {
  if (IsBuiltinName(name)) {
    if (!analytic::FindAnalyticFlow(Std(name.substr(kBuiltinPrefix.size()))))
      return absl::NotFoundError(absl::StrCat("unknown builtin dataset '", name, "'"));
    return std::string("builtin");
  }
  auto path = ResolveDataRootName(options_.data_root, name);
  if (!path.ok()) return path.status();
  return FormatOfPath(*path);
}

absl::StatusOr<std::shared_ptr<const field::TimeSeries>> DatasetRegistry::Open(
    absl::string_view name) {
  if (IsBuiltinName(name)) {
    const absl::string_view flow_name = name.substr(kBuiltinPrefix.size());
    const analytic::AnalyticFlow* flow = analytic::FindAnalyticFlow(Std(flow_name));
    if (!flow) {
      std::string known;
      for (const std::string& n : analytic::AnalyticFlowNames())
        absl::StrAppend(&known, known.empty() ? "" : ", ", kBuiltinPrefix, n);
      return absl::NotFoundError(
          absl::StrCat("unknown builtin dataset '", name, "'; known: ", known));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = open_.find(name);
    if (it != open_.end()) return it->second.series;
    auto series = analytic::MakeAnalyticSeries(*flow, flow->default_dims(), {},
                                               options_.step_cache_bytes);
    if (!series.ok()) return series.status();
    open_[std::string(name)] = {*series, {}};
    return std::shared_ptr<const field::TimeSeries>(*series);
  }
  auto path = ResolveDataRootName(options_.data_root, name);
  if (!path.ok()) return path.status();
  std::error_code ec;
  const fs::file_time_type mtime = fs::last_write_time(*path, ec);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = open_.find(name);
    if (it != open_.end() && it->second.mtime == mtime) return it->second.series;
  }
  // Read outside the lock: a large file must not stall requests for other datasets. Every file
  // the dataset names must resolve inside the data root, and errors name files relative to it.
  io::OpenDatasetOptions open_options;
  open_options.cache_budget_bytes = options_.step_cache_bytes;
  absl::StatusOr<io::FileScope> scope = io::FileScope::InsideRoot(options_.data_root);
  if (!scope.ok()) return scope.status();
  open_options.scope = *std::move(scope);
  auto series = io::OpenDataset(path->string(), open_options);
  if (!series.ok()) return series.status();
  std::lock_guard<std::mutex> lock(mutex_);
  open_[std::string(name)] = {*series, mtime};
  return std::shared_ptr<const field::TimeSeries>(*series);
}

namespace {

size_t AttributeBytes(derived::Attribute attribute, int64_t points) {
  return size_t(points) * size_t(int(derived::AttributeKind(attribute))) * sizeof(float);
}

constexpr double kMiB = 1024.0 * 1024.0;

}  // namespace

absl::StatusOr<std::shared_ptr<derived::DerivedFields>> DatasetRegistry::Derived(
    absl::string_view name, size_t step) {
  auto series = Open(name);
  if (!series.ok()) return series.status();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = derived_.begin(); it != derived_.end(); ++it) {
      if (it->name == name && it->step == step && it->series == *series) {
        derived_.splice(derived_.begin(), derived_, it);
        return derived_.front().fields;
      }
    }
  }
  if (step >= (*series)->NumSteps())
    return absl::OutOfRangeError(absl::StrCat("step ", step, " out of range: dataset '", name,
                                              "' has ", (*series)->NumSteps(), " steps"));
  auto snapshot = (*series)->Load(step);
  if (!snapshot.ok()) return snapshot.status();
  const size_t bytes = field::SnapshotBytes(**snapshot);
  if (bytes > options_.derived_cache_bytes)
    return status::QuotaExceeded(
        "--cache-mb", absl::StrCat("step ", step, " of '", name, "' holds ", bytes / kMiB,
                                   " MiB, more than the whole derived-data cache of ",
                                   options_.derived_cache_bytes / kMiB, " MiB (--cache-mb)"));
  auto fields = std::make_shared<derived::DerivedFields>(*snapshot);
  std::lock_guard<std::mutex> lock(mutex_);
  // Another request may have loaded the same step meanwhile: share its entry.
  for (auto it = derived_.begin(); it != derived_.end(); ++it) {
    if (it->name == name && it->step == step && it->series == *series) {
      derived_.splice(derived_.begin(), derived_, it);
      return derived_.front().fields;
    }
  }
  derived_.push_front({std::string(name), step, *series, fields, bytes, {}});
  derived_bytes_ += bytes;
  EvictLocked(&derived_.front());
  return fields;
}

absl::StatusOr<std::shared_ptr<const field::PointArray>> DatasetRegistry::Attribute(
    const std::shared_ptr<derived::DerivedFields>& fields, derived::Attribute attribute) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = std::find_if(derived_.begin(), derived_.end(),
                           [&](const DerivedEntry& e) { return e.fields == fields; });
    // An evicted entry (still used by this request) is no longer charged: nothing to do.
    if (it != derived_.end()) {
      const int64_t points = fields->snapshot()->grid.NumPoints();
      size_t extra = 0;
      const size_t a = size_t(attribute), g = size_t(derived::Attribute::kGradient);
      if (!it->charged[a]) extra += AttributeBytes(attribute, points);
      if (a != g && !it->charged[g])
        extra += AttributeBytes(derived::Attribute::kGradient, points);
      if (extra > 0) {
        if (it->bytes + extra > options_.derived_cache_bytes)
          return status::QuotaExceeded(
              "--cache-mb",
              absl::StrCat("attribute '", std::string(derived::AttributeName(attribute)), "' of '",
                           it->name, "' step ", it->step, " would bring its cached data to ",
                           (it->bytes + extra) / kMiB,
                           " MiB, more than the whole derived-data cache of ",
                           options_.derived_cache_bytes / kMiB, " MiB (--cache-mb)"));
        // Charged before computing, so concurrent requests see the budget taken.
        it->charged[a] = true;
        it->charged[g] = true;
        it->bytes += extra;
        derived_bytes_ += extra;
        derived_.splice(derived_.begin(), derived_, it);
        EvictLocked(&derived_.front());
      }
    }
  }
  return fields->Get(attribute);
}

void DatasetRegistry::EvictLocked(const DerivedEntry* keep) {
  auto it = derived_.end();
  while (derived_bytes_ > options_.derived_cache_bytes && it != derived_.begin()) {
    --it;
    if (&*it == keep) continue;
    derived_bytes_ -= it->bytes;
    it = derived_.erase(it);
  }
}

size_t DatasetRegistry::CachedBytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return derived_bytes_;
}

size_t DatasetRegistry::CachedEntries() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return derived_.size();
}

}  // namespace clearflow::server
