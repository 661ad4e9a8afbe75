// The per-process data root the file-reading fuzz targets read from: readers that take a path
// get the input written to a file in it and a FileScope confined to it, as the server reads
// inside its data root (common/io/file_scope.h), so a fuzzed reference ("data file:", a .pvd's
// file=) can never open anything outside it. Fixed files the references may name lie beside
// the input.
#pragma once

#include <string>

#include "absl/strings/string_view.h"
#include "common/io/file_scope.h"

namespace clearflow::fuzz {

class ScratchRoot {
 public:
  // Made on first use (a fresh folder under the temp directory, named by the process id so that
  // parallel fuzzers do not share one), removed at exit.
  static ScratchRoot& Get();

  const io::FileScope& scope() const { return scope_; }
  // Writes `bytes` to `name` in the root and returns its path.
  std::string Write(const std::string& name, absl::string_view bytes) const;

  // The fixed files: 96 bytes of float32 0..23 little-endian, raw ("data.raw") and gzip
  // ("data.raw.gz"), for detached NRRD headers; two 2x2x2 ascii .vti steps with a velocity
  // array ("step_0.vti", "step_1.vti"), for .pvd collections.
  static constexpr const char* kRawData = "data.raw";
  static constexpr const char* kGzipData = "data.raw.gz";

  ScratchRoot(const ScratchRoot&) = delete;
  ScratchRoot& operator=(const ScratchRoot&) = delete;
  ~ScratchRoot();

 private:
  ScratchRoot();
  std::string root_;
  io::FileScope scope_;
};

}  // namespace clearflow::fuzz
