#include "common/io/file_scope.h"

#include "absl/strings/str_cat.h"
#include "common/io/byte_cursor.h"
#include "common/io/contained_path.h"

namespace clearflow::io {

namespace fs = std::filesystem;

absl::StatusOr<FileScope> FileScope::InsideRoot(const fs::path& root) {
  std::error_code ec;
  FileScope scope;
  scope.root_ = fs::canonical(root, ec);
  if (ec || scope.root_.empty())
    return absl::NotFoundError(
        absl::StrCat("the server's data root cannot be opened (", ec.message(), ")"));
  return scope;
}

absl::StatusOr<std::string> FileScope::Resolve(const std::string& referencing_file,
                                               absl::string_view reference) const {
  std::error_code ec;
  const fs::path dir = fs::absolute(fs::path(referencing_file), ec).parent_path();
  if (confined()) {
    absl::StatusOr<fs::path> p = ResolveInsideRoot(root_, dir, reference);
    if (!p.ok()) return p.status();
    return p->string();
  }
  if (reference.empty()) return absl::InvalidArgumentError("is empty");
  const fs::path ref{std::string(reference)};
  const fs::path p = (ref.is_absolute() ? ref : dir / ref).lexically_normal();
  if (!fs::is_regular_file(p, ec))
    return absl::NotFoundError("does not exist (or is not a regular file)");
  return p.string();
}

std::string FileScope::Name(const std::string& path) const {
  if (!confined()) return path;
  const fs::path rel = fs::path(path).lexically_relative(root_);
  if (rel.empty() || *rel.begin() == "..") return fs::path(path).filename().string();
  return rel.generic_string();
}

std::string FileScope::Quote(absl::string_view reference) const {
  if (confined() && fs::path(std::string(reference)).is_absolute()) return "\"<absolute path>\"";
  return absl::StrCat("\"", reference, "\"");
}

absl::StatusOr<std::string> FileScope::ReadBytes(const std::string& path) const {
  if (!confined()) return ReadFileBytes(path);
  // Resolved again when read: a .pvd's later steps are read long after the collection was
  // checked, and a symlink swapped in meanwhile must not lead the read outside.
  std::error_code ec;
  const fs::path real = fs::canonical(fs::path(path), ec);
  if (ec || !fs::is_regular_file(real, ec))
    return absl::NotFoundError(absl::StrCat(Name(path), ": no such file (or not a regular file)"));
  if (!IsInsideRoot(root_, real))
    return absl::InvalidArgumentError(
        absl::StrCat(Name(path), ": resolves outside the data root"));
  absl::StatusOr<std::string> bytes = ReadFileBytes(real.string());
  if (bytes.ok()) return bytes;
  // ReadFileBytes names the file by its absolute path: give the message the root-relative name.
  std::string message(bytes.status().message());
  const std::string absolute = real.string();
  if (message.compare(0, absolute.size(), absolute) == 0)
    message = Name(absolute) + message.substr(absolute.size());
  return absl::Status(bytes.status().code(), message);
}

}  // namespace clearflow::io
