// Huge-page arenas for the integral curves' output records: chunks kept mapped between requests
// and bump-allocated per thread (the page-fault reasoning of common/memory/large_vector.h).
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <new>
#include <vector>

#include "common/memory/large_vector.h"

namespace clearflow::integrate::internal {

using memory::kHugePage;
using memory::LargeVector;
using memory::PrefaultHuge;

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
