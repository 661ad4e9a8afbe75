#include "common/seeding/hausdorff.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"

namespace clearflow::seeding {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Points are scanned in blocks of this many (one SIMD min per block); curves are padded to it with
// points at +infinity, whose squared distance is +infinity and so never a minimum.
constexpr int64_t kBlock = 8;
// The fixed seed of the per-curve scan orders (the result does not depend on it, only the time).
constexpr uint64_t kOrderSeed = 0x5eed'4a05'd0ff'2015;

// The one squared distance every path uses: the same expression on the same two points gives the
// same double whichever curve is "a" (fl(q - p) = -fl(p - q)), which is what makes the fast matrix
// bitwise equal to the brute force. The library is built with -ffp-contract=off so that no FMA
// contraction can round one call site differently from another.
inline double SquaredDistance(double px, double py, double pz, double qx, double qy, double qz) {
  const double dx = qx - px, dy = qy - py, dz = qz - pz;
  return dx * dx + dy * dy + dz * dz;
}

// splitmix64: a tiny, fully specified generator, so the scan orders are the same on every
// platform (std::shuffle's algorithm is not specified).
uint64_t SplitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// How many points of a curve are visited in random order before the rest go in curve order.
constexpr int64_t kSample = 16;

// The curves as structure-of-arrays coordinates in curve order, each curve padded to a multiple of
// kBlock, with its bounding box and a fixed pseudo-random sample of its points.
struct PackedCurves {
  std::vector<double> x, y, z;
  std::vector<int64_t> start;  // of curve i in x, y, z
  std::vector<int64_t> count;  // real points of curve i (the padding follows them)
  std::vector<Eigen::Vector3d> box_lo, box_hi;
  std::vector<int64_t> sample;  // kSample point indices per curve (repeats when it is shorter)
  // The bounding box of each block's real points, by block (start[i] / kBlock is curve i's first).
  std::vector<double> lo_x, lo_y, lo_z, hi_x, hi_y, hi_z;
  int64_t Padded(int64_t i) const { return (count[i] + kBlock - 1) / kBlock * kBlock; }
};

PackedCurves Pack(const CurveSet& curves) {
  PackedCurves p;
  const int64_t n = curves.size();
  p.start.resize(n);
  p.count.resize(n);
  p.box_lo.resize(n);
  p.box_hi.resize(n);
  p.sample.resize(n * kSample);
  int64_t total = 0;
  for (int64_t i = 0; i < n; ++i) {
    p.start[i] = total;
    p.count[i] = curves.offsets[i + 1] - curves.offsets[i];
    total += p.Padded(i);
  }
  p.x.assign(total, kInf);
  p.y.assign(total, kInf);
  p.z.assign(total, kInf);
  for (std::vector<double>* v : {&p.lo_x, &p.lo_y, &p.lo_z, &p.hi_x, &p.hi_y, &p.hi_z})
    v->assign(total / kBlock, 0.0);
  std::vector<int64_t> order;
  for (int64_t i = 0; i < n; ++i) {
    const std::span<const Eigen::Vector3d> c = curves.Curve(i);
    const int64_t m = int64_t(c.size());
    Eigen::Vector3d lo = c[0], hi = c[0];
    for (int64_t k = 0; k < m; ++k) {
      p.x[p.start[i] + k] = c[k].x();
      p.y[p.start[i] + k] = c[k].y();
      p.z[p.start[i] + k] = c[k].z();
      lo = lo.cwiseMin(c[k]);
      hi = hi.cwiseMax(c[k]);
    }
    p.box_lo[i] = lo;
    p.box_hi[i] = hi;
    for (int64_t k = 0; k < m; k += kBlock) {
      Eigen::Vector3d blo = c[k], bhi = c[k];
      for (int64_t l = k; l < std::min(m, k + kBlock); ++l) {
        blo = blo.cwiseMin(c[l]);
        bhi = bhi.cwiseMax(c[l]);
      }
      const int64_t blk = (p.start[i] + k) / kBlock;
      p.lo_x[blk] = blo.x(), p.lo_y[blk] = blo.y(), p.lo_z[blk] = blo.z();
      p.hi_x[blk] = bhi.x(), p.hi_y[blk] = bhi.y(), p.hi_z[blk] = bhi.z();
    }
    // The first kSample draws of a Fisher-Yates shuffle.
    order.resize(size_t(m));
    for (int64_t k = 0; k < m; ++k) order[k] = k;
    uint64_t state = kOrderSeed ^ (uint64_t(i) * 0x2545f4914f6cdd1dull);
    for (int64_t k = 0; k < kSample; ++k) {
      if (k < m) std::swap(order[k], order[k + int64_t(SplitMix64(state) % uint64_t(m - k))]);
      p.sample[i * kSample + k] = order[k % m];
    }
  }
  return p;
}

// Squared distance from p to the box [lo, hi] (0 inside). It is a lower bound of SquaredDistance
// from p to every point in the box, in floating point too, not just in exact arithmetic: each gap
// is fl(lo - p) <= fl(q - p) (or the mirror) for the very coordinates q the box was taken from,
// since rounding is monotone, and the squares and the sums in the same order keep <= (no FMA).
inline double SquaredDistanceToBox(double px, double py, double pz, double lox, double loy,
                                   double loz, double hix, double hiy, double hiz) {
  const double gx = std::max({lox - px, px - hix, 0.0});
  const double gy = std::max({loy - py, py - hiy, 0.0});
  const double gz = std::max({loz - pz, pz - hiz, 0.0});
  return gx * gx + gy * gy + gz * gz;
}

// The minimum squared distance from (px, py, pz) to the points of block `blk` of curve b.
inline double BlockMin(const double* bx, const double* by, const double* bz, int64_t blk, double px,
                       double py, double pz) {
  double block_min = kInf;
#pragma omp simd reduction(min : block_min)
  for (int64_t k = blk * kBlock; k < (blk + 1) * kBlock; ++k) {
    const double d = SquaredDistance(px, py, pz, bx[k], by[k], bz[k]);
    block_min = d < block_min ? d : block_min;
  }
  return block_min;
}

// Squared distance from q to the farthest corner of the box [lo, hi]: an upper bound of
// SquaredDistance from q to every point in the box, in floating point too (for each coordinate p
// between lo and hi, |fl(p - q)| <= max(|fl(lo - q)|, |fl(hi - q)|) since rounding is monotone).
inline double FarthestSquaredDistanceInBox(double qx, double qy, double qz, double lox, double loy,
                                           double loz, double hix, double hiy, double hiz) {
  const double fx = std::max(std::abs(lox - qx), std::abs(hix - qx));
  const double fy = std::max(std::abs(loy - qy), std::abs(hiy - qy));
  const double fz = std::max(std::abs(loz - qz), std::abs(hiz - qz));
  return fx * fx + fy * fy + fz * fz;
}

// The first point of block `blk` closer than the threshold (the block's minimum is below it).
int64_t FirstBelow(const double* bx, const double* by, const double* bz, int64_t blk, double px,
                   double py, double pz, double threshold) {
  for (int64_t k = blk * kBlock; k < (blk + 1) * kBlock; ++k)
    if (SquaredDistance(px, py, pz, bx[k], by[k], bz[k]) < threshold) return k;
  return blk * kBlock;
}

// The minimum squared distance from (px, py, pz) to curve b. It stops as soon as the minimum so far
// is below `threshold` (the early break), sets *near to the point that broke and returns the
// partial minimum, which is still below the threshold. Otherwise every point is accounted for and
// it returns the exact minimum. The search goes block by block outward from the block of *near, the
// point that dropped the previous point of a (along smooth curves this one's near points lie there
// too; the caller has tested *near itself).
double MinSquaredDistance(const PackedCurves& c, int64_t b, double px, double py, double pz,
                          double threshold, int64_t* near) {
  const double* bx = c.x.data() + c.start[b];
  const double* by = c.y.data() + c.start[b];
  const double* bz = c.z.data() + c.start[b];
  double dmin = kInf;
  const int64_t blocks = c.Padded(b) / kBlock;
  const int64_t first_block = c.start[b] / kBlock;
  const int64_t start = *near / kBlock;
  // Alternate above and below the start block until both sides run out.
  for (int64_t up = start, down = start - 1; up < blocks || down >= 0;) {
    for (int side = 0; side < 2; ++side) {
      const int64_t blk = side == 0 ? up++ : down--;
      if (blk < 0 || blk >= blocks) continue;
      // A block whose box is farther than the minimum so far holds neither the minimum nor a
      // point below the threshold (the minimum so far is not below it): skip it. The bound is
      // exact in floating point (above); the margin only guards against a compiler's rounding.
      const int64_t g = first_block + blk;
      if (SquaredDistanceToBox(px, py, pz, c.lo_x[g], c.lo_y[g], c.lo_z[g], c.hi_x[g], c.hi_y[g],
                               c.hi_z[g]) * (1 - 1e-12) > dmin)
        continue;
      dmin = std::min(dmin, BlockMin(bx, by, bz, blk, px, py, pz));
      if (dmin < threshold) {
        *near = FirstBelow(bx, by, bz, blk, px, py, pz, threshold);
        return dmin;
      }
    }
  }
  return dmin;
}

// max(threshold, h^2(a -> b)) exactly, for threshold >= 0 (0 gives h^2(a -> b) itself).
//
// Why exact: the running maximum t only ever takes the threshold or an exact minimum, so t <= the
// answer H at all times. A point of a is dropped only when some point of b is strictly closer than
// sqrt(t), so its nearest distance is below t <= H and it cannot be the maximum. The point where
// the maximum is attained (if it exceeds the threshold) has no point of b closer than H >= t, so it
// is never dropped, and its minimum is taken over all of b: the very double the brute force gets.
// Which points are visited in which order, and where each scan starts, only changes the time.
//
// Order: first the point of a farthest from b's bounding box (likely the maximum), then a's fixed
// random sample (Taha & Hanbury's random order: the running maximum reaches the top of the
// distribution after a few points, so later points are mostly dropped after one block), then every
// point in curve order, each scan starting where the previous one broke off.
double DirectedSquared(const PackedCurves& c, int64_t a, int64_t b, double threshold) {
  const double* ax = c.x.data() + c.start[a];
  const double* ay = c.y.data() + c.start[a];
  const double* az = c.z.data() + c.start[a];
  const int64_t m = c.count[a];
  // The farthest point from b's box, found block by block: the block of a that may reach farthest
  // outside it (per axis, how far the block's box sticks out), then its farthest point.
  const Eigen::Vector3d &lo = c.box_lo[b], &hi = c.box_hi[b];
  const int64_t a_first_block = c.start[a] / kBlock, a_blocks = c.Padded(a) / kBlock;
  int64_t far_block = 0;
  double far_reach = -1;
  for (int64_t blk = 0; blk < a_blocks; ++blk) {
    const int64_t g = a_first_block + blk;
    const double rx = std::max(std::max(lo.x() - c.lo_x[g], c.hi_x[g] - hi.x()), 0.0);
    const double ry = std::max(std::max(lo.y() - c.lo_y[g], c.hi_y[g] - hi.y()), 0.0);
    const double rz = std::max(std::max(lo.z() - c.lo_z[g], c.hi_z[g] - hi.z()), 0.0);
    const double reach = rx * rx + ry * ry + rz * rz;
    if (reach > far_reach) {
      far_reach = reach;
      far_block = blk;
    }
  }
  int64_t first = far_block * kBlock;
  double first_bound = -1;
  for (int64_t i = far_block * kBlock; i < std::min(m, (far_block + 1) * kBlock); ++i) {
    const double bound =
        SquaredDistanceToBox(ax[i], ay[i], az[i], lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
    if (bound > first_bound) {
      first_bound = bound;
      first = i;
    }
  }
  double t = threshold;
  int64_t near = 0, record = -1;  // record: the point whose exact minimum t is
  const double* bx = c.x.data() + c.start[b];
  const double* by = c.y.data() + c.start[b];
  const double* bz = c.z.data() + c.start[b];
  auto visit = [&](int64_t i) {
    // Most points are dropped by the point that dropped the previous one: test it here, inline.
    if (SquaredDistance(ax[i], ay[i], az[i], bx[near], by[near], bz[near]) < t) return;
    const double d = MinSquaredDistance(c, b, ax[i], ay[i], az[i], t, &near);
    if (d >= t) {  // not dropped: d is the exact minimum
      t = d;
      record = i;
    }
  };
  visit(first);
  const int64_t* sample = c.sample.data() + a * kSample;
  for (int64_t k = 0; k < kSample; ++k) visit(sample[k]);
  // The earlier points are visited again (a lookup costs more than dropping them), except the
  // current record, which would need a full scan to learn nothing new.
  const int64_t skip = record;
  for (int64_t blk = 0; blk < a_blocks; ++blk) {
    // A whole block is dropped at once when even its box's farthest corner is closer than the
    // running maximum to the near point (an upper bound that holds in floating point, below).
    const int64_t g = a_first_block + blk;
    if (FarthestSquaredDistanceInBox(bx[near], by[near], bz[near], c.lo_x[g], c.lo_y[g], c.lo_z[g],
                                     c.hi_x[g], c.hi_y[g], c.hi_z[g]) < t)
      continue;
    for (int64_t i = blk * kBlock; i < std::min(m, (blk + 1) * kBlock); ++i)
      if (i != skip) visit(i);
  }
  return t;
}

int EffectiveThreads(int threads) {
  return threads > 0 ? threads : omp_get_max_threads();
}

std::string PointString(const Eigen::Vector3d& p) {
  return absl::StrFormat("(%g, %g, %g)", p.x(), p.y(), p.z());
}

}  // namespace

absl::Status ValidateCurves(const CurveSet& curves) {
  if (curves.offsets.empty() || curves.offsets[0] != 0)
    return absl::InvalidArgumentError("curves.offsets must start with 0 (n + 1 offsets for n curves)");
  const int64_t n = curves.size();
  if (n > kMaxCurves)
    return absl::InvalidArgumentError(
        absl::StrFormat("curves: %d curves exceed the limit of %d", n, kMaxCurves));
  if (int64_t(curves.points.size()) > kMaxTotalPoints)
    return absl::InvalidArgumentError(absl::StrFormat(
        "curves: %d points in all exceed the limit of %d", curves.points.size(), kMaxTotalPoints));
  if (curves.offsets.back() != int64_t(curves.points.size()))
    return absl::InvalidArgumentError(
        absl::StrFormat("curves.offsets ends at %d, but there are %d points", curves.offsets.back(),
                        curves.points.size()));
  for (int64_t i = 0; i < n; ++i) {
    const int64_t begin = curves.offsets[i], end = curves.offsets[i + 1];
    if (end < begin || end > int64_t(curves.points.size()))
      return absl::InvalidArgumentError(
          absl::StrFormat("curve %d: offsets %d .. %d are out of order", i, begin, end));
    if (end == begin)
      return absl::InvalidArgumentError(absl::StrFormat("curve %d is empty (needs >= 1 point)", i));
    if (end - begin > kMaxPointsPerCurve)
      return absl::InvalidArgumentError(absl::StrFormat(
          "curve %d: %d points exceed the limit of %d per curve", i, end - begin, kMaxPointsPerCurve));
    for (int64_t k = begin; k < end; ++k)
      if (!curves.points[k].allFinite())
        return absl::InvalidArgumentError(absl::StrFormat("curve %d: point %d is not finite: %s", i,
                                                          k - begin, PointString(curves.points[k])));
  }
  return absl::OkStatus();
}

absl::StatusOr<double> DirectedHausdorff(std::span<const Eigen::Vector3d> a,
                                         std::span<const Eigen::Vector3d> b) {
  CurveSet curves;
  curves.Add(a);
  curves.Add(b);
  if (absl::Status s = ValidateCurves(curves); !s.ok()) return s;
  return std::sqrt(DirectedSquared(Pack(curves), 0, 1, 0.0));
}

absl::StatusOr<Eigen::MatrixXd> HausdorffMatrix(const CurveSet& curves, int threads) {
  if (absl::Status s = ValidateCurves(curves); !s.ok()) return s;
  const int64_t n = curves.size();
  const PackedCurves packed = Pack(curves);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  const int num_threads = EffectiveThreads(threads);
  // Rows first to last: row i has n - 1 - i pairs, so the dynamic schedule hands out the long rows
  // first and the short ones fill the gaps at the end.
#pragma omp parallel for schedule(dynamic, 1) num_threads(num_threads) if (num_threads != 1)
  for (int64_t i = 0; i < n; ++i) {
    for (int64_t j = i + 1; j < n; ++j) {
      // The reverse direction only has to beat the forward one: starting it at h^2(i -> j)
      // drops every point of j that cannot raise the symmetric maximum.
      const double forward = DirectedSquared(packed, i, j, 0.0);
      const double both = DirectedSquared(packed, j, i, forward);
      h(i, j) = h(j, i) = std::sqrt(both);
    }
  }
  return h;
}

absl::StatusOr<Eigen::MatrixXd> HausdorffMatrixBruteForce(const CurveSet& curves, int threads) {
  if (absl::Status s = ValidateCurves(curves); !s.ok()) return s;
  const int64_t n = curves.size();
  const PackedCurves c = Pack(curves);
  int64_t max_count = 0;
  for (int64_t i = 0; i < n; ++i) max_count = std::max(max_count, c.count[i]);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  const int num_threads = EffectiveThreads(threads);
#pragma omp parallel num_threads(num_threads) if (num_threads != 1)
  {
    std::vector<double> col_min(static_cast<size_t>(max_count));
#pragma omp for schedule(dynamic, 1)
    for (int64_t i = 0; i < n; ++i) {
      const double* ax = c.x.data() + c.start[i];
      const double* ay = c.y.data() + c.start[i];
      const double* az = c.z.data() + c.start[i];
      for (int64_t j = i + 1; j < n; ++j) {
        const double* bx = c.x.data() + c.start[j];
        const double* by = c.y.data() + c.start[j];
        const double* bz = c.z.data() + c.start[j];
        const int64_t mb = c.count[j];
        std::fill(col_min.begin(), col_min.begin() + mb, kInf);
        double row_max = 0;
        for (int64_t k = 0; k < c.count[i]; ++k) {
          const double px = ax[k], py = ay[k], pz = az[k];
          double row_min = kInf;
          double* cm = col_min.data();
#pragma omp simd reduction(min : row_min)
          for (int64_t l = 0; l < mb; ++l) {
            const double d = SquaredDistance(px, py, pz, bx[l], by[l], bz[l]);
            row_min = d < row_min ? d : row_min;
            cm[l] = d < cm[l] ? d : cm[l];
          }
          row_max = std::max(row_max, row_min);
        }
        double col_max = 0;
        for (int64_t l = 0; l < mb; ++l) col_max = std::max(col_max, col_min[l]);
        h(i, j) = h(j, i) = std::sqrt(std::max(row_max, col_max));
      }
    }
  }
  return h;
}

}  // namespace clearflow::seeding
