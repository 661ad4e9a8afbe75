#include "server/render/subpixel_cull.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace clearflow::render {
namespace {

// ceil for v >= 0 without a libm call (std::ceil is one on the x86-64 baseline).
inline int CeilNonNegative(float v) {
  const int i = static_cast<int>(v);
  return i + (static_cast<float>(i) < v ? 1 : 0);
}

}  // namespace

size_t KeepCoveringTriangles(const Eigen::Matrix4f& view_proj, int width, int height,
                             const std::vector<Vec3f>& positions,
                             const std::vector<std::array<unsigned, 3>>& triangles, std::vector<unsigned>& kept,
                             int threads) {
  if (threads <= 0) threads = omp_get_max_threads();
  // Window coordinates shifted by -0.5, so that pixel centres sit on integers, as (x, y) pairs;
  // x = -1e30 marks a vertex on or behind the eye plane (its triangles are kept).
  const size_t nv = positions.size();
  std::vector<Eigen::Vector2f> win(nv);
  const float hw = 0.5f * static_cast<float>(width), hh = 0.5f * static_cast<float>(height);
  const Eigen::Vector4f rx = view_proj.row(0), ry = view_proj.row(1), rw = view_proj.row(3);
#pragma omp parallel for schedule(static) num_threads(threads) if (nv >= 65536)
  for (size_t i = 0; i < nv; ++i) {
    const Vec3f& p = positions[i];
    const float w = rw[0] * p.x() + rw[1] * p.y() + rw[2] * p.z() + rw[3];
    const float inv = w > 0.0f ? 1.0f / w : 0.0f;
    const float x = ((rx[0] * p.x() + rx[1] * p.y() + rx[2] * p.z() + rx[3]) * inv + 1.0f) * hw - 0.5f;
    const float y = ((ry[0] * p.x() + ry[1] * p.y() + ry[2] * p.z() + ry[3]) * inv + 1.0f) * hh - 0.5f;
    win[i] = w > 0.0f && std::isfinite(x) && std::isfinite(y) ? Eigen::Vector2f(x, y) : Eigen::Vector2f(-1e30f, 0.0f);
  }
  constexpr float kSlack = 1.0f / 64;
  const float max_x = static_cast<float>(width - 1), max_y = static_cast<float>(height - 1);
  const size_t nt = triangles.size();
  kept.resize(nt * 3);
  // Each thread compacts its own contiguous range, then the ranges are moved together in order.
  std::vector<size_t> counts(static_cast<size_t>(threads) + 1, 0);
#pragma omp parallel num_threads(threads) if (nt >= 65536)
  {
    const size_t team = static_cast<size_t>(omp_get_num_threads()), me = static_cast<size_t>(omp_get_thread_num());
    const size_t begin = nt * me / team, end = nt * (me + 1) / team;
    size_t out = begin * 3;
    for (size_t t = begin; t < end; ++t) {
      const auto& tri = triangles[t];
      const Eigen::Vector2f& a = win[tri[0]];
      const Eigen::Vector2f& b = win[tri[1]];
      const Eigen::Vector2f& c = win[tri[2]];
      const float lo_x = std::max(std::min(std::min(a.x(), b.x()), c.x()) - kSlack, 0.0f);
      const float hi_x = std::min(std::max(std::max(a.x(), b.x()), c.x()) + kSlack, max_x);
      const float lo_y = std::max(std::min(std::min(a.y(), b.y()), c.y()) - kSlack, 0.0f);
      const float hi_y = std::min(std::max(std::max(a.y(), b.y()), c.y()) + kSlack, max_y);
      // Some integer in [lo, hi] on both axes? lo >= 0 here, so truncation is floor; hi < lo
      // (also when hi < 0) leaves none. Written unconditionally, kept by advancing `out`
      // (t * 3 >= out, so this never overwrites a kept triangle of the range).
      const bool behind = a.x() < -1e29f || b.x() < -1e29f || c.x() < -1e29f;
      const bool covers = hi_x >= lo_x && hi_y >= lo_y && static_cast<int>(hi_x) >= CeilNonNegative(lo_x) &&
                          static_cast<int>(hi_y) >= CeilNonNegative(lo_y);
      kept[out] = tri[0];
      kept[out + 1] = tri[1];
      kept[out + 2] = tri[2];
      out += behind || covers ? 3 : 0;
    }
    counts[me + 1] = out - begin * 3;
#pragma omp barrier
#pragma omp single
    {
      size_t at = counts[1];
      for (size_t k = 1; k < team; ++k) {
        const size_t from = nt * k / team * 3;
        std::copy(kept.begin() + static_cast<std::ptrdiff_t>(from),
                  kept.begin() + static_cast<std::ptrdiff_t>(from + counts[k + 1]),
                  kept.begin() + static_cast<std::ptrdiff_t>(at));
        at += counts[k + 1];
      }
      kept.resize(at);
    }
  }
  return kept.size() / 3;
}

}  // namespace clearflow::render
