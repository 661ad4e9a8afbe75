// Output vectors that do not pay a page fault per 4 KiB page: the generic form of
// common/derived/large_buffer.h's LargeFloatBuffer (same reasoning, any trivially copyable T).
//
// A first touch of fresh anonymous memory costs ~15 us per 4 KiB page on the project machine,
// and glibc hands out large blocks as fresh mmaps. Asking for transparent huge pages before
// the first touch (THP "madvise" mode on Debian 12) cuts the faults 512-fold; touching one
// byte per page from all threads spreads the kernel's page clearing over the cores.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <new>
#include <vector>

namespace clearflow::integrate::internal {

inline constexpr uintptr_t kHugePage = uintptr_t{2} << 20;

// Hints huge pages for the 2 MiB-aligned interior of [data, data + bytes) and faults it in
// from `threads` threads (one byte per 4 KiB page, before anything else is stored there).
inline void PrefaultHuge(void* data, size_t bytes, int threads) {
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + kHugePage - 1) & ~(kHugePage - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(kHugePage - 1);
  if (end <= begin) return;
  madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // only a hint
  char* bytes_ptr = static_cast<char*>(data);
  const int64_t pages = int64_t(bytes / 4096);
#pragma omp parallel for schedule(static) num_threads(threads) if (pages >= 1024)
  for (int64_t p = 0; p < pages; ++p) bytes_ptr[p * 4096] = 0;
}

// A vector of n value-initialised T (zeros for arithmetic types), huge-page backed where the
// kernel allows it.
template <class T>
std::vector<T> LargeVector(size_t n, int threads) {
  std::vector<T> v;
  v.reserve(n);  // allocates without touching the pages
  PrefaultHuge(v.data(), n * sizeof(T), threads);
  v.resize(n);
  return v;
}

// Arena chunks (4 MiB, huge-page aligned) kept mapped and faulted in between computations,
// up to kMaxHeldBytes: a server tracing curve after curve then pays the kernel's page
// clearing once instead of per request (~25% of a 10k-streamline request's time otherwise).
class ChunkPool {
 public:
  static constexpr size_t kChunkBytes = size_t{4} << 20;
  static constexpr size_t kMaxHeldBytes = size_t{64} << 20;

  static ChunkPool& Get() {
    static ChunkPool pool;
    return pool;
  }
  ChunkPool(const ChunkPool&) = delete;
  ChunkPool& operator=(const ChunkPool&) = delete;
  ~ChunkPool() {
    for (void* c : free_) Free(c);
  }

  // A kChunkBytes chunk: a held one, or fresh with huge pages hinted (faulted in by its user).
  void* Take() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (!free_.empty()) {
        void* c = free_.back();
        free_.pop_back();
        return c;
      }
    }
    void* c = ::operator new(kChunkBytes, std::align_val_t(kHugePage));
    madvise(c, kChunkBytes, MADV_HUGEPAGE);  // only a hint
    return c;
  }
  // Keeps the chunk while fewer than kMaxHeldBytes are held, frees it otherwise.
  void Give(void* c) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if ((free_.size() + 1) * kChunkBytes <= kMaxHeldBytes) {
        free_.push_back(c);
        return;
      }
    }
    Free(c);
  }
  static void Free(void* c) { ::operator delete(c, std::align_val_t(kHugePage)); }

 private:
  ChunkPool() = default;
  std::mutex mu_;
  std::vector<void*> free_;
};

// Bump allocator of float records in huge-page chunks (from ChunkPool), one per thread:
// curves are copied here once at their final size, and nothing is freed before the arena
// goes.
class alignas(64) FloatArena {  // own cache line: one per thread, side by side
 public:
  FloatArena() = default;
  FloatArena(const FloatArena&) = delete;
  FloatArena& operator=(const FloatArena&) = delete;
  ~FloatArena() {
    for (size_t i = 0; i < chunks_.size(); ++i) {
      if (pooled_[i]) {
        ChunkPool::Get().Give(chunks_[i]);
      } else {
        ChunkPool::Free(chunks_[i]);
      }
    }
  }

  float* Allocate(size_t n) {
    if (n > capacity_ - used_) NewChunk(n);
    float* p = current_ + used_;
    used_ += n;
    return p;
  }

 private:
  static constexpr size_t kChunkFloats = ChunkPool::kChunkBytes / sizeof(float);

  void NewChunk(size_t n) {
    size_t bytes = ChunkPool::kChunkBytes;
    if (n <= kChunkFloats) {
      current_ = static_cast<float*>(ChunkPool::Get().Take());
      pooled_.push_back(true);
    } else {  // one very long curve: a chunk of its own, not pooled
      bytes = (n * sizeof(float) + kHugePage - 1) & ~(kHugePage - 1);
      current_ = static_cast<float*>(::operator new(bytes, std::align_val_t(kHugePage)));
      madvise(current_, bytes, MADV_HUGEPAGE);  // faulted in by its one owning thread
      pooled_.push_back(false);
    }
    chunks_.push_back(current_);
    capacity_ = bytes / sizeof(float);
    used_ = 0;
  }

  std::vector<float*> chunks_;
  std::vector<bool> pooled_;
  float* current_ = nullptr;
  size_t capacity_ = 0;
  size_t used_ = 0;
};

}  // namespace clearflow::integrate::internal
