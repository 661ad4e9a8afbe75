// Name -> dataset: the embedded analytic flows ("builtin/NAME") and the supported files under
// the data root. Opened datasets and their derived fields are cached and shared between calls;
// the derived fields live in a least-recently-used cache bounded in bytes.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/derived/derived_fields.h"
#include "common/field/time_series.h"

namespace clearflow::server {

struct DatasetEntry {
  std::string name;         // as clients spell it
  std::string format;       // "builtin", "vtk-legacy", "vti", "pvd", "nrrd"
  std::string description;  // one line
  uint64_t file_bytes = 0;  // 0 for builtin datasets
};

class DatasetRegistry {
 public:
  struct Options {
    std::filesystem::path data_root;           // empty: embedded datasets only
    size_t step_cache_bytes = size_t{2} << 30;  // per time series, for lazily loaded steps
    // Bytes of snapshots plus derived arrays kept for recently used (dataset, step) pairs;
    // least recently used pairs go first. Entries still in use by a request stay alive
    // (shared_ptr) after eviction and are freed when that request ends.
    size_t derived_cache_bytes = size_t{2} << 30;
  };
  explicit DatasetRegistry(Options options);

  // Embedded datasets first, then files under the data root in path order. Files referenced by
  // a .pvd in the same folder are left out: the collection stands for them.
  std::vector<DatasetEntry> List() const;

  // The dataset called `name`, opened once and cached (re-opened when the file changed).
  // Every file it names (pvd steps, detached NRRD data) must resolve inside the data root,
  // else InvalidArgument; messages name files relative to the root (io::FileScope).
  absl::StatusOr<std::shared_ptr<const field::TimeSeries>> Open(absl::string_view name);
  // Format string of a dataset name ("builtin", "vti", ...); errors as Open.
  absl::StatusOr<std::string> Format(absl::string_view name) const;

  // Derived fields of one time step, cached for the most recently used steps.
  // ResourceExhausted naming the budget when the step alone is bigger than the whole cache.
  absl::StatusOr<std::shared_ptr<derived::DerivedFields>> Derived(absl::string_view name,
                                                                  size_t step);

  // fields->Get(attribute), with the array (and the velocity gradient it is derived from)
  // charged to the cache entry of `fields` the first time, so the byte budget sees it; may
  // evict other entries. ResourceExhausted, before anything is computed, when the entry would
  // outgrow the whole budget. Use this rather than fields->Get for anything computed on
  // demand.
  absl::StatusOr<std::shared_ptr<const field::PointArray>> Attribute(
      const std::shared_ptr<derived::DerivedFields>& fields, derived::Attribute attribute);

  // Bytes charged to the cache now, and entries in it (for tests and logs).
  size_t CachedBytes() const;
  size_t CachedEntries() const;

  const Options& options() const { return options_; }

 private:
  struct OpenEntry {
    std::shared_ptr<const field::TimeSeries> series;
    std::filesystem::file_time_type mtime{};
  };
  struct DerivedEntry {
    std::string name;
    size_t step;
    std::shared_ptr<const field::TimeSeries> series;  // to notice a re-opened dataset
    std::shared_ptr<derived::DerivedFields> fields;
    size_t bytes = 0;  // snapshot + charged attributes
    std::array<bool, derived::kNumAttributes> charged{};
  };
  // Drops least recently used entries (never `keep`) until the total fits the budget.
  void EvictLocked(const DerivedEntry* keep);

  Options options_;
  mutable std::mutex mutex_;
  size_t derived_bytes_ = 0;
  std::map<std::string, OpenEntry, std::less<>> open_;
  std::list<DerivedEntry> derived_;  // front = most recently used
};

}  // namespace clearflow::server
