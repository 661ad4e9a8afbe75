// Where integrators get velocities from: a small interface plus a steady implementation over
// one snapshot and an unsteady one over a field::TimeSeries (linear blend of the two steps that
// bracket t). Both concrete classes are `final` and sample inline, so the templated tracers
// (curve_tracer.h) call them without a virtual dispatch per sample.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "common/field/point_array.h"
#include "common/field/snapshot.h"
#include "common/field/time_series.h"
#include "common/field/trilinear_sampler.h"
#include "common/field/uniform_grid.h"
#include "common/math/vec3.h"

namespace clearflow::integrate {

using field::SampleOutcome;
using math::Vec3;

class VelocitySource {
 public:
  virtual ~VelocitySource() = default;
  // Velocity at (p, t). kOutsideDomain outside the grid (or the time range), kInvalidRegion in
  // a cell touching a masked point or holding non-finite velocities; `v` is untouched then.
  virtual SampleOutcome Sample(const Vec3& p, double t, Vec3* v) const = 0;
  // The grid that attribute arrays handed to the tracers must live on (the first step's for a
  // series) and its validity mask (empty = all valid).
  virtual const field::UniformGrid& Grid() const = 0;
  virtual const std::vector<uint8_t>& ValidMask() const = 0;
  // Time range the source can answer; a steady source answers any t.
  virtual double StartTime() const = 0;
  virtual double EndTime() const = 0;
};

// Trilinear interpolation of a float32 3-vector array, inline. Same cell rule and tolerance
// as field::TrilinearSampler (a point on the last node belongs to the last cell), so both
// report identical outcomes; non-finite interpolated values count as an invalid region.
class GridVectorSampler {
 public:
  GridVectorSampler(const field::UniformGrid& grid, const field::PointArray& array,
                    const std::vector<uint8_t>& valid)
      : values_(array.values.data()),
        valid_(valid.empty() ? nullptr : valid.data()),
        lo_(grid.BoundsMin()),
        inv_spacing_(grid.spacing.cwiseInverse()) {
    const math::Index3 d = grid.Dims();
    for (int a = 0; a < 3; ++a) {
      dims_[a] = d[a];
      umax_[a] = d[a] == 1 ? 0.5 : double(d[a] - 1) + 1e-9;
    }
    stride_[0] = 3;
    stride_[1] = 3 * dims_[0];
    stride_[2] = 3 * dims_[0] * dims_[1];
  }

  // A located sample: the cell's first corner, the strides to the upper corners (0 on a
  // flat axis) and the fractional coordinates.
  struct Cell {
    const float* c0;
    int64_t sx, sy, sz;
    double fx, fy, fz;
  };

  [[gnu::always_inline]] inline SampleOutcome Sample(const Vec3& p, Vec3* out) const {
    Cell cell;
    const SampleOutcome o = Locate(p, &cell);
    if (o != SampleOutcome::kInside) return o;
    return Interpolate(cell, out);
  }

  // The cell of p (kInside) or why there is none: outside the grid, or a masked corner.
  [[gnu::always_inline]] inline SampleOutcome Locate(const Vec3& p, Cell* cell) const {
    int64_t base = 0;
    int64_t step[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
      const double u = (p[a] - lo_[a]) * inv_spacing_[a];
      if (!(u >= -1e-9 && u <= umax_[a])) return SampleOutcome::kOutsideDomain;  // NaN too
      if (dims_[a] == 1) {
        f[a] = 0.0;
        step[a] = 0;
        continue;
      }
      int64_t c = static_cast<int64_t>(u > 0.0 ? u : 0.0);
      if (c > dims_[a] - 2) c = dims_[a] - 2;
      f[a] = std::clamp(u - double(c), 0.0, 1.0);
      step[a] = stride_[a];
      base += c * stride_[a];
    }
    const int64_t sx = step[0], sy = step[1], sz = step[2];
    if (valid_) {
      const int64_t b = base / 3;
      const int64_t vx = sx / 3, vy = sy / 3, vz = sz / 3;
      if (!(valid_[b] & valid_[b + vx] & valid_[b + vy] & valid_[b + vx + vy] & valid_[b + vz] &
            valid_[b + vx + vz] & valid_[b + vy + vz] & valid_[b + vx + vy + vz]))
        return SampleOutcome::kInvalidRegion;
    }
    *cell = Cell{values_ + base, sx, sy, sz, f[0], f[1], f[2]};
    return SampleOutcome::kInside;
  }

  // Asks for the cache lines of the cell's 8 corners (each x pair is 24 contiguous bytes,
  // which may straddle a line): a lock-step caller locates all its lanes first, prefetches,
  // then interpolates, so the lanes' cache misses overlap instead of queueing.
  [[gnu::always_inline]] static inline void Prefetch(const Cell& c) {
    for (const float* row : {c.c0, c.c0 + c.sy, c.c0 + c.sz, c.c0 + c.sy + c.sz}) {
      __builtin_prefetch(row);
      __builtin_prefetch(row + c.sx + 2);
    }
  }

  // Trilinear interpolation in a located cell; kInvalidRegion for non-finite values.
  [[gnu::always_inline]] static inline SampleOutcome Interpolate(const Cell& cell, Vec3* out) {
    const float* c0 = cell.c0;
    const int64_t sx = cell.sx, sy = cell.sy, sz = cell.sz;
    const double fx = cell.fx, fy = cell.fy, fz = cell.fz;
    double r[3];
    for (int c = 0; c < 3; ++c) {
      // Interpolate along x, then y, then z (same weights as the 8-term form).
      const double x00 = c0[c] + fx * (double(c0[sx + c]) - c0[c]);
      const double x10 = c0[sy + c] + fx * (double(c0[sx + sy + c]) - c0[sy + c]);
      const double x01 = c0[sz + c] + fx * (double(c0[sx + sz + c]) - c0[sz + c]);
      const double x11 =
          c0[sy + sz + c] + fx * (double(c0[sx + sy + sz + c]) - c0[sy + sz + c]);
      const double y0 = x00 + fy * (x10 - x00);
      const double y1 = x01 + fy * (x11 - x01);
      r[c] = y0 + fz * (y1 - y0);
    }
    if (!std::isfinite(r[0] + r[1] + r[2])) return SampleOutcome::kInvalidRegion;
    *out = Vec3(r[0], r[1], r[2]);
    return SampleOutcome::kInside;
  }

