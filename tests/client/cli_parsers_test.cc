// The seeds CSV and steps-file parsers read text as the CLI always read files (line by line,
// as std::getline splits them): a header line and comments are skipped, errors name the file
// and line, and in a steps file a final newline adds no request while a blank line re-sends.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "client/cpp/cli/seeds_csv.h"
#include "client/cpp/cli/steps_file.h"

namespace clearflow::cli {
namespace {

TEST(SeedsCsvTest, HeaderCommentsAndBlankLinesAreSkipped) {
  google::protobuf::RepeatedPtrField<v1::Vec3> seeds;
  ASSERT_TRUE(ParseSeedsCsv("x,y,z\n0.5, 1 ,2\n# c\n\r\n3,4,5\r\n", "s.csv", &seeds).ok());
  ASSERT_EQ(seeds.size(), 2);
  EXPECT_EQ(seeds[0].y(), 1.0);
  EXPECT_EQ(seeds[1].z(), 5.0);
}

TEST(SeedsCsvTest, ErrorsNameTheLine) {
  google::protobuf::RepeatedPtrField<v1::Vec3> seeds;
  const absl::Status s = ParseSeedsCsv("1,2,3\n\n4,5\n", "s.csv", &seeds);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "s.csv:3: expected x,y,z, got '4,5'");
  seeds.Clear();
  EXPECT_EQ(ParseSeedsCsv("# nothing\n", "s.csv", &seeds).message(), "s.csv holds no x,y,z seed");
}

std::vector<v1::InteractRequest> Steps(const std::string& text) {
  v1::RenderItem fixed;
  fixed.set_object("s/a");
  auto steps = ParseSteps(text, "f.steps", StepsOptions(), {fixed});
  EXPECT_TRUE(steps.ok()) << steps.status();
  return steps.ok() ? *steps : std::vector<v1::InteractRequest>{};
}

TEST(StepsFileTest, ALineIsARequestAndAFinalNewlineAddsNone) {
  EXPECT_EQ(Steps("azimuth=10\nazimuth=20\n").size(), 2u);
  EXPECT_EQ(Steps("azimuth=10\nazimuth=20").size(), 2u);
  const std::vector<v1::InteractRequest> steps = Steps("azimuth=10\n\n# comment\nzoom=2\n");
  ASSERT_EQ(steps.size(), 3u) << "the blank line re-sends, the comment line does not";
  EXPECT_EQ(steps[1].camera().azimuth_deg(), 10.0);
  EXPECT_EQ(steps[2].camera().zoom(), 2.0);
  EXPECT_EQ(steps[0].items_size(), 1) << "the first request carries the scene";
  EXPECT_EQ(steps[0].width(), 1024u);
}

TEST(StepsFileTest, ErrorsNameTheLine) {
  auto bad = ParseSteps("azimuth=1\nzoom=x\n", "f.steps", StepsOptions(), {});
  EXPECT_EQ(bad.status().message(), "f.steps:2: zoom='x' is not a number");
  EXPECT_EQ(ParseSteps("", "f.steps", StepsOptions(), {}).status().message(),
            "f.steps holds no step");
}

}  // namespace
}  // namespace clearflow::cli
