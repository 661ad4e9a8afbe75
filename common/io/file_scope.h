// Which files reading a dataset may open, and how messages name them. The server reads inside
// its data root: every file a dataset names (a .pvd's steps, a detached NRRD's data file,
// anything later) must resolve inside it (contained_path.h), and messages name files by their
// path relative to the root, so no caller learns the server's folders. The default scope
// (command-line tools, tests) opens any path and names files as given.
#pragma once

#include <filesystem>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace clearflow::io {

class FileScope {
 public:
  FileScope() = default;  // unconfined
  // Confined to `root`. NotFound (without the path) when the root cannot be resolved.
  static absl::StatusOr<FileScope> InsideRoot(const std::filesystem::path& root);

  bool confined() const { return !root_.empty(); }
  const std::filesystem::path& root() const { return root_; }  // canonical; empty: unconfined

  // The file that `reference`, written inside `referencing_file`, names: relative to that
  // file's folder unless absolute. Confined: symlinks resolved, InvalidArgument when it leads
  // out of the root. NotFound when no regular file is there. Messages name neither path; the
  // caller prefixes the file and field (e.g. `a.pvd: byte 80: <DataSet> file="x.vti" ...`).
  absl::StatusOr<std::string> Resolve(const std::string& referencing_file,
                                      absl::string_view reference) const;

  // How messages name `path`: relative to the root when confined (just the file name for a
  // path outside it, which Resolve never returns), else `path` itself.
  std::string Name(const std::string& path) const;

  // A reference as messages quote it: `"sub/a.vti"`. Confined, an absolute reference is shown
  // as `"<absolute path>"`: the message goes to clients, and the path may be the server's.
  std::string Quote(absl::string_view reference) const;

  // The file's bytes (ReadFileBytes), errors naming it by Name(path). Confined: InvalidArgument
  // for a path that does not resolve inside the root.
  absl::StatusOr<std::string> ReadBytes(const std::string& path) const;

 private:
  std::filesystem::path root_;
};

}  // namespace clearflow::io
