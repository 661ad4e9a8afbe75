#include "common/integrate/integral_curves.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>

#include "absl/strings/str_cat.h"
#include "common/field/trilinear_sampler.h"
#include "common/integrate/curve_arena.h"
#include "common/integrate/operation_progress.h"
#include "common/status/field_violation.h"

namespace clearflow::integrate {

absl::Status CurveParams::Validate() const {
  if (absl::Status s = integrator.Validate(); !s.ok()) return s;
  if (!std::isfinite(seed_time))
    return status::InvalidField("seed_time", absl::StrCat("must be finite, got ", seed_time));
  if (num_threads < 0)
    return status::InvalidField("num_threads", absl::StrCat("must be >= 0, got ", num_threads));
  if (max_total_vertices < 1 || max_total_vertices > kMaxTotalVerticesLimit)
    return status::InvalidField(
        "max_total_vertices",
        absl::StrCat("must be in [1, ", kMaxTotalVerticesLimit, "], got ", max_total_vertices));
  return absl::OkStatus();
}

int64_t CurveSet::NumVertices() const {
  int64_t n = 0;
  for (const Curve& c : curves) n += int64_t(c.vertices.size());
  return n;
}

int CurveSet::AttributeStride() const {
  int s = 0;
  for (int c : attribute_components) s += c;
  return s;
}

namespace {

struct AttributeSamplers {
  std::vector<field::TrilinearSampler> samplers;
  int stride = 0;
};

absl::StatusOr<AttributeSamplers> MakeAttributeSamplers(const VelocitySource& source,
                                                        std::span<const AttributeSpec> specs,
                                                        CurveSet* set) {
  AttributeSamplers out;
  const int64_t n = source.Grid().NumPoints();
  for (size_t i = 0; i < specs.size(); ++i) {
    const AttributeSpec& a = specs[i];
    if (a.array == nullptr)
      return absl::InvalidArgumentError(absl::StrCat("attribute ", i, " ('", a.name,
                                                     "') has no array"));
    if (a.array->NumTuples() != n)
      return absl::InvalidArgumentError(absl::StrCat("attribute '", a.name, "' has ",
                                                     a.array->NumTuples(),
                                                     " tuples, the velocity grid has ", n));
    out.samplers.emplace_back(source.Grid(), *a.array, source.ValidMask());
    set->attribute_names.push_back(a.name.empty() ? a.array->name : a.name);
    set->attribute_components.push_back(a.array->components());
    out.stride += a.array->components();
  }
  return out;
}

// The attributes at one vertex: stride floats, NaN where a sampler is not inside.
void SampleAttributesAt(const AttributeSamplers& s, const Vec3& x, float* dst) {
  double buf[9];
  for (const field::TrilinearSampler& smp : s.samplers) {
    const int nc = smp.components();
    if (smp.Sample(x, buf) == SampleOutcome::kInside) {
      for (int k = 0; k < nc; ++k) dst[k] = float(buf[k]);
    } else {
      for (int k = 0; k < nc; ++k) dst[k] = NAN;
    }
    dst += nc;
  }
}

absl::Status CheckSizes(size_t num_seeds, const CurveParams& p) {
  if (absl::Status s = p.Validate(); !s.ok()) return s;
  if (int64_t(num_seeds) > kMaxSeeds)
    return absl::InvalidArgumentError(
        absl::StrCat("too many seeds: ", num_seeds, ", limit is ", kMaxSeeds));
  const int64_t per_seed =
      (p.integrator.max_steps + 1) * (p.direction == Direction::kBoth ? 2 : 1);
  if (int64_t(num_seeds) > p.max_total_vertices / per_seed)
    return absl::ResourceExhaustedError(absl::StrCat(
        num_seeds, " seeds x ", per_seed, " vertices each exceed max_total_vertices = ",
        p.max_total_vertices));
  return absl::OkStatus();
}

// What to do with one seed: trace it from t0 with these time limits, or not at all (a path
// line released outside the data's time range) with `untraced` as its termination.
struct SeedJob {
  bool trace = true;
  double t0 = 0.0;
  double limit_fwd = HUGE_VAL;
  double limit_bwd = HUGE_VAL;
};

// Curves traced side by side on one thread: RK4 stages of independent curves interleave
// (see CurveTracer::Rk4Lanes), each stage's cells of all lanes are prefetched before the
// first is interpolated, and curves that left the domain bisect towards the boundary one
// probe per round among the others. On the 128^3 ABC bench (1 thread, load ~7): 8 lanes
// without the prefetch 0.21 CPU-s, with it 0.14, 16 lanes 0.13.
inline constexpr int kLanes = 16;
// Seeds a thread claims at a time from the shared counter (dynamic scheduling).
inline constexpr int64_t kSeedChunk = 16;
// Lock-step rounds (each one step of up to kLanes curves) between cancellation polls besides
// the poll at every chunk claim, for few very long curves: ~1 ms of work.
inline constexpr int64_t kRoundsPerPoll = 1024;

// Traces the seeds claimed from *next on the calling thread, kLanes curves at a time, and
// hands every finished curve to commit(seed index, vertices, termination fwd, bwd) (in no
// particular order). Each curve depends only on its seed, so the result is the same for any
// thread count and lane interleaving. Polls progress->Cancelled() at every chunk claim and
// every kRoundsPerPoll rounds and returns at once when it is set (the curves in flight are
// dropped); reports finished curves to progress->AddWork() at every claim.
template <class Field, class JobFn, class CommitFn>
void TraceSeedsOnThread(const Field& field, const CurveParams& p, std::span<const Vec3> seeds,
                        Termination limit_reason, std::atomic<int64_t>* next,
                        OperationProgress* progress, JobFn&& job_of, CommitFn&& commit_curve) {
  using Tracer = CurveTracer<Field>;
  const Tracer tracer(field, p.integrator);
  const int64_t n = int64_t(seeds.size());
  const Direction dir = p.direction;
  struct Lane {
    int64_t curve = -1;  // -1: idle
    SeedJob job;
    bool backward = false;  // tracing the backward half (kBoth: the forward one follows)
    bool skip_seed = false;
    Termination fwd = Termination::kNone, bwd = Termination::kNone;
    typename Tracer::State st;
    std::vector<CurveVertex> v;
  };
  struct LaneSink {
    Lane* lane;
    void operator()(const CurveVertex& x) const {
      if (lane->skip_seed) {
        lane->skip_seed = false;  // kBoth: the seed is already there
        return;
      }
      lane->v.push_back(x);
    }
  };
  int64_t finished = 0;  // curves committed since the last AddWork
  auto commit = [&](int64_t i, std::span<const CurveVertex> v, Termination f, Termination b) {
    commit_curve(i, v, f, b);
    ++finished;
  };
  bool stop = false;  // cancelled: claim nothing more, drop the lanes
  int64_t claimed = 0, claimed_end = 0;
  auto claim = [&](int64_t* i) {
    if (stop) return false;
    if (claimed == claimed_end) {
      progress->AddWork(finished);
      finished = 0;
      if (progress->Cancelled()) {
        stop = true;
        return false;
      }
      claimed = next->fetch_add(kSeedChunk, std::memory_order_relaxed);
      if (claimed >= n) {
        claimed = claimed_end = n;
        return false;
      }
      claimed_end = std::min(n, claimed + kSeedChunk);
    }
    *i = claimed++;
    return true;
  };
  // A half ended with `why`: starts the forward half of kBoth (true while it runs) or
  // commits the curve (false).
  auto end_half = [&](Lane& l, Termination why) {
    for (;;) {
      if (!l.backward) {
        l.fwd = why;
        commit(l.curve, std::span<const CurveVertex>(l.v), l.fwd, l.bwd);
        return false;
      }
      l.bwd = why;
      if (dir == Direction::kBackward) {
        commit(l.curve, std::span<const CurveVertex>(l.v), l.fwd, l.bwd);
        return false;
      }
      std::reverse(l.v.begin(), l.v.end());
      l.skip_seed = !l.v.empty();
      l.backward = false;
      LaneSink sink{&l};
      if (tracer.Start(seeds[size_t(l.curve)], l.job.t0, 1.0, l.job.limit_fwd, limit_reason,
                       &l.st, sink, &why))
        return true;
    }
  };
  // Gives an idle or finished lane its next seed (curve = -1 when none is left).
  auto refill = [&](Lane& l) {
    int64_t i;
    while (claim(&i)) {
      l.curve = i;
      l.job = job_of(i);
      l.v.clear();
      l.fwd = l.bwd = Termination::kNone;
      l.skip_seed = false;
      if (!l.job.trace) {
        if (dir != Direction::kBackward) l.fwd = Termination::kEndOfData;
        if (dir != Direction::kForward) l.bwd = Termination::kEndOfData;
        commit(i, std::span<const CurveVertex>(), l.fwd, l.bwd);
        continue;
      }
      l.backward = dir != Direction::kForward;
      LaneSink sink{&l};
      Termination why = Termination::kNone;
      if (tracer.Start(seeds[size_t(i)], l.job.t0, l.backward ? -1.0 : 1.0,
                       l.backward ? l.job.limit_bwd : l.job.limit_fwd, limit_reason, &l.st, sink,
                       &why) ||
          end_half(l, why))
        return;
    }
    l.curve = -1;
  };
  Lane lanes[kLanes];
  for (Lane& l : lanes) {
    l.v.reserve(256);  // 16 KiB: below glibc's mmap threshold, grows when needed
    refill(l);
  }
  const bool rk4 = p.integrator.method == Method::kRK4;
  for (int64_t round = 1;; ++round) {
    if (stop || (round % kRoundsPerPoll == 0 && progress->Cancelled())) return;
    typename Tracer::State* ready[kLanes];
    Lane* ready_lane[kLanes];
    int nr = 0;
    for (Lane& l : lanes) {
      while (l.curve >= 0) {
        Termination why = Termination::kNone;
        if (l.st.bisect_it >= 0) {  // closing in on the boundary: one probe per round
          if (tracer.BisectPlan(&l.st)) {
            ready[nr] = &l.st;
            ready_lane[nr++] = &l;
            break;
          }
          LaneSink sink{&l};
          tracer.BisectEnd(&l.st, sink, &why);
          if (!end_half(l, why)) refill(l);
          continue;
        }
        if (tracer.Plan(&l.st, &why)) {
          ready[nr] = &l.st;
          ready_lane[nr++] = &l;
          break;
        }
        if (!end_half(l, why)) refill(l);
      }
    }
    if (nr == 0) {
      progress->AddWork(finished);
      return;
    }
    typename Tracer::StepOut out[kLanes];
    SampleOutcome o[kLanes];
    if (rk4 && nr > 1) {
      // Idle lanes (the last seeds) repeat lane 0's step into slots nobody reads.
      for (int j = nr; j < kLanes; ++j) ready[j] = ready[0];
      tracer.template Rk4Lanes<kLanes>(ready, out, o);
    } else {
      for (int j = 0; j < nr; ++j) o[j] = tracer.Step(ready[j], &out[j]);
    }
    for (int j = 0; j < nr; ++j) {
      Lane& l = *ready_lane[j];
      if (l.st.bisect_it >= 0) {
        tracer.BisectUpdate(&l.st, o[j], out[j]);
        continue;
      }
      LaneSink sink{&l};
      Termination why = Termination::kNone;
      if (!tracer.FinishLane(&l.st, o[j], out[j], sink, &why) && !end_half(l, why)) refill(l);
    }
  }
}

// Runs TraceSeedsOnThread on `threads` threads for every seed (streamlines or path lines).
template <class Source, class CommitFn>
void TraceAll(const Source& source, std::span<const Vec3> seeds,
              std::span<const double> seed_times, bool pathlines, const CurveParams& p,
              int threads, OperationProgress* progress, CommitFn&& commit) {
  std::atomic<int64_t> next{0};
  const int64_t n = int64_t(seeds.size());
#pragma omp parallel num_threads(threads) if (n >= 8)
  {
    if (pathlines) {
      const SourceField<Source> field{source};
      TraceSeedsOnThread(
          field, p, seeds, Termination::kEndOfData, &next, progress,
          [&](int64_t i) {
            SeedJob j;
            j.t0 = seed_times.empty() ? p.seed_time : seed_times[size_t(i)];
            j.trace = j.t0 >= source.StartTime() && j.t0 <= source.EndTime();
            j.limit_fwd = source.EndTime() - j.t0;
            j.limit_bwd = j.t0 - source.StartTime();
            return j;
          },
          commit);
    } else {
      const FrozenField<Source> field{source, p.seed_time};
      TraceSeedsOnThread(
          field, p, seeds, Termination::kMaxTime, &next, progress,
          [](int64_t) {
            SeedJob j;
            j.t0 = 0.0;
            return j;
          },
          commit);
    }
  }
}

// Dispatches once to the concrete source so the inner loop samples without virtual calls.
template <class CommitFn>
void TraceDispatch(const VelocitySource& source, std::span<const Vec3> seeds,
                   std::span<const double> seed_times, bool pathlines, const CurveParams& p,
                   int threads, OperationProgress* progress, CommitFn&& commit) {
  if (const auto* s = dynamic_cast<const SteadyVelocitySource*>(&source)) {
    TraceAll(*s, seeds, seed_times, pathlines, p, threads, progress, commit);
  } else if (const auto* u = dynamic_cast<const UnsteadyVelocitySource*>(&source)) {
    TraceAll(*u, seeds, seed_times, pathlines, p, threads, progress, commit);
  } else {
    TraceAll(source, seeds, seed_times, pathlines, p, threads, progress, commit);
  }
}

const char* StageName(bool pathlines) { return pathlines ? "path lines" : "streamlines"; }

absl::Status CheckInputs(std::span<const Vec3> seeds, std::span<const double> seed_times,
                         const CurveParams& params) {
  if (absl::Status s = CheckSizes(seeds.size(), params); !s.ok()) return s;
  if (!seed_times.empty() && seed_times.size() != seeds.size())
    return absl::InvalidArgumentError(absl::StrCat("seed_times has ", seed_times.size(),
                                                   " entries for ", seeds.size(), " seeds"));
  for (size_t i = 0; i < seed_times.size(); ++i)
    if (!std::isfinite(seed_times[i]))
      return absl::InvalidArgumentError(absl::StrCat("seed_times[", i, "] is not finite"));
  return absl::OkStatus();
}

int ThreadCount(int requested) { return requested > 0 ? requested : omp_get_max_threads(); }

absl::StatusOr<CurveSet> TraceImpl(const VelocitySource& source, std::span<const Vec3> seeds,
                                   std::span<const double> seed_times, bool pathlines,
                                   const CurveParams& params,
                                   std::span<const AttributeSpec> attributes,
                                   const OperationControl* control) {
  if (absl::Status s = CheckInputs(seeds, seed_times, params); !s.ok()) return s;
  OperationProgress progress(control, StageName(pathlines), int64_t(seeds.size()));
  if (progress.Cancelled()) return CancelledDuring(progress.stage());
  CurveSet set;
  absl::StatusOr<AttributeSamplers> attrs = MakeAttributeSamplers(source, attributes, &set);
  if (!attrs.ok()) return attrs.status();
  set.curves.resize(seeds.size());
  const size_t stride = size_t(attrs->stride);
  TraceDispatch(source, seeds, seed_times, pathlines, params, ThreadCount(params.num_threads),
                &progress,
                [&](int64_t i, std::span<const CurveVertex> v, Termination f, Termination b) {
                  Curve& c = set.curves[size_t(i)];
                  c.vertices.assign(v.begin(), v.end());
                  c.termination_forward = f;
                  c.termination_backward = b;
                  if (stride == 0) return;
                  c.attributes.resize(v.size() * stride);
                  for (size_t k = 0; k < v.size(); ++k)
                    SampleAttributesAt(*attrs, v[k].position, c.attributes.data() + k * stride);
                });
  if (progress.WasCancelled()) return CancelledDuring(progress.stage());
  progress.Report(1.0);
  return set;
}

// The PolyData of `nc` curves with `np` points in all, every array allocated (huge pages,
// first touch in parallel) but not filled; offsets[i] is curve i's first point.
mesh::PolyData AllocatePolyData(const std::vector<int64_t>& offsets,
                                const std::vector<std::string>& attribute_names,
                                const std::vector<int>& attribute_components, int threads) {
  mesh::PolyData pd;
  const size_t np = size_t(offsets.back());
  pd.points = internal::LargeVector<math::Vec3f>(np, threads);
  pd.line_offsets = offsets;
  pd.line_connectivity = internal::LargeVector<int64_t>(np, threads);
  pd.point_data.reserve(5 + attribute_names.size());
  for (const char* name : {"time", "arc_length", "seed_id", "speed"})
    pd.point_data.push_back({name, 1, internal::LargeVector<float>(np, threads)});
  pd.point_data.push_back({"velocity", 3, internal::LargeVector<float>(3 * np, threads)});
  for (size_t a = 0; a < attribute_names.size(); ++a)
    pd.point_data.push_back(
        {attribute_names[a], attribute_components[a],
         internal::LargeVector<float>(size_t(attribute_components[a]) * np, threads)});
  return pd;
}

// Cell arrays "seed_id", "termination", "termination_backward".
template <class TermFn>
void AddCellArrays(size_t nc, TermFn&& termination_of, mesh::PolyData* pd) {
  mesh::DataArray seed_cells{"seed_id", 1, {}}, term{"termination", 1, {}},
      term_b{"termination_backward", 1, {}};
  seed_cells.values.resize(nc);
  term.values.resize(nc);
  term_b.values.resize(nc);
  for (size_t i = 0; i < nc; ++i) {
    const auto [f, b] = termination_of(i);
    seed_cells.values[i] = float(i);
    term.values[i] = float(int(f));
    term_b.values[i] = float(int(b));
  }
  pd->cell_data = {std::move(seed_cells), std::move(term), std::move(term_b)};
}

// One vertex's record in the per-thread arenas of the direct PolyData path: position (3),
// time, arc length, speed, velocity (3), then the attributes, all as the PolyData stores them.
inline constexpr int kRecordBase = 9;

absl::StatusOr<mesh::PolyData> TraceToPolyDataImpl(const VelocitySource& source,
                                                   std::span<const Vec3> seeds,
                                                   std::span<const double> seed_times,
                                                   bool pathlines, const CurveParams& params,
                                                   std::span<const AttributeSpec> attributes,
                                                   const OperationControl* control) {
  if (absl::Status s = CheckInputs(seeds, seed_times, params); !s.ok()) return s;
  OperationProgress progress(control, StageName(pathlines), int64_t(seeds.size()));
  if (progress.Cancelled()) return CancelledDuring(progress.stage());
  CurveSet names;  // attribute names and components only
  absl::StatusOr<AttributeSamplers> attrs = MakeAttributeSamplers(source, attributes, &names);
  if (!attrs.ok()) return attrs.status();
  const int threads = ThreadCount(params.num_threads);
  const size_t stride = size_t(attrs->stride);
  const size_t rec = kRecordBase + stride;
  struct Slot {
    const float* records = nullptr;
    int64_t count = 0;
    Termination fwd = Termination::kNone, bwd = Termination::kNone;
  };
  const size_t nc = seeds.size();
  std::vector<Slot> slots(nc);
  std::unique_ptr<internal::FloatArena[]> arenas(new internal::FloatArena[size_t(threads)]);
  TraceDispatch(
      source, seeds, seed_times, pathlines, params, threads, &progress,
      [&](int64_t i, std::span<const CurveVertex> v, Termination f, Termination b) {
        Slot& s = slots[size_t(i)];
        s.fwd = f;
        s.bwd = b;
        s.count = int64_t(v.size());
        if (v.empty()) return;
        float* r = arenas[size_t(omp_get_thread_num())].Allocate(v.size() * rec);
        s.records = r;
        for (const CurveVertex& x : v) {
          for (int d = 0; d < 3; ++d) r[d] = float(x.position[d]);
          r[3] = float(x.time);
          r[4] = float(x.arc_length);
          r[5] = float(x.velocity.norm());
          for (int d = 0; d < 3; ++d) r[6 + d] = float(x.velocity[d]);
          if (stride) SampleAttributesAt(*attrs, x.position, r + kRecordBase);
          r += rec;
        }
      });
  if (progress.WasCancelled()) return CancelledDuring(progress.stage());  // arenas freed here
  std::vector<int64_t> offsets(nc + 1, 0);
  for (size_t i = 0; i < nc; ++i) offsets[i + 1] = offsets[i] + slots[i].count;
  mesh::PolyData pd =
      AllocatePolyData(offsets, names.attribute_names, names.attribute_components, threads);
  float* time = pd.point_data[0].values.data();
  float* arc = pd.point_data[1].values.data();
  float* seed = pd.point_data[2].values.data();
  float* speed = pd.point_data[3].values.data();
  float* vel = pd.point_data[4].values.data();
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads)
  for (int64_t i = 0; i < int64_t(nc); ++i) {
    const Slot& s = slots[size_t(i)];
    const float* r = s.records;
    for (int64_t k = 0; k < s.count; ++k, r += rec) {
      const size_t id = size_t(offsets[size_t(i)] + k);
      pd.points[id] = math::Vec3f(r[0], r[1], r[2]);
      pd.line_connectivity[id] = int64_t(id);
      time[id] = r[3];
      arc[id] = r[4];
      seed[id] = float(i);
      speed[id] = r[5];
      for (int d = 0; d < 3; ++d) vel[3 * id + d] = r[6 + d];
      const float* src = r + kRecordBase;
      for (size_t a = 0; a < names.attribute_components.size(); ++a) {
        const size_t ncomp = size_t(names.attribute_components[a]);
        std::copy(src, src + ncomp, pd.point_data[5 + a].values.data() + id * ncomp);
        src += ncomp;
      }
    }
  }
  AddCellArrays(nc, [&](size_t i) { return std::pair(slots[i].fwd, slots[i].bwd); }, &pd);
  progress.Report(1.0);
  return pd;
}

}  // namespace

