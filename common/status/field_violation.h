// Errors that tell a client what to fix: INVALID_ARGUMENT naming the request field's path
// ("seeds[3].x") and RESOURCE_EXHAUSTED naming the limit ("--max-queued"). The violations ride
// on the absl::Status as payloads, so RETURN_IF_ERROR passes them on unchanged, and the
// service turns them into google.rpc.BadRequest / QuotaFailure details (status_convert.h).
//
// Example:
//   if (!std::isfinite(p.x))
//     return status::InvalidField("seeds[3].x", absl::StrCat("must be finite, got ", p.x));
//   // -> INVALID_ARGUMENT "seeds[3].x must be finite, got nan", one violation {seeds[3].x, ...}
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace clearflow::status {

struct FieldViolation {
  std::string field;        // a path in the request: "params.step_size", "items[0].opacity"
  std::string description;  // what is wrong, with the limit: "must be > 0, got -1"
  bool operator==(const FieldViolation&) const = default;
};

struct QuotaViolation {
  std::string subject;      // the limit: a server flag ("--max-queued") or a request field
  std::string description;  // what exceeded it and the limit's value
  bool operator==(const QuotaViolation&) const = default;
};

// INVALID_ARGUMENT with the message "FIELD DESCRIPTION" and one field violation.
absl::Status InvalidField(std::string_view field, std::string_view description);
// The same with a message of its own (when the English reads better another way).
absl::Status InvalidField(std::string_view field, std::string_view description,
                          std::string_view message);
// RESOURCE_EXHAUSTED with `message` and one quota violation naming `subject`.
absl::Status QuotaExceeded(std::string_view subject, std::string_view message);

// The violations a status carries (empty for none, and for OK).
std::vector<FieldViolation> FieldViolationsOf(const absl::Status& status);
std::vector<QuotaViolation> QuotaViolationsOf(const absl::Status& status);

// Adds a violation to a (non-OK) status: e.g. a client rebuilding a received status.
void AddFieldViolation(absl::Status& status, const FieldViolation& violation);
void AddQuotaViolation(absl::Status& status, const QuotaViolation& violation);

// `status` with `prefix` put before its message and before every field path: a parameter
// struct's Validate() names "step_size", the request calls it "params.step_size"
// (WithFieldPrefix(s, "params.")). An INVALID_ARGUMENT without violations gets one naming
// `prefix` less its trailing '.', so the client still learns which part was wrong.
absl::Status WithFieldPrefix(const absl::Status& status, std::string_view prefix);

// An INVALID_ARGUMENT without violations gets one naming `field`, its message as the
// description (a dataset the request's `dataset` names is refused: its name escapes the data
// root, its file is malformed); any other status is returned as it is.
absl::Status NameField(const absl::Status& status, std::string_view field);
template <typename T>
absl::StatusOr<T> NameField(absl::StatusOr<T> result, std::string_view field) {
  if (result.ok()) return result;
  return NameField(result.status(), field);
}

// `status` with `prefix` put before every field path only (the message stays): a stream's
// sub-request names "seeds[2].x", the stream "live[0].streamlines.seeds[2].x".
absl::Status PrefixFieldPaths(const absl::Status& status, std::string_view prefix);

}  // namespace clearflow::status
