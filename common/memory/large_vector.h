// Large output vectors that do not pay a page fault per 4 KiB page.
//
// On the project machine a first touch of fresh anonymous memory costs about 15 us per 4 KiB
// page (a 75 MB gradient array: ~280 ms of faults, 20x the computation), and glibc serves such
// sizes with a fresh mmap on every call. Asking for transparent huge pages before the first
// touch (THP is in "madvise" mode on Debian 12) cuts the faults 512-fold, and populating the
// pages from all threads spreads the kernel's page clearing over the cores before
// std::vector's (serial) value-initialisation runs over memory that is already mapped.
//
// The reserved storage is only *advised* (madvise MADV_HUGEPAGE, then MADV_POPULATE_WRITE,
// Linux 5.14+): the kernel maps and clears the pages, and no byte of the vector's storage is
// written before resize() constructs its elements. (The first version wrote one byte per page
// into reserved storage beyond size(), undefined behaviour that ASan's vector annotations
// report.) Where the kernel lacks MADV_POPULATE_WRITE the pages simply fault in during resize.
// Used by the derived fields and the integral curves.
#pragma once

#include <omp.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace clearflow::memory {

inline constexpr uintptr_t kHugePage = uintptr_t{2} << 20;

// Hints huge pages for the 2 MiB-aligned interior of [data, data + bytes) and has the kernel
// populate it from `threads` threads (0: OpenMP's default), each a contiguous share of whole
// huge pages. Reads and writes nothing in the range.
inline void PrefaultHuge(void* data, size_t bytes, int threads = 0) {
  if (threads <= 0) threads = omp_get_max_threads();
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + kHugePage - 1) & ~(kHugePage - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(kHugePage - 1);
  if (end <= begin) return;
  madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // only a hint
  const int64_t pages = int64_t((end - begin) / kHugePage);
  const int parts = int(std::clamp<int64_t>(pages, 1, threads));
#pragma omp parallel for schedule(static) num_threads(parts) if (parts > 1)
  for (int part = 0; part < parts; ++part) {
    const uintptr_t lo = begin + uintptr_t(pages * part / parts) * kHugePage;
    const uintptr_t hi = begin + uintptr_t(pages * (part + 1) / parts) * kHugePage;
    if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_POPULATE_WRITE);  // a hint too
  }
}

// A vector of n value-initialised T (zeros for arithmetic types), huge-page backed where the
// kernel allows it.
template <class T>
std::vector<T> LargeVector(size_t n, int threads = 0) {
  std::vector<T> v;
  v.reserve(n);  // allocates without touching the pages
  PrefaultHuge(v.data(), n * sizeof(T), threads);
  v.resize(n);
  return v;
}

}  // namespace clearflow::memory
