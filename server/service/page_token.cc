#include "server/service/page_token.h"

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"

namespace clearflow::server {
namespace {

// Between the list and the position: a byte neither a dataset nor an object name contains.
constexpr char kSeparator = '\n';

}  // namespace

absl::StatusOr<int> PageSize(int32_t requested) {
  if (requested == 0) return kDefaultPageSize;
  if (requested < 0 || requested > kMaxPageSize)
    return status::InvalidField(
        "page_size", absl::StrCat("must be in [0, ", kMaxPageSize, "] (0 = ", kDefaultPageSize,
                                  "), got ", requested));
  return int(requested);
}

std::string EncodePageToken(std::string_view list, std::string_view position) {
  std::string plain(list);
  plain += kSeparator;
  plain += position;
  return absl::WebSafeBase64Escape(plain);
}

absl::StatusOr<std::string> DecodePageToken(std::string_view token, std::string_view list) {
  if (token.empty()) return std::string();
  std::string plain;
  const std::string prefix = std::string(list) + kSeparator;
  if (!absl::WebSafeBase64Unescape(absl::string_view(token.data(), token.size()), &plain) ||
      plain.size() <= prefix.size() || plain.compare(0, prefix.size(), prefix) != 0)
    return status::InvalidField("page_token",
                                "is not a next_page_token of this list (pass it back unchanged, or "
                                "leave it empty for the first page)");
  return plain.substr(prefix.size());
}

}  // namespace clearflow::server
