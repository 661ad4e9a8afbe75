// Confining paths to a folder (the server's data root): a path a dataset file names must
// resolve, symlinks included, inside the root. One check for every reference (dataset names,
// a .pvd's steps, a detached NRRD's data file), so no reader grows its own.
#pragma once

#include <filesystem>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace clearflow::io {

// True when `path` is `root` or lies under it. Both must be canonical (no symlinks, no "..",
// no trailing separator), as std::filesystem::canonical returns them.
bool IsInsideRoot(const std::filesystem::path& canonical_root,
                  const std::filesystem::path& canonical_path);

// The regular file `reference` names, taken relative to `base_dir` unless absolute, with every
// symlink resolved. InvalidArgument "resolves outside the data root" when it leads out of
// `canonical_root` (decided before looking for the file, so the answer says nothing about what
// exists outside), else NotFound when no regular file is there. Messages do not repeat the
// reference or any path: callers prefix the field it came from.
absl::StatusOr<std::filesystem::path> ResolveInsideRoot(
    const std::filesystem::path& canonical_root, const std::filesystem::path& base_dir,
    absl::string_view reference);

}  // namespace clearflow::io
