#include "common/integrate/particle_family.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/integrate/curve_tracer.h"
#include "common/integrate/operation_progress.h"

namespace clearflow::integrate {

absl::Status FamilyParams::Validate(size_t num_seeds) const {
  if (absl::Status s = integrator.Validate(); !s.ok()) return s;
  if (num_seeds == 0) return absl::InvalidArgumentError("a particle family needs seeds");
  if (release_times.empty() || output_times.empty())
    return absl::InvalidArgumentError("release_times and output_times must not be empty");
  for (const std::vector<double>* v : {&release_times, &output_times})
    for (size_t i = 0; i < v->size(); ++i) {
      if (!std::isfinite((*v)[i]))
        return absl::InvalidArgumentError(absl::StrCat("time ", i, " is not finite"));
      if (i > 0 && !((*v)[i] > (*v)[i - 1]))
        return absl::InvalidArgumentError(
            absl::StrCat(v == &release_times ? "release_times" : "output_times",
                         " must increase strictly; entry ", i, " is ", (*v)[i]));
    }
  if (output_times.front() < release_times.front())
    return absl::InvalidArgumentError(absl::StrCat("output time ", output_times.front(),
                                                   " precedes the first release at ",
                                                   release_times.front()));
  if (num_threads < 0) return absl::InvalidArgumentError("num_threads must be >= 0");
  const double values =
      double(num_seeds) * double(release_times.size()) * double(output_times.size());
  if (values > double(kMaxFamilyValues))
    return absl::ResourceExhaustedError(absl::StrCat(
        num_seeds, " seeds x ", release_times.size(), " releases x ", output_times.size(),
        " outputs exceed the limit of ", kMaxFamilyValues, " particle positions"));
  return absl::OkStatus();
}

namespace {

struct Particle {
  Vec3 x;
  Vec3 u;
  double t;
  double arc = 0.0;
  double elapsed = 0.0;  // since release
  int64_t steps = 0;
  Termination why = Termination::kNone;
  bool alive = true;
};

// Moves p from p.t to t_to along its path line; it dies at the first stopping rule that
// fires before t_to (its own max_time / max_length, the end of the data, the domain...).
template <class Source>
void Advance(const Source& source, const IntegratorParams& ip, double t_to, Particle* p) {
  if (!p->alive || t_to <= p->t) return;
  double limit = t_to - p->t;
  bool to_target = true;
  Termination reason = Termination::kMaxTime;
  if (ip.max_time - p->elapsed < limit) {
    limit = ip.max_time - p->elapsed;
    to_target = false;
  }
  if (source.EndTime() - p->t < limit) {
    limit = source.EndTime() - p->t;
    to_target = false;
    reason = Termination::kEndOfData;
  }
  IntegratorParams local = ip;
  local.max_time = HUGE_VAL;  // the limit above covers it
  local.max_length = ip.max_length - p->arc;
  const SourceField<Source> field{source};
  CurveTracer<SourceField<Source>> tracer(field, local);
  CurveVertex last{p->x, p->u, p->t, 0.0};
  const double t_start = p->t;
  const Termination why = tracer.Trace(
      p->x, p->t, 1.0, [&](const CurveVertex& v) { last = v; }, limit, reason);
  p->elapsed += last.time - t_start;
  p->arc += last.arc_length;
  p->x = last.position;
  p->u = last.velocity;
  p->t = last.time;
  if (why == reason && to_target) {
    p->t = t_to;  // exact, whatever the rounding of the summed steps
    return;
  }
  p->alive = false;
  p->why = why;
}

// Particles advanced between two cancellation polls inside a parallel advance.
constexpr int64_t kParticlesPerPoll = 64;

// The snapshots, or an empty vector once progress says the operation was cancelled (polled
// per release / output step and every kParticlesPerPoll particles; progress is output times
// done / output times).
template <class Source>
std::vector<FamilySnapshot> Run(const Source& source, std::span<const Vec3> seeds,
                                const FamilyParams& fp, OperationProgress* progress) {
  const int threads = fp.num_threads > 0 ? fp.num_threads : omp_get_max_threads();
  std::vector<Particle> particles;
  std::vector<FamilySnapshot> out;
  size_t next_release = 0;
  const size_t ns = seeds.size();
  for (double t_out : fp.output_times) {
    // Advance to each release time up to t_out, releasing rows on the way, then to t_out.
    for (;;) {
      const bool release = next_release < fp.release_times.size() &&
                           fp.release_times[next_release] <= t_out;
      const double t_to = release ? fp.release_times[next_release] : t_out;
      const int64_t n = int64_t(particles.size());
      if (progress->Cancelled()) return {};
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads) if (n >= 64)
      for (int64_t i = 0; i < n; ++i) {
        // Once cancelled, the remaining iterations only test the shared flag.
        if (i % kParticlesPerPoll == 0 ? progress->Cancelled() : progress->WasCancelled())
          continue;
        Advance(source, fp.integrator, t_to, &particles[size_t(i)]);
      }
      if (progress->WasCancelled()) return {};
      if (!release) break;
      for (size_t s = 0; s < ns; ++s) {
        Particle p{seeds[s], Vec3::Zero(), t_to};
        const SampleOutcome o = source.Sample(p.x, p.t, &p.u);
        if (o != SampleOutcome::kInside) {
          p.alive = false;
          p.why = TerminationFromOutcome(o);
        }
        particles.push_back(p);
      }
      ++next_release;
    }
    FamilySnapshot snap;
    snap.time = t_out;
    snap.rows = int64_t(next_release);
    for (const Particle& p : particles) {
      snap.positions.push_back(p.x);
      snap.velocities.push_back(p.u);
      snap.alive.push_back(p.alive ? 1 : 0);
      snap.termination.push_back(p.alive ? Termination::kNone : p.why);
    }
    out.push_back(std::move(snap));
    progress->Report(double(out.size()) / double(fp.output_times.size()));
  }
  return out;
}

}  // namespace

