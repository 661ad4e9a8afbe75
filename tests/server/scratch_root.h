// A data root for the server-side tests: scratch/root (the root) next to scratch/outside (what
// a hostile dataset would like to reach), under the build tree, removed afterwards.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace clearflow::server::testing {

class ScratchRoot {
 public:
  ScratchRoot() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    scratch_ = std::filesystem::path(CLEARFLOW_BINARY_DIR) / "server_test_tmp" /
               (info ? std::string(info->test_suite_name()) + "_" + info->name() : "x");
    std::filesystem::remove_all(scratch_);
    std::filesystem::create_directories(scratch_ / "root");
    std::filesystem::create_directories(scratch_ / "outside");
    scratch_ = std::filesystem::canonical(scratch_);
  }
  ~ScratchRoot() {
    std::error_code ec;
    std::filesystem::remove_all(scratch_, ec);
  }
  const std::filesystem::path& scratch() const { return scratch_; }
  std::filesystem::path root() const { return scratch_ / "root"; }
  // Writes `bytes` at scratch/`rel`, creating folders.
  std::filesystem::path Write(const std::string& rel, const std::string& bytes) const {
    const std::filesystem::path p = scratch_ / rel;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }

 private:
  std::filesystem::path scratch_;
};

// A valid 2 x 2 x 2 VTK legacy file with a velocity (one NaN component at point `nan_point`
// when >= 0).
inline std::string SmallVtk(int nan_point = -1) {
  std::string out =
      "# vtk DataFile Version 3.0\nsmall\nASCII\nDATASET STRUCTURED_POINTS\n"
      "DIMENSIONS 2 2 2\nORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 8\nVECTORS velocity float\n";
  for (int p = 0; p < 8; ++p) out += p == nan_point ? "1 nan 0\n" : "1 0 0\n";
  return out;
}

}  // namespace clearflow::server::testing
