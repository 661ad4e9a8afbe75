#include "server/dataset/dataset_name.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/match.h"
#include "common/io/contained_path.h"

namespace clearflow::server {

namespace fs = std::filesystem;

bool IsBuiltinName(absl::string_view name) { return absl::StartsWith(name, kBuiltinPrefix); }

std::string FormatOfPath(const fs::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".vtk") return "vtk-legacy";
  if (ext == ".vti") return "vti";
  if (ext == ".pvd") return "pvd";
  if (ext == ".nrrd" || ext == ".nhdr") return "nrrd";
  return "";
}

absl::StatusOr<fs::path> ResolveDataRootName(const fs::path& root, absl::string_view name) {
  if (name.empty()) return absl::InvalidArgumentError("dataset name is empty");
  if (name.find('\0') != absl::string_view::npos)
    return absl::InvalidArgumentError("dataset name contains a NUL character");
  const fs::path relative{std::string(name)};
  if (relative.is_absolute())
    return absl::InvalidArgumentError(absl::StrCat(
        "dataset name '", name, "' must be relative to the data root, not an absolute path"));
  for (const fs::path& part : relative)
    if (part == "..")
      return absl::InvalidArgumentError(
          absl::StrCat("dataset name '", name, "' must not contain '..'"));
  if (root.empty())
    return absl::NotFoundError(absl::StrCat("dataset '", name,
                                            "' not found: the server has no --data-root"));
  std::error_code ec;
  const fs::path canonical_root = fs::canonical(root, ec);
  // The message goes to clients: it does not name the server's folder.
  if (ec)
    return absl::NotFoundError(
        absl::StrCat("the server's data root cannot be opened (", ec.message(), ")"));
  // A symlink inside the root may point anywhere: the same check as for the files a dataset
  // names (contained_path.h) compares the resolved path with the root.
  absl::StatusOr<fs::path> candidate = io::ResolveInsideRoot(canonical_root, canonical_root, name);
  if (candidate.status().code() == absl::StatusCode::kInvalidArgument)
    return absl::InvalidArgumentError(
        absl::StrCat("dataset name '", name, "' ", candidate.status().message()));
  if (!candidate.ok())
    return absl::NotFoundError(absl::StrCat("dataset '", name, "' not found under the data root"));
  if (FormatOfPath(*candidate).empty())
    return absl::NotFoundError(absl::StrCat("dataset '", name,
                                            "' has an unsupported format (supported: .vtk, .vti, "
                                            ".pvd, .nrrd, .nhdr)"));
  return *std::move(candidate);
}

}  // namespace clearflow::server
