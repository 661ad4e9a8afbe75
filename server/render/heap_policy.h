// Process-wide glibc heap policy for a process that renders with llvmpipe (the server, the render
// bench). A policy of the process, not of the renderer library: main() opts in, before rendering.
#pragma once

namespace clearflow::render {

// llvmpipe bins every triangle of a frame into 64 KB scene blocks that it mallocs during setup and
// frees after rasterization: for a 1M-triangle frame that is ~100+ MB, which glibc returns to the
// kernel at the end of every frame (heap-top trim) and faults in again, page by page, in the next one
// (measured: 13-18% of the frame in the page-fault handler; 4b went 4.4 -> 6.4 fps under load).
// Keeping up to 1 GiB of freed heap mapped removes that: the next frame reuses the pages. Setting
// the trim threshold freezes glibc's adaptive mmap threshold at 128 KB, so every frame's 3 MB
// read-back buffer (and llvmpipe's larger temporaries) would be a fresh mmap, faulted in page by page
// (11 ms of fixed cost per 1024x768 frame); 32 MiB is the value glibc's adaptation tops out at
// (DEFAULT_MMAP_THRESHOLD_MAX), which brings the fixed cost to ~1-2 ms.
// Process-wide and set once; an operator's MALLOC_*_ / GLIBC_TUNABLES settings win.
void KeepFreedHeapMapped();

}  // namespace clearflow::render
