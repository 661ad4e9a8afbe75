// Page sizes and page tokens of the List calls (ListDatasets, ListObjects). A token is
// stateless: the web-safe base64 of the list it belongs to and the last position of its page,
// so the server keeps nothing between pages and a token from another list is refused.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"

namespace clearflow::server {

inline constexpr int kDefaultPageSize = 100;
inline constexpr int kMaxPageSize = 1000;

// 0 -> kDefaultPageSize; InvalidArgument naming page_size when negative or above kMaxPageSize.
absl::StatusOr<int> PageSize(int32_t requested);

// The token that resumes `list` ("datasets", "objects:sessions/ID") after `position`.
std::string EncodePageToken(std::string_view list, std::string_view position);
// The position a token names: "" for an empty token (the first page); InvalidArgument naming
// page_token for anything that is not a token of `list`.
absl::StatusOr<std::string> DecodePageToken(std::string_view token, std::string_view list);

}  // namespace clearflow::server
