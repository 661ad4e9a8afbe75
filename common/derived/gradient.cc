#include "common/derived/gradient.h"

#include "common/memory/large_vector.h"

namespace clearflow::derived {
namespace {

struct Layout {
  int64_t n[3];       // points per axis
  int64_t stride[3];  // point index stride per axis
  double inv_h[3];    // 1 / spacing
  const float* u;     // 3 floats per point
  const uint8_t* valid;  // null = all valid
  bool Valid(int64_t p) const { return valid == nullptr || valid[p] != 0; }
};

// One point, any position, any mask: picks the stencil per axis as documented in gradient.h.
// Used on the faces, the row ends and next to invalid points; the inside goes through Row.
void PointGradient(const Layout& g, int64_t p, const int64_t idx[3], float* out) {
  if (!g.Valid(p)) {
    for (int c = 0; c < 9; ++c) out[c] = 0.0f;
    return;
  }
  for (int a = 0; a < 3; ++a) {
    const int64_t i = idx[a], n = g.n[a], s = g.stride[a];
    const double ih = g.inv_h[a];
    int64_t off[3] = {0, 0, 0};
    double w[3] = {0, 0, 0};
    int terms = 0;
    const bool has_m1 = i >= 1 && g.Valid(p - s), has_p1 = i + 1 < n && g.Valid(p + s);
    if (has_m1 && has_p1) {
      off[0] = -s, w[0] = -0.5 * ih, off[1] = s, w[1] = 0.5 * ih, terms = 2;
    } else if (has_p1 && i + 2 < n && g.Valid(p + 2 * s)) {
      off[0] = 0, w[0] = -1.5 * ih, off[1] = s, w[1] = 2 * ih, off[2] = 2 * s, w[2] = -0.5 * ih;
      terms = 3;
    } else if (has_m1 && i >= 2 && g.Valid(p - 2 * s)) {
      off[0] = 0, w[0] = 1.5 * ih, off[1] = -s, w[1] = -2 * ih, off[2] = -2 * s, w[2] = 0.5 * ih;
      terms = 3;
    } else if (has_p1) {
      off[0] = 0, w[0] = -ih, off[1] = s, w[1] = ih, terms = 2;
    } else if (has_m1) {
      off[0] = 0, w[0] = ih, off[1] = -s, w[1] = -ih, terms = 2;
    }
    for (int c = 0; c < 3; ++c) {
      double d = 0.0;
      for (int t = 0; t < terms; ++t) d += w[t] * double(g.u[3 * (p + off[t]) + c]);
      out[3 * c + a] = float(d);
    }
  }
}

// Central differences for points 1 .. nx-2 of the row starting at point p0, whose y and z
// neighbours all exist (an axis of one point contributes 0). Flat over the row's 3 nx floats:
// element m = 3 i + c, and J(c, a) of point i lands at 9 i + 3 c + a = 3 m + a.
// The stride-3 stores vectorize only with AVX2's permutes, hence a second clone chosen at
// load time where the CPU has AVX2 (no FMA: the results are the same bits either way).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void Row(const Layout& g, int64_t p0, float* __restrict out) {
  const int64_t nx = g.n[0];
  const float* __restrict c = g.u + 3 * p0;
  const int64_t sy = g.n[1] > 1 ? 3 * g.stride[1] : 0, sz = g.n[2] > 1 ? 3 * g.stride[2] : 0;
  const float* __restrict ym = c - sy;
  const float* __restrict yp = c + sy;
  const float* __restrict zm = c - sz;
  const float* __restrict zp = c + sz;
  const float hx = float(0.5 * g.inv_h[0]);
  const float hy = g.n[1] > 1 ? float(0.5 * g.inv_h[1]) : 0.0f;
  const float hz = g.n[2] > 1 ? float(0.5 * g.inv_h[2]) : 0.0f;
  float* __restrict o = out + 9 * p0;
  const int64_t end = 3 * (nx - 1);
  for (int64_t m = 3; m < end; ++m) {
    o[3 * m] = (c[m + 3] - c[m - 3]) * hx;
    o[3 * m + 1] = (yp[m] - ym[m]) * hy;
    o[3 * m + 2] = (zp[m] - zm[m]) * hz;
  }
}

}  // namespace

std::vector<float> ComputeVelocityGradient(const field::UniformGrid& grid,
                                           const field::PointArray& velocity,
                                           const std::vector<uint8_t>& valid) {
  const math::Index3 dims = grid.Dims();
  const int64_t nx = dims.x(), ny = dims.y(), nz = dims.z();
  const int64_t num_points = nx * ny * nz;
  if (velocity.kind != field::ArrayKind::kVector || velocity.NumTuples() != num_points ||
      (!valid.empty() && int64_t(valid.size()) != num_points))
    return {};  // callers validate; never read out of bounds
  std::vector<float> out = memory::LargeVector<float>(size_t(num_points) * 9);
  Layout g{{nx, ny, nz},
           {1, nx, nx * ny},
           {1.0 / grid.spacing.x(), 1.0 / grid.spacing.y(), 1.0 / grid.spacing.z()},
           velocity.values.data(),
           valid.empty() ? nullptr : valid.data()};

  // Rows (j, k) whose points are all valid: a fast row needs its own and its 4 y/z
  // neighbour rows fully valid to skip the per-point mask check.
  const int64_t num_rows = ny * nz;
  std::vector<uint8_t> row_valid;
  if (g.valid) {
    row_valid.resize(size_t(num_rows));
#pragma omp parallel for schedule(static)
    for (int64_t r = 0; r < num_rows; ++r) {
      uint8_t all = 1;
      for (int64_t i = 0; i < nx; ++i) all &= g.valid[r * nx + i] != 0;
      row_valid[r] = all;
    }
  }

  float* o = out.data();
#pragma omp parallel for schedule(static)
  for (int64_t r = 0; r < num_rows; ++r) {
    const int64_t j = r % ny, k = r / ny;
    const int64_t p0 = r * nx;
    const bool inside = nx >= 3 && (ny == 1 || (j > 0 && j < ny - 1)) &&
                        (nz == 1 || (k > 0 && k < nz - 1));
    int64_t idx[3] = {0, j, k};
    if (!inside) {
      for (int64_t i = 0; i < nx; ++i) {
        idx[0] = i;
        PointGradient(g, p0 + i, idx, o + 9 * (p0 + i));
      }
      continue;
    }
    Row(g, p0, o);
    for (int64_t i : {int64_t{0}, nx - 1}) {
      idx[0] = i;
      PointGradient(g, p0 + i, idx, o + 9 * (p0 + i));
    }
    if (!g.valid) continue;
    const bool rows_ok = row_valid[r] && (ny == 1 || (row_valid[r - 1] && row_valid[r + 1])) &&
                         (nz == 1 || (row_valid[r - ny] && row_valid[r + ny]));
    if (rows_ok) continue;
    // Redo the points whose central stencil touches an invalid point (or that are invalid).
    const int64_t sy = ny > 1 ? nx : 0, sz = nz > 1 ? nx * ny : 0;
    for (int64_t i = 1; i < nx - 1; ++i) {
      const int64_t p = p0 + i;
      const bool clean = g.valid[p] && g.valid[p - 1] && g.valid[p + 1] && g.valid[p - sy] &&
                         g.valid[p + sy] && g.valid[p - sz] && g.valid[p + sz];
      if (clean) continue;
      idx[0] = i;
      PointGradient(g, p, idx, o + 9 * p);
    }
  }
  return out;
}

}  // namespace clearflow::derived
