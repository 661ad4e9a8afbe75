#include "client/cpp/cli/seeds_csv.h"

#include <fstream>
#include <sstream>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace clearflow::cli {

absl::StatusOr<v1::Vec3> ParsePoint(absl::string_view text, const std::string& where) {
  std::vector<absl::string_view> parts = absl::StrSplit(text, ',');
  double xyz[3];
  if (parts.size() != 3)
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": expected x,y,z, got '", text, "'"));
  for (int a = 0; a < 3; ++a)
    if (!absl::SimpleAtod(absl::StripAsciiWhitespace(parts[size_t(a)]), &xyz[a]))
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": '", parts[size_t(a)], "' is not a number"));
  v1::Vec3 v;
  v.set_x(xyz[0]);
  v.set_y(xyz[1]);
  v.set_z(xyz[2]);
  return v;
}

absl::Status ParseSeedLine(const std::string& text, const std::string& option, v1::Vec3* start,
                           v1::Vec3* end) {
  std::vector<absl::string_view> ends = absl::StrSplit(text, ':');
  if (ends.size() != 2)
    return absl::InvalidArgumentError(
        absl::StrCat(option, ": expected x0,y0,z0:x1,y1,z1, got '", text, "'"));
  auto a = ParsePoint(ends[0], option + " start");
  if (!a.ok()) return a.status();
  auto b = ParsePoint(ends[1], option + " end");
  if (!b.ok()) return b.status();
  *start = *a;
  *end = *b;
  return absl::OkStatus();
}

absl::Status ParseSeedsCsv(absl::string_view text, const std::string& path,
                           google::protobuf::RepeatedPtrField<v1::Vec3>* seeds) {
  int number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++number;
    absl::string_view trimmed = absl::StripAsciiWhitespace(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    auto point = ParsePoint(trimmed, absl::StrCat(path, ":", number));
    if (!point.ok()) {
      if (seeds->empty() && number == 1) continue;  // a header such as "x,y,z"
      return point.status();
    }
    *seeds->Add() = *point;
  }
  if (seeds->empty())
    return absl::InvalidArgumentError(absl::StrCat(path, " holds no x,y,z seed"));
  return absl::OkStatus();
}

absl::Status ReadSeedsCsv(const std::string& path,
                          google::protobuf::RepeatedPtrField<v1::Vec3>* seeds) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read seeds file ", path));
  std::ostringstream text;
  text << in.rdbuf();
  return ParseSeedsCsv(text.str(), path, seeds);
}

}  // namespace clearflow::cli