absl::StatusOr<std::vector<FamilySnapshot>> AdvectFamily(const VelocitySource& source,
                                                         std::span<const Vec3> seeds,
                                                         const FamilyParams& params,
                                                         const OperationControl* control) {
  if (absl::Status s = params.Validate(seeds.size()); !s.ok()) return s;
  OperationProgress progress(control, kFamilyStage);
  if (progress.Cancelled()) return CancelledDuring(kFamilyStage);
  std::vector<FamilySnapshot> out;
  if (const auto* s = dynamic_cast<const SteadyVelocitySource*>(&source)) {
    out = Run(*s, seeds, params, &progress);
  } else if (const auto* u = dynamic_cast<const UnsteadyVelocitySource*>(&source)) {
    out = Run(*u, seeds, params, &progress);
  } else {
    out = Run(source, seeds, params, &progress);
  }
  if (progress.WasCancelled()) return CancelledDuring(kFamilyStage);
  return out;
}

namespace {

void AddPoint(mesh::PolyData* pd, const Vec3& x) { pd->points.push_back(x.cast<float>()); }

}  // namespace

absl::StatusOr<std::vector<mesh::PolyData>> TimeLines(const VelocitySource& source,
                                                      std::span<const Vec3> curve_points,
                                                      const FamilyParams& params,
                                                      const OperationControl* control) {
  if (curve_points.size() < 2)
    return absl::InvalidArgumentError(absl::StrCat("a seeding curve needs >= 2 points, got ",
                                                   curve_points.size()));
  FamilyParams p = params;
  if (p.release_times.size() > 1)
    p.release_times.erase(p.release_times.begin() + 1, p.release_times.end());
  absl::StatusOr<std::vector<FamilySnapshot>> fam = AdvectFamily(source, curve_points, p, control);
  if (!fam.ok()) return fam.status();
  std::vector<mesh::PolyData> out;
  const size_t n = curve_points.size();
  for (const FamilySnapshot& s : *fam) {
    mesh::PolyData pd;
    std::vector<float> q, t;
    std::vector<int64_t> run;
    for (size_t i = 0; i < n; ++i) {
      // A particle that died stays where it ended; the line breaks there.
      if (s.alive[i]) {
        run.push_back(pd.NumPoints());
        AddPoint(&pd, s.positions[i]);
        q.push_back(float(double(i) / double(n - 1)));
        t.push_back(float(s.time));
      }
      if ((!s.alive[i] || i + 1 == n) && !run.empty()) {
        pd.AddLine(run);
        run.clear();
      }
    }
    pd.point_data.push_back({"q", 1, std::move(q)});
    pd.point_data.push_back({"time", 1, std::move(t)});
    out.push_back(std::move(pd));
  }
  return out;
}

absl::StatusOr<std::vector<mesh::PolyData>> StreakLines(const VelocitySource& source,
                                                        std::span<const Vec3> seeds,
                                                        const FamilyParams& params,
                                                        const OperationControl* control) {
  absl::StatusOr<std::vector<FamilySnapshot>> fam = AdvectFamily(source, seeds, params, control);
  if (!fam.ok()) return fam.status();
  std::vector<mesh::PolyData> out;
  const size_t ns = seeds.size();
  for (const FamilySnapshot& s : *fam) {
    mesh::PolyData pd;
    std::vector<float> release, time, seed_id;
    for (size_t i = 0; i < ns; ++i) {
      std::vector<int64_t> ids;
      for (int64_t k = s.rows - 1; k >= 0; --k) {
        const size_t id = size_t(k) * ns + i;
        if (!s.alive[id]) continue;
        ids.push_back(pd.NumPoints());
        AddPoint(&pd, s.positions[id]);
        release.push_back(float(params.release_times[size_t(k)]));
        time.push_back(float(s.time));
        seed_id.push_back(float(i));
      }
      pd.AddLine(ids);
    }
    pd.point_data.push_back({"release_time", 1, std::move(release)});
    pd.point_data.push_back({"time", 1, std::move(time)});
    pd.point_data.push_back({"seed_id", 1, std::move(seed_id)});
    out.push_back(std::move(pd));
  }
  return out;
}

}  // namespace clearflow::integrate
