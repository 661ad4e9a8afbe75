// LargeVector: n value-initialised elements, and nothing written into the vector's storage
// before its elements exist. Under CLEARFLOW_SANITIZE=address this file is compiled with
// _GLIBCXX_SANITIZE_VECTOR, so ASan poisons a vector's capacity beyond size(): a store into
// reserved storage (what the first LargeVector did to fault its pages in) halts the test.
#include "common/memory/large_vector.h"

#include <cstdint>

#include "gtest/gtest.h"

namespace clearflow::memory {
namespace {

TEST(LargeVector, HugeSizesAreZeroInitialisedAndWritable) {
  for (const size_t n : {size_t{0}, size_t{1}, size_t{1000}, size_t{3} << 20, (size_t{5} << 20) + 7}) {
    std::vector<float> v = LargeVector<float>(n, 2);
    ASSERT_EQ(v.size(), n);
    size_t nonzero = 0;
    for (float x : v) nonzero += x != 0.0f;
    EXPECT_EQ(nonzero, 0u) << n;
    for (size_t i = 0; i < n; i += 4093) v[i] = float(i);
    for (size_t i = 0; i < n; i += 4093) EXPECT_EQ(v[i], float(i));
  }
}

TEST(LargeVector, StructElementsAreValueInitialised) {
  struct Triple {
    int64_t a, b, c;
  };
  const std::vector<Triple> v = LargeVector<Triple>(size_t{1} << 18, 2);
  int64_t sum = 0;
  for (const Triple& t : v) sum += t.a + t.b + t.c;
  EXPECT_EQ(sum, 0);
}

TEST(PrefaultHuge, LeavesTheBytesAsTheyWere) {
  // Advising a range never changes what it holds (MADV_POPULATE_WRITE maps pages, it does not
  // write them): a buffer filled with a pattern keeps it.
  const size_t bytes = size_t{8} << 20;
  std::vector<uint8_t> buffer(bytes);
  for (size_t i = 0; i < bytes; ++i) buffer[i] = uint8_t(i * 7 + 3);
  PrefaultHuge(buffer.data(), bytes, 2);
  size_t changed = 0;
  for (size_t i = 0; i < bytes; ++i) changed += buffer[i] != uint8_t(i * 7 + 3);
  EXPECT_EQ(changed, 0u);
}

}  // namespace
}  // namespace clearflow::memory
