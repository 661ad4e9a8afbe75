#include "server/render/subpixel_cull.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <utility>

#include "server/render/run_parts.h"

namespace clearflow::render {
namespace {

constexpr uint32_t kKeep = 0xffffffffu;  // pixel[] marks (a pixel index is below width * height)
constexpr uint32_t kDrop = 0xfffffffeu;
// Triangles whose box holds up to (1 + kMaxExtra)^2 centres are tested centre by centre (dropped
// when they may cover none; in the hidden test, occluders and candidates): pixel[] then holds the
// box's first centre and may_cover[] one bit per centre of the box (bit j * 3 + i for the centre
// i right of and j above the first) that the triangle may cover. Larger ones are kept.
constexpr int kMaxExtra = 2;  // larger boxes: no more culled on the 1M isosurface
constexpr uint32_t kNoBound = 0x7f800000u;  // +inf as float bits: no occluder
constexpr float kBehind = -1e30f;  // window x of a vertex on or behind the eye plane
// A centre is surely covered when it lies this far (px) inside every edge: llvmpipe snaps vertices
// to 1/256 px, and our window coordinates may differ from its own in the last bits.
constexpr float kInsideMargin = 1.0f / 32;
// Depth margin: 16 steps of a 24-bit buffer, so that quantization cannot make a dropped fragment
// tie with the occluder's.
constexpr float kDepthMargin = 16.0f / 16777216.0f;

// ceil for v >= 0 without a libm call (std::ceil is one on the x86-64 baseline).
inline int CeilNonNegative(float v) {
  const int i = static_cast<int>(v);
  return i + (static_cast<float>(i) < v ? 1 : 0);
}

// The edge functions of a triangle relative to its first vertex (small numbers, so float keeps
// ~1e-6 px), oriented positive inside, and kInsideMargin times each edge's length: a point whose
// three functions exceed their margins lies that far inside (surely covered); one whose functions
// all exceed minus their margins may be covered (llvmpipe's snapped edges, and its fill rule for a
// centre on an edge); a point failing that is outside whatever the rasterizer rounds.
struct TriangleEdges {
  Eigen::Vector2f origin;
  std::array<Eigen::Vector3f, 3> edge;  // (A, B, C): the function at local (x, y) is A x + B y + C
  std::array<float, 3> margin;
  bool valid;                           // false for a triangle without area

