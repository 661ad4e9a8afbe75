#include "common/status/field_violation.h"

#include <optional>

#include "absl/strings/cord.h"
#include "absl/strings/str_split.h"

namespace clearflow::status {
namespace {

// Payload keys (type URLs by absl's convention). A payload holds pairs of strings, each
// ended by '\0': "field\0description\0field\0description\0...". Messages are text, so a NUL
// never occurs in them.
constexpr std::string_view kFieldViolations = "clearflow.status/FieldViolations";
constexpr std::string_view kQuotaViolations = "clearflow.status/QuotaViolations";

using Pairs = std::vector<std::pair<std::string, std::string>>;

// Debian's abseil has a string_view type of its own; the API takes std::string_view.
absl::string_view Absl(std::string_view s) { return absl::string_view(s.data(), s.size()); }

std::string Cat(std::string_view a, std::string_view b, std::string_view c = {},
                std::string_view d = {}) {
  std::string out;
  out.reserve(a.size() + b.size() + c.size() + d.size());
  out.append(a).append(b).append(c).append(d);
  return out;
}

Pairs ReadPairs(const absl::Status& status, std::string_view key) {
  Pairs out;
  const auto payload = status.GetPayload(Absl(key));  // absl::optional here
  if (!payload) return out;
  const std::string bytes(*payload);
  std::vector<std::string> parts = absl::StrSplit(bytes, '\0');
  // The last part is what follows the final '\0' (empty), so it never starts a pair.
  for (size_t i = 0; i + 1 < parts.size(); i += 2)
    out.emplace_back(std::move(parts[i]), std::move(parts[i + 1]));
  return out;
}

void AppendPair(absl::Status& status, std::string_view key, std::string_view a,
                std::string_view b) {
  if (status.ok()) return;
  absl::Cord payload = status.GetPayload(Absl(key)).value_or(absl::Cord());
  payload.Append(Cat(a, std::string_view("\0", 1), b, std::string_view("\0", 1)));
  status.SetPayload(Absl(key), std::move(payload));
}

}  // namespace

absl::Status InvalidField(std::string_view field, std::string_view description) {
  return InvalidField(field, description, Cat(field, " ", description));
}

absl::Status InvalidField(std::string_view field, std::string_view description,
                          std::string_view message) {
  absl::Status status = absl::InvalidArgumentError(Absl(message));
  AddFieldViolation(status, {std::string(field), std::string(description)});
  return status;
}

absl::Status QuotaExceeded(std::string_view subject, std::string_view message) {
  absl::Status status = absl::ResourceExhaustedError(Absl(message));
  AddQuotaViolation(status, {std::string(subject), std::string(message)});
  return status;
}

std::vector<FieldViolation> FieldViolationsOf(const absl::Status& status) {
  std::vector<FieldViolation> out;
  for (auto& [field, description] : ReadPairs(status, kFieldViolations))
    out.push_back({std::move(field), std::move(description)});
  return out;
}

std::vector<QuotaViolation> QuotaViolationsOf(const absl::Status& status) {
  std::vector<QuotaViolation> out;
  for (auto& [subject, description] : ReadPairs(status, kQuotaViolations))
    out.push_back({std::move(subject), std::move(description)});
  return out;
}

void AddFieldViolation(absl::Status& status, const FieldViolation& violation) {
  AppendPair(status, kFieldViolations, violation.field, violation.description);
}

void AddQuotaViolation(absl::Status& status, const QuotaViolation& violation) {
  AppendPair(status, kQuotaViolations, violation.subject, violation.description);
}

absl::Status WithFieldPrefix(const absl::Status& status, std::string_view prefix) {
  if (status.ok()) return status;
  const absl::string_view message = status.message();
  absl::Status out(status.code(), Cat(prefix, std::string_view(message.data(), message.size())));
  status.ForEachPayload([&](absl::string_view key, const absl::Cord& value) {
    if (key != Absl(kFieldViolations)) out.SetPayload(key, value);
  });
  const std::vector<FieldViolation> violations = FieldViolationsOf(status);
  for (const FieldViolation& v : violations)
    AddFieldViolation(out, FieldViolation{Cat(prefix, v.field), v.description});
  if (violations.empty()) {
    std::string_view field = prefix;
    while (!field.empty() && (field.back() == '.' || field.back() == ' ' || field.back() == ':'))
      field.remove_suffix(1);
    return NameField(out, field);
  }
  return out;
}

absl::Status NameField(const absl::Status& status, std::string_view field) {
  if (status.code() != absl::StatusCode::kInvalidArgument || !FieldViolationsOf(status).empty())
    return status;
  absl::Status out = status;
  const absl::string_view message = status.message();
  AddFieldViolation(out, {std::string(field), std::string(message.data(), message.size())});
  return out;
}

absl::Status PrefixFieldPaths(const absl::Status& status, std::string_view prefix) {
  const std::vector<FieldViolation> violations = FieldViolationsOf(status);
  if (violations.empty()) return status;
  absl::Status out(status.code(), status.message());
  status.ForEachPayload([&](absl::string_view key, const absl::Cord& value) {
    if (key != Absl(kFieldViolations)) out.SetPayload(key, value);
  });
  for (const FieldViolation& v : violations)
    AddFieldViolation(out, FieldViolation{Cat(prefix, v.field), v.description});
  return out;
}

}  // namespace clearflow::status
