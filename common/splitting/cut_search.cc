#include "common/splitting/cut_search.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace clearflow::splitting {

const char* CutKindName(CutKind kind) {
  return kind == CutKind::kStreamline ? "streamline" : "timeline";
}
const char* CutArrayName(CutKind kind) {
  return kind == CutKind::kStreamline ? "q" : "time";
}

namespace {

struct Sums {
  std::vector<double> below, length, integral;
  explicit Sums(size_t k) : below(k, 0.0), length(k, 0.0), integral(k, 0.0) {}
};

// Area of {f < v} in a triangle of area `area` whose corner values are fa <= fb <= fc, for fa < v <
// fc: the corner at a (v <= fb) or all but the corner at c (v > fb) is a similar triangle scaled by
// the fraction of the way along both its edges.
double BelowArea(double area, double fa, double fb, double fc, double v) {
  if (v <= fb)
    return fb > fa ? area * (v - fa) * (v - fa) / ((fb - fa) * (fc - fa)) : 0.0;
  return area * (1.0 - (fc - v) * (fc - v) / ((fc - fa) * (fc - fb)));
}

}  // namespace

std::vector<CutCandidate> ScoreCuts(const SurfacePiece& piece, CutKind kind,
                                    const std::vector<double>& complexity,
                                    const std::vector<double>& values_in, int threads) {
  std::vector<size_t> order(values_in.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return values_in[a] < values_in[b]; });
  std::vector<double> v(order.size());
  for (size_t i = 0; i < order.size(); ++i)
    v[i] = values_in[order[i]];
  const size_t K = v.size();
  const std::vector<double>& f = piece.arrays[size_t(piece.Find(CutArrayName(kind)))].values;
  const int nt = threads > 0 ? threads : omp_get_max_threads();
  const int64_t nt_tri = int64_t(piece.triangles.size());
  std::vector<Sums> per_thread(size_t(nt), Sums(K + 1));
  std::vector<double> full_from(K + 1, 0.0);  // difference array of whole triangles below
