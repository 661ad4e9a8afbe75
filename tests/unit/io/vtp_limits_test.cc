// ParseVtp's limits, on the inputs the fuzzers' findings left in
// tests/fuzz/regressions/vtp_import/: offsets and connectivity hold one value a cell (more
// components used to give more cell ends than cells), and the arrays of one file decode to at
// most kMaxVtpDecodedBytes (a zlib block inflates up to ~1032:1).
#include <gtest/gtest.h>

#include <string>

#include "common/io/byte_cursor.h"
#include "common/io/vtp_reader.h"

namespace clearflow::io {
namespace {

absl::Status ParseRegression(const std::string& name) {
  const std::string path =
      std::string(CLEARFLOW_SOURCE_DIR) + "/tests/fuzz/regressions/vtp_import/" + name;
  absl::StatusOr<std::string> bytes = ReadFileBytes(path);
  EXPECT_TRUE(bytes.ok()) << bytes.status();
  return bytes.ok() ? ParseVtp(*bytes, name).status() : bytes.status();
}

void ExpectRefused(const absl::Status& s, const std::string& part) {
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_NE(s.message().find(part), std::string::npos) << "'" << part << "' not in: " << s;
}

TEST(VtpLimitsTest, OffsetsAndConnectivityHaveOneComponent) {
  ExpectRefused(ParseRegression("offsets_two_components.vtp"),
                "<Lines> offsets must have 1 component, got 2");
  ExpectRefused(ParseRegression("connectivity_two_components.vtp"),
                "<Lines> connectivity must have 1 component, got 2");
}

TEST(VtpLimitsTest, ArraysDecodeWithinTheLimit) {
  ExpectRefused(ParseRegression("decodes_past_the_limit.vtp"),
                "decodes to 2457600000 bytes, above the limit of 2147483648 left for it");
}

}  // namespace
}  // namespace clearflow::io