absl::StatusOr<CurveSet> TraceStreamlines(const VelocitySource& source,
                                          std::span<const Vec3> seeds, const CurveParams& params,
                                          std::span<const AttributeSpec> attributes,
                                          const OperationControl* control) {
  return TraceImpl(source, seeds, {}, false, params, attributes, control);
}

absl::StatusOr<CurveSet> TracePathlines(const VelocitySource& source,
                                        std::span<const Vec3> seeds,
                                        std::span<const double> seed_times,
                                        const CurveParams& params,
                                        std::span<const AttributeSpec> attributes,
                                        const OperationControl* control) {
  return TraceImpl(source, seeds, seed_times, true, params, attributes, control);
}

absl::StatusOr<mesh::PolyData> TraceStreamlinesToPolyData(
    const VelocitySource& source, std::span<const Vec3> seeds, const CurveParams& params,
    std::span<const AttributeSpec> attributes, const OperationControl* control) {
  return TraceToPolyDataImpl(source, seeds, {}, false, params, attributes, control);
}

absl::StatusOr<mesh::PolyData> TracePathlinesToPolyData(
    const VelocitySource& source, std::span<const Vec3> seeds,
    std::span<const double> seed_times, const CurveParams& params,
    std::span<const AttributeSpec> attributes, const OperationControl* control) {
  return TraceToPolyDataImpl(source, seeds, seed_times, true, params, attributes, control);
}