#pragma omp parallel num_threads(nt)
  {
    Sums& s = per_thread[size_t(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (int64_t t = 0; t < nt_tri; ++t) {
      const auto& tri = piece.triangles[size_t(t)];
      int idx[3] = {0, 1, 2};
      std::sort(idx, idx + 3,
                [&](int a, int b) { return f[size_t(tri[size_t(a)])] < f[size_t(tri[size_t(b)])]; });
      const int64_t ia = tri[size_t(idx[0])], ib = tri[size_t(idx[1])], ic = tri[size_t(idx[2])];
      const double fa = f[size_t(ia)], fb = f[size_t(ib)], fc = f[size_t(ic)];
      const double area = TriangleArea(piece, size_t(t));
      // Candidates >= fc see the whole triangle below.
      const size_t whole = size_t(std::lower_bound(v.begin(), v.end(), fc) - v.begin());
      if (fc > fa) {
        s.below[whole] += area;  // accumulated as a difference array, prefix-summed below
      } else {
        // A triangle flat in f is below every candidate above its value.
        s.below[size_t(std::upper_bound(v.begin(), v.end(), fc) - v.begin())] += area;
        continue;
      }
      const size_t first = size_t(std::upper_bound(v.begin(), v.end(), fa) - v.begin());
      const Eigen::Vector3d &pa = piece.points[size_t(ia)], &pb = piece.points[size_t(ib)],
                            &pc = piece.points[size_t(ic)];
      const double ca = complexity[size_t(ia)], cb = complexity[size_t(ib)], cc = complexity[size_t(ic)];
      for (size_t k = first; k < whole; ++k) {
        const double x = v[k];  // fa < x < fc
        // The partial area goes to slot k alone: undo it from the prefix sum at k + 1.
        const double part = BelowArea(area, fa, fb, fc, x);
        s.below[k] += part;
        s.below[k + 1] -= part;
        const double sac = (x - fa) / (fc - fa);
        const Eigen::Vector3d p1 = pa + sac * (pc - pa);
        const double c1 = ca + sac * (cc - ca);
        Eigen::Vector3d p2;
        double c2;
        if (x < fb) {
          const double s2 = (x - fa) / (fb - fa);
          p2 = pa + s2 * (pb - pa);
          c2 = ca + s2 * (cb - ca);
        } else if (x > fb) {
          const double s2 = (x - fb) / (fc - fb);
          p2 = pb + s2 * (pc - pb);
          c2 = cb + s2 * (cc - cb);
        } else {
          p2 = pb;
          c2 = cb;
        }
        const double len = (p1 - p2).norm();
        s.length[k] += len;
        s.integral[k] += len * 0.5 * (c1 + c2);
      }
      // An edge lying on a candidate's iso-line (fa == fb == x < fc): counted by the triangle on
      // its upper side only, so an interior edge counts once.
      if (fa == fb && first > 0 && v[first - 1] == fa) {
        const size_t k = first - 1;
        const double len = (pa - pb).norm();
        s.length[k] += len;
        s.integral[k] += len * 0.5 * (ca + cb);
      }
    }
  }
  const double total = PieceArea(piece);
  std::vector<CutCandidate> out(K);
  double running = 0;
  for (size_t k = 0; k < K; ++k) {
    double below = 0, length = 0, integral = 0;
    for (const Sums& s : per_thread) {
      below += s.below[k];
      length += s.length[k];
      integral += s.integral[k];
    }
    running += below;
    CutCandidate& c = out[order[k]];
    c.kind = kind;
    c.value = v[k];
    c.area_below = std::clamp(running, 0.0, total);
    c.area_above = total - c.area_below;
    c.length = length;
    c.mean_complexity = length > 0 ? integral / length : 0.0;
    const double small = std::min(c.area_below, c.area_above), large = std::max(c.area_below, c.area_above);
    c.area_ratio = large > 0 ? small / large : 0.0;
    c.score = length > 0 ? c.mean_complexity * c.area_ratio : 0.0;
  }
  return out;
}

namespace {

// True when a beats b: a higher score, ties to the streamline, then the smaller value.
bool Better(const CutCandidate& a, const CutCandidate& b) {
  const double tol = 1e-12 * std::max(std::abs(a.score), std::abs(b.score));
  if (a.score > b.score + tol)
    return true;
  if (b.score > a.score + tol)
    return false;
  if (a.kind != b.kind)
    return a.kind == CutKind::kStreamline;
  return a.value < b.value;
}

}  // namespace

CutSearch FindBestCut(const SurfacePiece& piece, const std::vector<double>& complexity, bool streamlines,
                      bool timelines, int candidates, int threads) {
  CutSearch out;
  bool have = false;
  for (CutKind kind : {CutKind::kStreamline, CutKind::kTimeline}) {
    if ((kind == CutKind::kStreamline && !streamlines) || (kind == CutKind::kTimeline && !timelines))
      continue;
    const std::vector<double>& f = piece.arrays[size_t(piece.Find(CutArrayName(kind)))].values;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (const auto& tri : piece.triangles)
      for (int64_t p : tri) {
        lo = std::min(lo, f[size_t(p)]);
        hi = std::max(hi, f[size_t(p)]);
      }
    if (!(hi > lo))
      continue;  // constant: no iso-line separates anything
    double spacing = (hi - lo) / candidates;
    std::vector<double> values;
    for (int i = 0; i < candidates; ++i)
      values.push_back(lo + (i + 0.5) * spacing);
    CutCandidate best;
    bool kind_have = false;
    for (int round = 0; round < 3; ++round) {
      for (const CutCandidate& c : ScoreCuts(piece, kind, complexity, values, threads)) {
        ++out.candidates_scored;
        if (!kind_have || Better(c, best)) {
          best = c;
          kind_have = true;
        }
      }
      // The next round: 16 values over [best - spacing, best + spacing], inside the range.
      values.clear();
      for (int i = 0; i < 16; ++i) {
        const double x = best.value + spacing * (-1.0 + (i + 0.5) / 8.0);
        if (x > lo && x < hi)
          values.push_back(x);
      }
      spacing /= 8.0;
      if (values.empty())
        break;
    }
    if (kind_have && (!have || Better(best, out.best))) {
      out.best = best;
      have = true;
    }
  }
  if (!have)
    out.best = CutCandidate{};
  return out;
}

}  // namespace clearflow::splitting
