#include "common/io/contained_path.h"

#include <algorithm>
#include <string>

#include "absl/strings/str_cat.h"

namespace clearflow::io {

namespace fs = std::filesystem;

bool IsInsideRoot(const fs::path& canonical_root, const fs::path& canonical_path) {
  // Component-wise, so "/data" does not contain "/database".
  const auto [root_end, unused] = std::mismatch(canonical_root.begin(), canonical_root.end(),
                                                canonical_path.begin(), canonical_path.end());
  return root_end == canonical_root.end();
}

absl::StatusOr<fs::path> ResolveInsideRoot(const fs::path& canonical_root, const fs::path& base_dir,
                                           absl::string_view reference) {
  if (reference.empty()) return absl::InvalidArgumentError("is empty");
  if (reference.find('\0') != absl::string_view::npos)
    return absl::InvalidArgumentError("contains a NUL character");
  const fs::path ref{std::string(reference)};
  const fs::path joined = ref.is_absolute() ? ref : base_dir / ref;
  std::error_code ec;
  // weakly_canonical resolves the symlinks of the part that exists and normalizes the rest, so
  // a missing file outside the root is refused as outside, not reported as missing.
  const fs::path weak = fs::weakly_canonical(joined, ec);
  if (ec) return absl::NotFoundError(absl::StrCat("cannot be resolved (", ec.message(), ")"));
  if (!IsInsideRoot(canonical_root, weak))
    return absl::InvalidArgumentError("resolves outside the data root");
  // The strict form: a dangling symlink that looked inside above fails here instead of being
  // followed later, and the file is opened by this symlink-free path.
  const fs::path real = fs::canonical(joined, ec);
  if (ec || !fs::is_regular_file(real, ec))
    return absl::NotFoundError("does not exist (or is not a regular file)");
  if (!IsInsideRoot(canonical_root, real))
    return absl::InvalidArgumentError("resolves outside the data root");
  return real;
}

}  // namespace clearflow::io
