// The libFuzzer entry of one target: CLEARFLOW_FUZZ_ENTRY (set per binary by CMake) is one of
// fuzz_inputs.h's functions. A crash, sanitizer report, hang or oversized allocation is
// libFuzzer's to catch; an unclean status (IsCleanStatus) aborts here so it is caught too.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tests/fuzz/fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const absl::Status status = clearflow::fuzz::CLEARFLOW_FUZZ_ENTRY(
      absl::string_view(reinterpret_cast<const char*>(data), size));
  if (!clearflow::fuzz::IsCleanStatus(status)) {
    std::fprintf(stderr, "unclean status: %s\n", std::string(status.ToString()).c_str());
    std::abort();
  }
  return 0;
}
