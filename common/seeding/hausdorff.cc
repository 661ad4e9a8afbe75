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
// Blocks per super-block: the box of 8 x 8 consecutive points lets a scan skip 64 points at once.
constexpr int64_t kSuper = 8;
// How many points of a curve are visited in random order before the rest go in curve order.
constexpr int64_t kSample = 16;
// The fixed seed of the per-curve samples (the result does not depend on it, only the time).
constexpr uint64_t kOrderSeed = 0x5eed'4a05'd0ff'2015;
// Box bounds are tested with these margins. The bounds hold exactly in floating point (see
// SquaredDistanceToBox); the margins only guard against a compiler rounding them otherwise.
constexpr double kLowerMargin = 1 - 1e-12, kUpperMargin = 1 + 1e-12;

// The one squared distance every path uses: the same expression on the same two points gives the
// same double whichever curve is "a" (fl(q - p) = -fl(p - q)), which is what makes the fast matrix
// bitwise equal to the brute force. The library is built with -ffp-contract=off so that no FMA
// contraction can round one call site differently from another.
inline double SquaredDistance(double px, double py, double pz, double qx, double qy, double qz) {
  const double dx = qx - px, dy = qy - py, dz = qz - pz;
  return dx * dx + dy * dy + dz * dz;
}

// Squared distance from p to the box [lo, hi] (0 inside). It is a lower bound of SquaredDistance
// from p to every point in the box, in floating point too, not just in exact arithmetic: each gap
// is fl(lo - p) <= fl(q - p) (or the mirror) for the very coordinates q the box was taken from,
// since rounding is monotone, and the squares and the sums in the same order keep <= (no FMA).
inline double SquaredDistanceToBox(double px, double py, double pz, double lox, double loy, double loz,
                                   double hix, double hiy, double hiz) {
  const double gx = std::max(std::max(lox - px, px - hix), 0.0);
  const double gy = std::max(std::max(loy - py, py - hiy), 0.0);
  const double gz = std::max(std::max(loz - pz, pz - hiz), 0.0);
  return gx * gx + gy * gy + gz * gz;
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

// splitmix64: a tiny, fully specified generator, so the samples are the same on every platform
// (std::shuffle's algorithm is not specified).
uint64_t SplitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// Axis-aligned boxes, structure of arrays.
struct Boxes {
  std::vector<double> lo_x, lo_y, lo_z, hi_x, hi_y, hi_z;

  void Resize(int64_t n) {
    for (std::vector<double>* v : {&lo_x, &lo_y, &lo_z, &hi_x, &hi_y, &hi_z}) v->assign(n, 0.0);
  }
  // Box k := the box of points[begin, end).
  void Set(int64_t k, std::span<const Eigen::Vector3d> points, int64_t begin, int64_t end) {
    Eigen::Vector3d lo = points[begin], hi = points[begin];
    for (int64_t l = begin; l < end; ++l) {
      lo = lo.cwiseMin(points[l]);
      hi = hi.cwiseMax(points[l]);
    }
    lo_x[k] = lo.x(), lo_y[k] = lo.y(), lo_z[k] = lo.z();
    hi_x[k] = hi.x(), hi_y[k] = hi.y(), hi_z[k] = hi.z();
  }
  double Lower(int64_t k, double px, double py, double pz) const {
    return SquaredDistanceToBox(px, py, pz, lo_x[k], lo_y[k], lo_z[k], hi_x[k], hi_y[k], hi_z[k]);
  }
  double Upper(int64_t k, double qx, double qy, double qz) const {
    return FarthestSquaredDistanceInBox(qx, qy, qz, lo_x[k], lo_y[k], lo_z[k], hi_x[k], hi_y[k], hi_z[k]);
  }
  // How far box k sticks out of box j of `other` (squared, per axis the larger overhang): how far
  // box k's points may be from other's box j. Used to order the visits only.
  double Reach(int64_t k, const Boxes& other, int64_t j) const {
    const double rx = std::max(std::max(other.lo_x[j] - lo_x[k], hi_x[k] - other.hi_x[j]), 0.0);
    const double ry = std::max(std::max(other.lo_y[j] - lo_y[k], hi_y[k] - other.hi_y[j]), 0.0);
    const double rz = std::max(std::max(other.lo_z[j] - lo_z[k], hi_z[k] - other.hi_z[j]), 0.0);
    return rx * rx + ry * ry + rz * rz;
  }
};

// The curves as structure-of-arrays coordinates in curve order, each curve padded to a multiple of
// kBlock, with the boxes of each whole curve, of its blocks (kBlock consecutive points) and of its
// super-blocks (kSuper consecutive blocks), and a fixed pseudo-random sample of its points.
struct PackedCurves {
  std::vector<double> x, y, z;
  std::vector<int64_t> start;        // of curve i in x, y, z (a multiple of kBlock)
  std::vector<int64_t> count;        // real points of curve i (the padding follows them)
  std::vector<int64_t> super_start;  // of curve i's super-blocks in `supers`
  Boxes curves, blocks, supers;      // curve i; block start[i] / kBlock + k; super super_start[i] + k
  std::vector<int64_t> sample;       // kSample point indices per curve (repeats when shorter)

  int64_t Padded(int64_t i) const { return (count[i] + kBlock - 1) / kBlock * kBlock; }
  int64_t Blocks(int64_t i) const { return Padded(i) / kBlock; }
  int64_t Supers(int64_t i) const { return (Blocks(i) + kSuper - 1) / kSuper; }
};

PackedCurves Pack(const CurveSet& curves) {
  PackedCurves p;
  const int64_t n = curves.size();
  p.start.resize(n);
  p.count.resize(n);
  p.super_start.resize(n);
  p.sample.resize(n * kSample);
  int64_t total = 0, total_supers = 0;
  for (int64_t i = 0; i < n; ++i) {
    p.start[i] = total;
    p.count[i] = curves.offsets[i + 1] - curves.offsets[i];
    p.super_start[i] = total_supers;
    total += p.Padded(i);
    total_supers += p.Supers(i);
  }
  p.x.assign(total, kInf);
  p.y.assign(total, kInf);
  p.z.assign(total, kInf);
  p.curves.Resize(n);
  p.blocks.Resize(total / kBlock);
  p.supers.Resize(total_supers);
  std::vector<int64_t> order;
  for (int64_t i = 0; i < n; ++i) {
    const std::span<const Eigen::Vector3d> c = curves.Curve(i);
    const int64_t m = int64_t(c.size());
    for (int64_t k = 0; k < m; ++k) {
      p.x[p.start[i] + k] = c[k].x();
      p.y[p.start[i] + k] = c[k].y();
      p.z[p.start[i] + k] = c[k].z();
    }
    p.curves.Set(i, c, 0, m);
    for (int64_t k = 0; k < m; k += kBlock)
      p.blocks.Set(p.start[i] / kBlock + k / kBlock, c, k, std::min(m, k + kBlock));
    for (int64_t k = 0; k < m; k += kBlock * kSuper)
      p.supers.Set(p.super_start[i] + k / (kBlock * kSuper), c, k, std::min(m, k + kBlock * kSuper));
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

// The first point of block `blk` closer than the threshold (the block's minimum is below it).
int64_t FirstBelow(const double* bx, const double* by, const double* bz, int64_t blk, double px, double py,
                   double pz, double threshold) {
  for (int64_t k = blk * kBlock; k < (blk + 1) * kBlock; ++k)
    if (SquaredDistance(px, py, pz, bx[k], by[k], bz[k]) < threshold) return k;
  return blk * kBlock;
}

// The minimum squared distance from (px, py, pz) to curve b. It stops as soon as the minimum so far
// is below `threshold` (the early break), sets *near to the point that broke and returns the
// partial minimum, which is still below the threshold. Otherwise every point is accounted for and
// it returns the exact minimum. The search starts at the block of *near, the point that dropped the
// previous point of a (along smooth curves this one's near points lie there too; the caller has
// tested *near itself), then goes super-block by super-block outward from there.
//
// A (super-)block whose box is farther than the minimum so far is skipped: it holds neither the
// minimum nor a point below the threshold (the minimum so far is not below it).
double MinSquaredDistance(const PackedCurves& c, int64_t b, double px, double py, double pz, double threshold,
                          int64_t* near) {
  const double* bx = c.x.data() + c.start[b];
  const double* by = c.y.data() + c.start[b];
  const double* bz = c.z.data() + c.start[b];
  const int64_t blocks = c.Blocks(b), supers = c.Supers(b);
  const int64_t first_block = c.start[b] / kBlock, first_super = c.super_start[b];
  const int64_t start_block = *near / kBlock, start_super = start_block / kSuper;
  double dmin = kInf;
  auto scan_block = [&](int64_t blk) {  // true: broke
    if (c.blocks.Lower(first_block + blk, px, py, pz) * kLowerMargin > dmin) return false;
    dmin = std::min(dmin, BlockMin(bx, by, bz, blk, px, py, pz));
    if (dmin >= threshold) return false;
    *near = FirstBelow(bx, by, bz, blk, px, py, pz, threshold);
    return true;
  };
  if (scan_block(start_block)) return dmin;
  // Alternate above and below the start super-block until both sides run out.
  for (int64_t up = start_super, down = start_super - 1; up < supers || down >= 0;) {
    for (int side = 0; side < 2; ++side) {
      const int64_t sup = side == 0 ? up++ : down--;
      if (sup < 0 || sup >= supers) continue;
      if (c.supers.Lower(first_super + sup, px, py, pz) * kLowerMargin > dmin) continue;
      for (int64_t blk = sup * kSuper; blk < std::min(blocks, (sup + 1) * kSuper); ++blk)
        if (blk != start_block && scan_block(blk)) return dmin;
    }
  }
  return dmin;
}

// The point of curve a that is likely farthest from curve b: down the box hierarchy, the
// super-block, then the block, that sticks out of b's box the most, then its point farthest from
// that box. A heuristic for the visiting order only.
int64_t LikelyFarthest(const PackedCurves& c, int64_t a, int64_t b) {
  const int64_t blocks = c.Blocks(a), supers = c.Supers(a);
  const int64_t first_block = c.start[a] / kBlock, first_super = c.super_start[a];
  auto best = [](int64_t begin, int64_t end, auto&& score) {
    int64_t arg = begin;
    double top = -1;
    for (int64_t k = begin; k < end; ++k)
      if (const double s = score(k); s > top) top = s, arg = k;
    return arg;
  };
  const int64_t sup =
      best(0, supers, [&](int64_t k) { return c.supers.Reach(first_super + k, c.curves, b); });
  const int64_t blk = best(sup * kSuper, std::min(blocks, (sup + 1) * kSuper),
                           [&](int64_t k) { return c.blocks.Reach(first_block + k, c.curves, b); });
  const double* ax = c.x.data() + c.start[a];
  const double* ay = c.y.data() + c.start[a];
  const double* az = c.z.data() + c.start[a];
  return best(blk * kBlock, std::min(c.count[a], (blk + 1) * kBlock),
              [&](int64_t i) { return c.curves.Lower(b, ax[i], ay[i], az[i]); });
}

// max(threshold, h^2(a -> b)) exactly, for threshold >= 0 (0 gives h^2(a -> b) itself).
//
// Why exact: the running maximum t only ever takes the threshold or an exact minimum, so t <= the
// answer H at all times. A point of a is dropped only when some point of b is strictly closer than
// sqrt(t) (a computed distance, or a box's farthest corner, which bounds the computed distances of
// the points in it), so its nearest distance is below t <= H and it cannot be the maximum. The
// point where the maximum is attained (if it exceeds the threshold) has no point of b closer than
// H >= t, so it is never dropped, and its minimum is taken over all of b (blocks skipped only when
// none of their points can be it): the very double the brute force gets. Which points are visited
// in which order, and where each scan starts, only changes the time.
//
// Order: first the point of a likely farthest from b, then a's fixed random sample (Taha &
// Hanbury's random order: the running maximum reaches the top of the distribution after a few
// points, so later points are mostly dropped at once), then every point in curve order, each
// search starting at the point that dropped the previous one, with whole (super-)blocks of a
// dropped when their box lies within sqrt(t) of that point.
double DirectedSquared(const PackedCurves& c, int64_t a, int64_t b, double threshold) {
  const double* ax = c.x.data() + c.start[a];
  const double* ay = c.y.data() + c.start[a];
  const double* az = c.z.data() + c.start[a];
  const double* bx = c.x.data() + c.start[b];
  const double* by = c.y.data() + c.start[b];
  const double* bz = c.z.data() + c.start[b];
  const int64_t m = c.count[a];
  double t = threshold;
  int64_t near = 0, record = -1;  // record: the point whose exact minimum t is
  auto visit = [&](int64_t i) {
    // Most points are dropped by the point that dropped the previous one: test it here, inline.
    if (SquaredDistance(ax[i], ay[i], az[i], bx[near], by[near], bz[near]) < t) return;
    const double d = MinSquaredDistance(c, b, ax[i], ay[i], az[i], t, &near);
    if (d >= t) {  // not dropped: d is the exact minimum
      t = d;
      record = i;
    }
  };
  visit(LikelyFarthest(c, a, b));
  const int64_t* sample = c.sample.data() + a * kSample;
  for (int64_t k = 0; k < kSample; ++k) visit(sample[k]);
  // The earlier points are visited again (a lookup costs more than dropping them), except the
  // current record, which would need a full scan to learn nothing new.
  const int64_t skip = record;
  const int64_t blocks = c.Blocks(a), supers = c.Supers(a);
  const int64_t first_block = c.start[a] / kBlock, first_super = c.super_start[a];
  for (int64_t sup = 0; sup < supers; ++sup) {
    if (c.supers.Upper(first_super + sup, bx[near], by[near], bz[near]) * kUpperMargin < t) continue;
    for (int64_t blk = sup * kSuper; blk < std::min(blocks, (sup + 1) * kSuper); ++blk) {
      if (c.blocks.Upper(first_block + blk, bx[near], by[near], bz[near]) * kUpperMargin < t) continue;
      for (int64_t i = blk * kBlock; i < std::min(m, (blk + 1) * kBlock); ++i)
        if (i != skip) visit(i);
    }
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
    return absl::InvalidArgumentError(absl::StrFormat("curves: %d points in all exceed the limit of %d",
                                                      curves.points.size(), kMaxTotalPoints));
  if (curves.offsets.back() != int64_t(curves.points.size()))
    return absl::InvalidArgumentError(absl::StrFormat("curves.offsets ends at %d, but there are %d points",
                                                      curves.offsets.back(), curves.points.size()));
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

absl::StatusOr<Eigen::MatrixXd> HausdorffColumns(const CurveSet& curves, std::span<const int64_t> columns,
                                                 int threads) {
  if (absl::Status s = ValidateCurves(curves); !s.ok()) return s;
  const int64_t n = curves.size();
  for (size_t c = 0; c < columns.size(); ++c)
    if (columns[c] < 0 || columns[c] >= n)
      return absl::InvalidArgumentError(
          absl::StrFormat("columns[%d] = %d is not a curve (there are %d)", c, columns[c], n));
  const PackedCurves packed = Pack(curves);
  const int64_t m = int64_t(columns.size());
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, m);
  const int num_threads = EffectiveThreads(threads);
#pragma omp parallel for schedule(dynamic, 8) num_threads(num_threads) if (num_threads != 1)
  for (int64_t i = 0; i < n; ++i) {
    for (int64_t c = 0; c < m; ++c) {
      const int64_t j = columns[size_t(c)];
      if (j == i) continue;
      // As HausdorffMatrix takes the pair: the lower index first.
      const int64_t lo = std::min(i, j), hi = std::max(i, j);
      const double forward = DirectedSquared(packed, lo, hi, 0.0);
      h(i, c) = std::sqrt(DirectedSquared(packed, hi, lo, forward));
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
