// Points and seeds as the CLI reads them: "x,y,z" points, "x0,y0,z0:x1,y1,z1" seed lines and
// seeds CSV files. A library of its own (clearflow_cli_parsers) so that the fuzz targets in
// tests/fuzz reach the same parser the CLI runs.
#pragma once

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "clearflow/v1/clearflow_service.pb.h"

namespace clearflow::cli {

// "x,y,z"; errors name `where`.
absl::StatusOr<v1::Vec3> ParsePoint(absl::string_view text, const std::string& where);
// "x0,y0,z0:x1,y1,z1" into the two ends; errors name `option`.
absl::Status ParseSeedLine(const std::string& text, const std::string& option, v1::Vec3* start,
                           v1::Vec3* end);
// One x,y,z seed a line; blank lines, '#' comments and a non-numeric header line are skipped.
// InvalidArgument naming `path`:line for a bad line, or when no seed is left.
absl::Status ParseSeedsCsv(absl::string_view text, const std::string& path,
                           google::protobuf::RepeatedPtrField<v1::Vec3>* seeds);
// ParseSeedsCsv of the file's text; NotFound when it cannot be read.
absl::Status ReadSeedsCsv(const std::string& path,
                          google::protobuf::RepeatedPtrField<v1::Vec3>* seeds);

}  // namespace clearflow::cli
