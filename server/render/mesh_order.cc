#include "server/render/mesh_order.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>

namespace clearflow::render {
namespace {

// Spreads the low 8 bits of v to every third bit (bit i -> bit 3 i).
std::uint32_t Spread3(std::uint32_t v) {
  v &= 0xffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

}  // namespace

LocalityOrder OrderForLocality(const std::vector<Vec3f>& positions,
                               const std::vector<std::array<unsigned, 3>>& triangles) {
  const size_t nv = positions.size(), nt = triangles.size();
  LocalityOrder out;
  if (nt == 0 || nv == 0) return out;
  Vec3f lo = positions[0], hi = positions[0];
  for (const Vec3f& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3f extent = hi - lo;
  Vec3f scale;
  for (int a = 0; a < 3; ++a) scale[a] = extent[a] > 0 ? 255.0f / extent[a] : 0.0f;
  // (24-bit Morton key << 32) | triangle index, sorted by the key with a 3-pass LSD radix sort of
  // 8-bit digits (256 buckets keep the scatter friendly to caches and TLB).
  // Buffers without value-initialization: every element is written before it is read (fresh pages
  // are costly enough here without an extra memset pass).
  std::unique_ptr<std::uint64_t[]> keys(new std::uint64_t[nt]), tmp(new std::uint64_t[nt]);
  for (size_t t = 0; t < nt; ++t) {
    const std::array<unsigned, 3>& tri = triangles[t];
    const Vec3f c = (positions[tri[0]] + positions[tri[1]] + positions[tri[2]]) * (1.0f / 3.0f);
    std::uint32_t code = 0;
    for (int a = 0; a < 3; ++a) {
      const float q = std::clamp((c[a] - lo[a]) * scale[a], 0.0f, 255.0f);
      code |= Spread3(static_cast<std::uint32_t>(q)) << a;
    }
    keys[t] = (static_cast<std::uint64_t>(code) << 32) | t;
  }
  for (int pass = 0; pass < 3; ++pass) {
    const int shift = 32 + 8 * pass;
    std::array<size_t, 257> start{};
    for (size_t i = 0; i < nt; ++i) ++start[((keys[i] >> shift) & 0xffu) + 1];
    for (size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
    for (size_t i = 0; i < nt; ++i) tmp[start[(keys[i] >> shift) & 0xffu]++] = keys[i];
    keys.swap(tmp);
  }
  tmp.reset();
  constexpr unsigned kUnused = std::numeric_limits<unsigned>::max();
  std::vector<unsigned> new_of_old(nv, kUnused);
  out.old_of_new.resize(nv);
  out.triangles.resize(nt);
  unsigned next = 0;
  for (size_t i = 0; i < nt; ++i) {
    const std::array<unsigned, 3>& tri = triangles[keys[i] & 0xffffffffu];
    for (size_t k = 0; k < 3; ++k) {
      unsigned& id = new_of_old[tri[k]];
      if (id == kUnused) {
        out.old_of_new[next] = tri[k];
        id = next++;
      }
      out.triangles[i][k] = id;
    }
  }
  for (size_t v = 0; v < nv; ++v) {
    if (new_of_old[v] == kUnused) out.old_of_new[next++] = static_cast<unsigned>(v);
  }
  return out;
}

double SimulatedVertexFetchesPerTriangle(const std::vector<std::array<unsigned, 3>>& triangles, size_t chunk,
                                         size_t slots) {
  if (triangles.empty() || chunk == 0 || slots == 0) return 0;
  const size_t n = triangles.size() * 3;
  std::vector<std::int64_t> cache(slots);
  size_t fetches = 0;
  for (size_t begin = 0; begin < n; begin += chunk) {
    std::fill(cache.begin(), cache.end(), -1);
    for (size_t i = begin; i < std::min(n, begin + chunk); ++i) {
      const unsigned v = triangles[i / 3][i % 3];
      std::int64_t& slot = cache[v % slots];
      if (slot != static_cast<std::int64_t>(v)) {
        slot = v;
        ++fetches;
      }
    }
  }
  return static_cast<double>(fetches) / static_cast<double>(triangles.size());
}

}  // namespace clearflow::render