  // K samples at once (lanes with active[l] false are skipped, their o[l] untouched): all
  // located and prefetched before the first interpolation. Same results as K Sample calls.
  template <int K>
  [[gnu::always_inline]] inline void SampleLanes(const Vec3* p, const bool* active, Vec3* out,
                                                 SampleOutcome* o) const {
    Cell cells[K];
    for (int l = 0; l < K; ++l) {
      if (!active[l]) continue;
      o[l] = Locate(p[l], &cells[l]);
      if (o[l] == SampleOutcome::kInside) Prefetch(cells[l]);
    }
    for (int l = 0; l < K; ++l)
      if (active[l] && o[l] == SampleOutcome::kInside) o[l] = Interpolate(cells[l], &out[l]);
  }

 private:
  const float* values_;
  const uint8_t* valid_;
  int64_t dims_[3];
  int64_t stride_[3];
  double umax_[3];
  Vec3 lo_;
  Vec3 inv_spacing_;
};

// A steady field: one snapshot and its velocity array. The snapshot must outlive the source
// unless it is handed over as a shared_ptr.
class SteadyVelocitySource final : public VelocitySource {
 public:
  // InvalidArgument when the array is not a 3-vector with one tuple per grid point or the
  // snapshot does not validate.
  static absl::StatusOr<SteadyVelocitySource> Make(std::shared_ptr<const field::Snapshot> snapshot,
                                                   const field::PointArray* velocity = nullptr);

  [[gnu::always_inline]] SampleOutcome Sample(const Vec3& p, double /*t*/,
                                              Vec3* v) const override {
    return sampler_.Sample(p, v);
  }
  SampleOutcome SampleSteady(const Vec3& p, Vec3* v) const { return sampler_.Sample(p, v); }
  // Lock-step sampling of K points (see GridVectorSampler::SampleLanes); t is ignored.
  template <int K>
  [[gnu::always_inline]] void SampleLanes(const Vec3* p, const bool* active, Vec3* v,
                                          SampleOutcome* o) const {
    sampler_.SampleLanes<K>(p, active, v, o);
  }
  const field::UniformGrid& Grid() const override { return snapshot_->grid; }
  const std::vector<uint8_t>& ValidMask() const override { return snapshot_->valid; }
  double StartTime() const override { return -HUGE_VAL; }
  double EndTime() const override { return HUGE_VAL; }

 private:
  SteadyVelocitySource(std::shared_ptr<const field::Snapshot> s, const field::PointArray& v)
      : snapshot_(std::move(s)), sampler_(snapshot_->grid, v, snapshot_->valid) {}
  std::shared_ptr<const field::Snapshot> snapshot_;
  GridVectorSampler sampler_;
};

// A time-dependent field over the steps of a series that cover [t_begin, t_end]. All those
// steps are loaded up front and held by shared_ptr, so sampling is lock-free and thread-safe;
// u(p, t) = (1 - w) u_lower(p) + w u_upper(p) with the series' bracket weight w.
class UnsteadyVelocitySource final : public VelocitySource {
 public:
  // Loads the steps bracketing [t_begin, t_end] (clamped to the series' range). The steps
  // must share one grid. Errors: the loader's, InvalidArgument for mismatched grids or a step
  // without velocity, ResourceExhausted when more than `max_steps_loaded` steps are needed.
  static absl::StatusOr<UnsteadyVelocitySource> Make(const field::TimeSeries& series,
                                                     double t_begin, double t_end,
                                                     size_t max_steps_loaded = 4096);

  SampleOutcome Sample(const Vec3& p, double t, Vec3* v) const override {
    if (times_.size() == 1) return samplers_[0].Sample(p, v);  // a steady series
    if (!(t >= times_.front() && t <= times_.back())) return SampleOutcome::kOutsideDomain;
    size_t upper = size_t(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
    if (upper >= times_.size()) upper = times_.size() - 1;
    const size_t lower = upper - 1;
    const double w = (t - times_[lower]) / (times_[upper] - times_[lower]);
    Vec3 a, b;
    const SampleOutcome oa = samplers_[lower].Sample(p, &a);
    if (oa != SampleOutcome::kInside) return oa;
    const SampleOutcome ob = samplers_[upper].Sample(p, &b);
    if (ob != SampleOutcome::kInside) return ob;
    *v = a + w * (b - a);
    return SampleOutcome::kInside;
  }
  const field::UniformGrid& Grid() const override { return steps_.front()->grid; }
  const std::vector<uint8_t>& ValidMask() const override { return steps_.front()->valid; }
  double StartTime() const override { return times_.size() == 1 ? -HUGE_VAL : times_.front(); }
  double EndTime() const override { return times_.size() == 1 ? HUGE_VAL : times_.back(); }
  size_t NumLoadedSteps() const { return steps_.size(); }

 private:
  UnsteadyVelocitySource() = default;
  std::vector<std::shared_ptr<const field::Snapshot>> steps_;
  std::vector<double> times_;
  std::vector<GridVectorSampler> samplers_;
};

}  // namespace clearflow::integrate