  TriangleEdges(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) : origin(a.x(), a.y()) {
    const Eigen::Vector2f pa(0.0f, 0.0f), pb(b.x() - a.x(), b.y() - a.y()), pc(c.x() - a.x(), c.y() - a.y());
    const float area = pb.x() * pc.y() - pb.y() * pc.x();
    valid = area != 0.0f;
    const float s = area > 0.0f ? 1.0f : -1.0f;
    // Edge u -> v: s * ((v - u) x (q - u)).
    auto line = [s](const Eigen::Vector2f& u, const Eigen::Vector2f& v) {
      const float dx = v.x() - u.x(), dy = v.y() - u.y();
      return Eigen::Vector3f(-s * dy, s * dx, s * (dy * u.x() - dx * u.y()));
    };
    edge = {line(pa, pb), line(pb, pc), line(pc, pa)};
    margin = {kInsideMargin * pb.norm(), kInsideMargin * (pc - pb).norm(), kInsideMargin * pc.norm()};
  }
  // Bit 0: the point may be covered; bit 1: it surely is. Branch-free.
  unsigned Coverage(float x, float y) const {
    x -= origin.x();
    y -= origin.y();
    const float f0 = edge[0].x() * x + edge[0].y() * y + edge[0].z();
    const float f1 = edge[1].x() * x + edge[1].y() * y + edge[1].z();
    const float f2 = edge[2].x() * x + edge[2].y() * y + edge[2].z();
    const bool maybe = (f0 > -margin[0]) & (f1 > -margin[1]) & (f2 > -margin[2]);
    const bool surely = (f0 > margin[0]) & (f1 > margin[1]) & (f2 > margin[2]);
    return static_cast<unsigned>(maybe) | static_cast<unsigned>(surely) << 1;
  }
};

// Lowers `slot` to `value` if that is smaller. Relaxed loads and stores, no read-modify-write: two
// threads lowering the same slot at once may leave the larger of their values, which is still the
// far depth of a triangle that surely covers the centre, so still a valid (if looser) bound.
inline void LowerBound(uint32_t& slot, uint32_t value) {
  std::atomic_ref<uint32_t> a(slot);
  if (value < a.load(std::memory_order_relaxed)) a.store(value, std::memory_order_relaxed);
}

// Raw views of the pass's arrays, copied into each part (see KeepCoveringTriangles).
struct Pointers {
  const Eigen::Vector3f* window;
  const std::array<unsigned, 3>* triangles;
  uint32_t* pixel;
  uint16_t* may_cover;
  float* near_depth;
  uint32_t* bound;
};
struct Viewport {
  int width;
  float max_x, max_y;  // the last pixel centres, shifted to integers
};
constexpr float kSlack = 1.0f / 64;  // box widening: a centre on the box's edge counts as inside

// Sets pixel[t] for the triangles in [begin, end) and, if drop_hidden, for those tested centre by
// centre may_cover[t], near_depth[t] and the bound of the centres each surely covers.
void ClassifyTriangles(const Pointers p, const Viewport vp, const bool drop_hidden, const size_t begin,
                       const size_t end) {
  const Eigen::Vector3f* const __restrict wv = p.window;
  const std::array<unsigned, 3>* const __restrict tris = p.triangles;
  uint32_t* const __restrict pix = p.pixel;
  uint16_t* const __restrict may_cover = p.may_cover;
  float* const __restrict near_depth = p.near_depth;
  uint32_t* const bound = p.bound;  // shared between parts (LowerBound)
  const int width = vp.width;
  const float max_x = vp.max_x, max_y = vp.max_y;
  for (size_t t = begin; t < end; ++t) {
    const std::array<unsigned, 3> tri = tris[t];
    const Eigen::Vector3f a = wv[tri[0]], b = wv[tri[1]], c = wv[tri[2]];
    if (a.x() < -1e29f || b.x() < -1e29f || c.x() < -1e29f) {
      pix[t] = kKeep;
      continue;
    }
    const float lo_x = std::max(std::min(std::min(a.x(), b.x()), c.x()) - kSlack, 0.0f);
    const float hi_x = std::min(std::max(std::max(a.x(), b.x()), c.x()) + kSlack, max_x);
    const float lo_y = std::max(std::min(std::min(a.y(), b.y()), c.y()) - kSlack, 0.0f);
    const float hi_y = std::min(std::max(std::max(a.y(), b.y()), c.y()) + kSlack, max_y);
    // Some integer in [lo, hi] on both axes? lo >= 0 here, so truncation is floor; hi < lo
    // (also when hi < 0) leaves none.
    const int cx = CeilNonNegative(lo_x), cy = CeilNonNegative(lo_y);
    const bool covers = hi_x >= lo_x && hi_y >= lo_y && static_cast<int>(hi_x) >= cx && static_cast<int>(hi_y) >= cy;
    if (!covers) {
      pix[t] = kDrop;
      continue;
    }
    const int ex = static_cast<int>(hi_x) - cx, ey = static_cast<int>(hi_y) - cy;  // extra centres per axis
    const TriangleEdges edges(a, b, c);
    if (ex > kMaxExtra || ey > kMaxExtra || !edges.valid) {
      pix[t] = kKeep;
      continue;
    }
    unsigned may = 0, surely = 0;
    for (int j = 0; j <= ey; ++j) {
      for (int i = 0; i <= ex; ++i) {
        const unsigned cover = edges.Coverage(static_cast<float>(cx + i), static_cast<float>(cy + j));
        const int bit = j * 3 + i;
        may |= (cover & 1u) << bit;
        surely |= (cover >> 1) << bit;
      }
    }
    if (may == 0) {  // its box holds centres, but the triangle passes beside them all
      pix[t] = kDrop;
      continue;
    }
    const float z_near = std::min(std::min(a.z(), b.z()), c.z()), z_far = std::max(std::max(a.z(), b.z()), c.z());
    if (!drop_hidden || z_near < 0.0f || z_far > 1.0f) {
      pix[t] = kKeep;
      continue;
    }
    const uint32_t at = static_cast<uint32_t>(cy) * static_cast<uint32_t>(width) + static_cast<uint32_t>(cx);
    pix[t] = at;
    may_cover[t] = static_cast<uint16_t>(may);
    near_depth[t] = z_near;
    const uint32_t far_bits = std::bit_cast<uint32_t>(z_far);
    for (unsigned m = surely; m != 0; m &= m - 1) {
      const int bit = std::countr_zero(m);
      LowerBound(bound[at + static_cast<uint32_t>(bit / 3 * width + bit % 3)], far_bits);
    }
  }
}

// Writes to out the indices of the kept triangles in [begin, end), in order; returns their count
// times 3.
size_t CompactKept(const Pointers p, const int width, const size_t begin, const size_t end, unsigned* const out_idx) {
  const std::array<unsigned, 3>* const __restrict tris = p.triangles;
  const uint32_t* const __restrict pix = p.pixel;
  const uint16_t* const __restrict may_cover = p.may_cover;
  const float* const __restrict near_depth = p.near_depth;
  const uint32_t* const __restrict bound = p.bound;
  size_t out = 0;
  for (size_t t = begin; t < end; ++t) {
    const uint32_t at = pix[t];
    bool keep = at == kKeep;
    if (!keep && at != kDrop) {  // hidden only if behind the bound at every centre it may cover
      const float z = near_depth[t] - kDepthMargin;
      for (unsigned m = may_cover[t]; m != 0 && !keep; m &= m - 1) {
        const int bit = std::countr_zero(m);
        // A bound of +inf (no occluder) keeps the triangle.
        keep = !(z > std::bit_cast<float>(bound[at + static_cast<uint32_t>(bit / 3 * width + bit % 3)]));
      }
    }
    // Written unconditionally, kept by advancing `out` (the write position never passes the
    // triangle's own slot, so this never overwrites a kept triangle of the range).
    const std::array<unsigned, 3> tri = tris[t];
    out_idx[out] = tri[0];
    out_idx[out + 1] = tri[1];
    out_idx[out + 2] = tri[2];
    out += keep ? 3 : 0;
  }
  return out;
}

}  // namespace

size_t KeepCoveringTriangles(const Eigen::Matrix4f& view_proj, int width, int height,
                             const std::vector<Vec3f>& positions,
                             const std::vector<std::array<unsigned, 3>>& triangles, std::vector<unsigned>& kept,
                             CullScratch& scratch, bool drop_hidden, int threads) {
  constexpr size_t kMinParallel = 65536;  // fewer items: one thread
  auto parts_for = [threads](size_t n) { return threads > 0 ? (n >= kMinParallel ? threads : 1) : PartsFor(n, kMinParallel); };
  // The part-th of `parts` contiguous slices of [0, n).
  auto slice = [](size_t n, int part, int parts) {
    return std::pair{n * static_cast<size_t>(part) / static_cast<size_t>(parts),
                     n * static_cast<size_t>(part + 1) / static_cast<size_t>(parts)};
  };

  // Window coordinates shifted by -0.5, so that pixel centres sit on integers, and window depth.
  const size_t nv = positions.size();
  std::vector<Eigen::Vector3f>& win = scratch.window;
  win.resize(nv);
  const float hw = 0.5f * static_cast<float>(width), hh = 0.5f * static_cast<float>(height);
  const Eigen::Vector4f rx = view_proj.row(0), ry = view_proj.row(1), rz = view_proj.row(2), rw = view_proj.row(3);
  const int vertex_parts = parts_for(nv);
  RunParts(vertex_parts, [&](int part) {
    const auto [begin, end] = slice(nv, part, vertex_parts);
    for (size_t i = begin; i < end; ++i) {
      const Vec3f& p = positions[i];
      const float w = rw[0] * p.x() + rw[1] * p.y() + rw[2] * p.z() + rw[3];
      const float inv = w > 0.0f ? 1.0f / w : 0.0f;
      const float x = ((rx[0] * p.x() + rx[1] * p.y() + rx[2] * p.z() + rx[3]) * inv + 1.0f) * hw - 0.5f;
      const float y = ((ry[0] * p.x() + ry[1] * p.y() + ry[2] * p.z() + ry[3]) * inv + 1.0f) * hh - 0.5f;
      const float z = ((rz[0] * p.x() + rz[1] * p.y() + rz[2] * p.z() + rz[3]) * inv + 1.0f) * 0.5f;
      win[i] = w > 0.0f && std::isfinite(x) && std::isfinite(y) && std::isfinite(z) ? Eigen::Vector3f(x, y, z)
                                                                                     : Eigen::Vector3f(kBehind, 0, 0);
    }
  });
  const float max_x = static_cast<float>(width - 1), max_y = static_cast<float>(height - 1);
  const size_t nt = triangles.size();
  scratch.pixel.resize(nt);
  if (drop_hidden) {
    scratch.near_depth.resize(nt);
    scratch.may_cover.resize(nt);
    scratch.bound.assign(static_cast<size_t>(width) * static_cast<size_t>(height), kNoBound);
  }
  // The passes below run in functions of their own on copies of these pointers (the lambdas
  // capture by reference, and the compiler reloaded captured pointers after stores: ~4% of the pass).
  const Pointers ptr{win.data(), triangles.data(), scratch.pixel.data(), scratch.may_cover.data(),
                     scratch.near_depth.data(), scratch.bound.data()};
  const Viewport vp{width, max_x, max_y};
  // Classify every triangle: no centre it may cover (drop), a small box (its first centre and the
  // centres it may cover; an occluder of those it surely covers), or keep.
  const int parts = parts_for(nt);
  RunParts(parts, [&, ptr, vp, drop_hidden](int part) {
    const auto [begin, end] = slice(nt, part, parts);
    ClassifyTriangles(ptr, vp, drop_hidden, begin, end);
  });
  kept.resize(nt * 3);
  unsigned* const out_idx = kept.data();
  // Each part compacts its own contiguous range, then the ranges are moved together in order.
  std::vector<size_t> counts(static_cast<size_t>(parts), 0);
  RunParts(parts, [&, ptr, width](int part) {
    const auto [begin, end] = slice(nt, part, parts);
    counts[static_cast<size_t>(part)] = CompactKept(ptr, width, begin, end, out_idx + begin * 3);
  });
  size_t at = counts[0];
  for (int part = 1; part < parts; ++part) {
    const size_t from = slice(nt, part, parts).first * 3, n = counts[static_cast<size_t>(part)];
    if (from != at) {  // (at < from: a forward copy within the vector is safe)
      std::copy(kept.begin() + static_cast<std::ptrdiff_t>(from), kept.begin() + static_cast<std::ptrdiff_t>(from + n),
                kept.begin() + static_cast<std::ptrdiff_t>(at));
    }
    at += n;
  }
  kept.resize(at);
  return kept.size() / 3;
}

}  // namespace clearflow::render
