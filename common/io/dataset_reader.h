// Opening a dataset by file name: one snapshot (.vtk, .vti, .nrrd, .nhdr) or a time series
// (.pvd) whose steps are read lazily into a bounded cache.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "common/field/snapshot.h"
#include "common/field/time_series.h"
#include "common/io/file_scope.h"

namespace clearflow::io {

// Dispatches on the extension (case-insensitive). InvalidArgument for an unknown extension.
// Files are read through `scope`, and messages name them by scope.Name.
absl::StatusOr<field::Snapshot> ReadSnapshot(const std::string& path,
                                             const FileScope& scope = FileScope());

struct OpenDatasetOptions {
  size_t cache_budget_bytes = size_t{1} << 30;
  // Called with the path each time a file is read (observability and tests).
  std::function<void(const std::string& path)> on_file_read;
  // Where the dataset's files may be: the server confines it to the data root, so every file
  // the dataset names (its .pvd steps, a detached NRRD's data) must resolve inside the root,
  // and messages name files relative to it.
  FileScope scope;
};

// A single file becomes a steady series (time from the file, else 0). A .pvd becomes a series
// of its part-0 entries: the first step is read now to validate the collection, the others when
// first needed; every step must have the first step's grid and arrays (same names and kinds),
// else its load fails with an InvalidArgument naming the file. The eagerly read first step is
// held (outside the cache budget) until its first Load hands it to the cache, so it is not
// read twice.
absl::StatusOr<std::shared_ptr<field::TimeSeries>> OpenDataset(const std::string& path,
                                                               size_t cache_budget_bytes);
absl::StatusOr<std::shared_ptr<field::TimeSeries>> OpenDataset(const std::string& path,
                                                               const OpenDatasetOptions& options);

}  // namespace clearflow::io