mesh::PolyData ToPolyData(const CurveSet& set, int num_threads) {
  const size_t nc = set.curves.size();
  std::vector<int64_t> offsets(nc + 1, 0);
  for (size_t i = 0; i < nc; ++i)
    offsets[i + 1] = offsets[i] + int64_t(set.curves[i].vertices.size());
  const int threads = ThreadCount(num_threads);
  mesh::PolyData pd =
      AllocatePolyData(offsets, set.attribute_names, set.attribute_components, threads);
  const size_t stride = size_t(set.AttributeStride());
  float* time = pd.point_data[0].values.data();
  float* arc = pd.point_data[1].values.data();
  float* seed = pd.point_data[2].values.data();
  float* speed = pd.point_data[3].values.data();
  float* vel = pd.point_data[4].values.data();
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads)
  for (int64_t i = 0; i < int64_t(nc); ++i) {
    const Curve& c = set.curves[size_t(i)];
    for (size_t k = 0; k < c.vertices.size(); ++k) {
      const size_t id = size_t(offsets[size_t(i)]) + k;
      const CurveVertex& v = c.vertices[k];
      pd.points[id] = v.position.cast<float>();
      pd.line_connectivity[id] = int64_t(id);
      time[id] = float(v.time);
      arc[id] = float(v.arc_length);
      seed[id] = float(i);
      speed[id] = float(v.velocity.norm());
      for (int d = 0; d < 3; ++d) vel[3 * id + d] = float(v.velocity[d]);
      if (stride == 0) continue;
      const float* src = c.attributes.data() + k * stride;
      for (size_t a = 0; a < set.attribute_components.size(); ++a) {
        const size_t ncomp = size_t(set.attribute_components[a]);
        std::copy(src, src + ncomp, pd.point_data[5 + a].values.data() + id * ncomp);
        src += ncomp;
      }
    }
  }
  AddCellArrays(
      nc,
      [&](size_t i) {
        return std::pair(set.curves[i].termination_forward, set.curves[i].termination_backward);
      },
      &pd);
  return pd;
}

}  // namespace clearflow::integrate
