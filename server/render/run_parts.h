// Runs a few parts of a job on threads of their own and waits for them. GL-free.
//
// Why not OpenMP here: a libgomp team's threads spin for a while after each parallel region
// (GOMP_SPINCOUNT, 300,000 rounds unless OMP_WAIT_POLICY is set before the process starts), and
// the renderer's CPU passes (sub-pixel culling, PNG bands) run right before llvmpipe's own threads
// or the next frame need the cores; in the server the render thread and each stream's thread
// even own separate teams. With OMP_WAIT_POLICY=passive the server's render of the 146k-triangle
// contour took 27-34 ms against 32-39 ms by default (3 interleaved runs, 2 cores, 2026-12-16).
// Threads created per call and joined cost ~20-50 us each and leave nothing spinning, without an
// environment variable; a direct A/B of this switch stayed within this VM's noise.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace clearflow::render {

// How many parts a CPU pass over `n` items should use: up to the hardware threads (at most
// `max_parts`), one when n is below `min_n`.
inline int PartsFor(size_t n, size_t min_n, int max_parts = 8) {
  if (n < min_n) return 1;
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::clamp(hw, 1, max_parts);
}

// Calls fn(part) for every part in [0, parts): part 0 on the calling thread, the others on fresh
// threads, and returns when all have returned. fn must not throw.
template <class Fn>
void RunParts(int parts, Fn&& fn) {
  std::vector<std::thread> threads;
  threads.reserve(static_cast<size_t>(std::max(0, parts - 1)));
  for (int p = 1; p < parts; ++p) threads.emplace_back([&fn, p] { fn(p); });
  fn(0);
  for (std::thread& t : threads) t.join();
}

}  // namespace clearflow::render
