// Reader for ParaView collection files (.pvd): the list of (time, part, file) of a series.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/io/file_scope.h"

namespace clearflow::io {

struct PvdEntry {
  double time = 0.0;
  std::string path;  // absolute (resolved against the .pvd's directory by the FileScope)
  int part = 0;
};

// The entries of part 0 (or of the only part present), sorted by time. Errors name the .pvd
// (by scope.Name) and the byte offset: a missing or non-finite timestep, two entries of one
// part at the same time, a file= that resolves outside a confined scope (InvalidArgument) or
// names no file (NotFound), an empty collection.
absl::StatusOr<std::vector<PvdEntry>> ReadPvd(const std::string& path,
                                              const FileScope& scope = FileScope());
absl::StatusOr<std::vector<PvdEntry>> ParsePvd(absl::string_view bytes, const std::string& path,
                                               const FileScope& scope = FileScope());

}  // namespace clearflow::io
