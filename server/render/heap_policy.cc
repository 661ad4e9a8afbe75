#include "server/render/heap_policy.h"

#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace clearflow::render {

void KeepFreedHeapMapped() {
#if defined(__GLIBC__)
  static const bool done = [] {
    if (std::getenv("MALLOC_TRIM_THRESHOLD_") == nullptr && std::getenv("MALLOC_MMAP_THRESHOLD_") == nullptr &&
        std::getenv("GLIBC_TUNABLES") == nullptr) {
      mallopt(M_TRIM_THRESHOLD, 1 << 30);
      mallopt(M_MMAP_THRESHOLD, 32 << 20);
    }
    return true;
  }();
  (void)done;
#endif
}

}  // namespace clearflow::render
