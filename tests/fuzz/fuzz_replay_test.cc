// Every input under tests/fuzz/regressions/<target>/ (one a finding of the fuzzers: a crash, a
// hang or an allocation past a limit) must now be refused cleanly by the same entry function
// the fuzzer ran, and every seed in tests/fuzz/corpus/<target>/ must be answered cleanly.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/fuzz/fuzz_inputs.h"

namespace clearflow::fuzz {
namespace {

namespace fs = std::filesystem;

const fs::path kFuzzDir = fs::path(CLEARFLOW_SOURCE_DIR) / "tests" / "fuzz";

std::vector<fs::path> FilesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string Bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

class FuzzReplayTest : public testing::TestWithParam<FuzzTarget> {};

TEST_P(FuzzReplayTest, RegressionInputsAreRefusedCleanly) {
  for (const fs::path& file : FilesIn(kFuzzDir / "regressions" / GetParam().name)) {
    const absl::Status status = GetParam().entry(Bytes(file));
    EXPECT_FALSE(status.ok()) << file << " is a bad input, yet it was accepted";
    EXPECT_TRUE(IsCleanStatus(status)) << file << ": " << status;
  }
}

TEST_P(FuzzReplayTest, SeedCorpusIsAnsweredCleanly) {
  const std::vector<fs::path> files = FilesIn(kFuzzDir / "corpus" / GetParam().name);
  EXPECT_FALSE(files.empty()) << "no seed corpus for " << GetParam().name;
  int accepted = 0;
  for (const fs::path& file : files) {
    const absl::Status status = GetParam().entry(Bytes(file));
    EXPECT_TRUE(IsCleanStatus(status)) << file << ": " << status;
    accepted += status.ok();
  }
  // The corpus must reach past the first checks: at least one seed is a valid input.
  EXPECT_GT(accepted, 0) << "no seed of " << GetParam().name << " is accepted";
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplayTest, testing::ValuesIn(FuzzTargets()),
                         [](const testing::TestParamInfo<FuzzTarget>& target) {
                           return std::string(target.param.name);
                         });

TEST(FuzzReplay, EveryFolderNamesATarget) {
  std::set<std::string> names;
  for (const FuzzTarget& t : FuzzTargets()) names.insert(t.name);
  for (const char* kind : {"corpus", "regressions"})
    for (const fs::directory_entry& e : fs::directory_iterator(kFuzzDir / kind))
      if (e.is_directory()) {
        EXPECT_TRUE(names.count(e.path().filename().string()))
            << e.path() << " is not a fuzz target's folder";
      }
  for (const std::string& name : names)
    EXPECT_TRUE(fs::is_directory(kFuzzDir / "corpus" / name)) << "no corpus folder for " << name;
}

}  // namespace
}  // namespace clearflow::fuzz
