// Integral curves and stream surface on the 128^3 ABC field with the VTK anchor runs'
// parameters (../shared/anchors/vtk/bench_streamtracer.py, bench_streamsurface.py):
//  * 10,000 RK4 streamlines, seeds on a 100x100 grid on z = pi, step 0.05 in length units,
//    max 20 length units, 2000 steps; 1 and 2 threads; points/s with PolyData output, by the
//    server's direct route (TraceStreamlinesToPolyData) and via CurveSet + ToPolyData.
//  * the stream surface of the 100-point seed line (1, 2, pi)-(5, 2, pi): time, triangles,
//    min angle and edge-length spread.
// Prints one "key value" line per figure; bench/run_integrate_vs_vtk.sh parses them.
// Usage: integrate_bench [--repeats N] [--vtk-mode] [--keep-heap] [--long] [--direct-only]
//                        [--surface-only] [--write-surface PATH]
//   --long       also the anchors' long lines: ABC on [0, 6pi]^3 (382^3), seeds shifted by 2pi
//   --vtk-mode   curves end at the last full step (VTK) instead of on the boundary
//   --keep-heap  mallopt: no heap trimming / mmap for big blocks, as a long-running server
//                that reuses its memory would see; by default every repeat pays the page
//                faults of fresh memory (~30% of the single-thread time here)
//   --surface-only   only the stream surface (skip the streamlines)
//   --write-surface  write the 1-thread stream surface to PATH (.vtp), for
//                    bench/stream_surface_quality.py
#include <malloc.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <vector>

#include "common/field/snapshot.h"
#include "common/io/vtp_writer.h"
#include "common/integrate/integral_curves.h"
#ifndef CLEARFLOW_BENCH_NO_SURFACE
#include "common/surface/mesh_quality.h"
#include "common/surface/stream_surface.h"
#endif

namespace {

using clearflow::math::Vec3;
namespace integrate = clearflow::integrate;
namespace field = clearflow::field;

// ABC on [0, periods * 2pi]^3 with (127 periods + 1)^3 points (the anchors' spacing 2pi/127),
// computed in double and rounded once. sin/cos depend on one coordinate each: tabulated.
std::shared_ptr<field::Snapshot> AbcField(int periods) {
  const int n = 127 * periods + 1;
  auto s = std::make_shared<field::Snapshot>();
  const double h = 2.0 * M_PI / 127.0;
  s->grid = field::UniformGrid::Make({n, n, n}, {0, 0, 0}, {h, h, h});
  const double A = std::sqrt(3.0), B = std::sqrt(2.0), C = 1.0;
  std::vector<double> sn(static_cast<size_t>(n)), cs(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    sn[size_t(i)] = std::sin(i * h);
    cs[size_t(i)] = std::cos(i * h);
  }
  field::PointArray u{"velocity", field::ArrayKind::kVector, {}};
  u.values.resize(size_t(n) * n * n * 3);
#pragma omp parallel for
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        float* v = u.values.data() + 3 * (size_t(i) + size_t(n) * (size_t(j) + size_t(n) * k));
        v[0] = float(A * sn[size_t(k)] + C * cs[size_t(j)]);
        v[1] = float(B * sn[size_t(i)] + A * cs[size_t(k)]);
        v[2] = float(C * sn[size_t(j)] + B * cs[size_t(i)]);
      }
  s->arrays.push_back(std::move(u));
  return s;
}

// The anchors' 100 x 100 seeds on z = offset + pi, shifted by `offset` in x and y.
std::vector<Vec3> GridSeeds(double offset) {
  std::vector<Vec3> seeds;
  for (int j = 0; j < 100; ++j)
    for (int i = 0; i < 100; ++i)
      seeds.emplace_back(offset + (i + 0.5) * 2 * M_PI / 100, offset + (j + 0.5) * 2 * M_PI / 100,
                         offset + M_PI);
  return seeds;
}

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double CpuNow() { return double(std::clock()) / CLOCKS_PER_SEC; }  // process CPU, all threads

double g_last_cpu_s = 0.0;  // median process CPU time of the last Median() call

// Median wall time of `repeats` runs after one warm-up; the machine is shared, so the
// median CPU time is kept too (cpu/wall < 1 on one thread = waiting for a core).
template <class F>
double Median(int repeats, F&& f) {
  std::vector<double> t, c;
  f();  // warm-up
  for (int r = 0; r < std::max(1, repeats); ++r) {
    const double t0 = Now(), c0 = CpuNow();
    f();
    t.push_back(Now() - t0);
    c.push_back(CpuNow() - c0);
  }
  std::sort(t.begin(), t.end());
  std::sort(c.begin(), c.end());
  g_last_cpu_s = c[c.size() / 2];
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  bool vtk_mode = false;
  bool direct_only = false;  // profiling: only the direct PolyData route, one thread
  bool long_lines = false;
  bool surface_only = false;
  const char* write_surface = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::atoi(argv[++i]);
    if (!std::strcmp(argv[i], "--vtk-mode")) vtk_mode = true;
    if (!std::strcmp(argv[i], "--direct-only")) direct_only = true;
    if (!std::strcmp(argv[i], "--long")) long_lines = true;
    if (!std::strcmp(argv[i], "--surface-only")) surface_only = true;
    if (!std::strcmp(argv[i], "--write-surface") && i + 1 < argc) write_surface = argv[++i];
    if (!std::strcmp(argv[i], "--keep-heap")) {
      mallopt(M_TRIM_THRESHOLD, 1 << 30);
      mallopt(M_MMAP_THRESHOLD, 1 << 30);
      std::printf("keep_heap 1\n");
    }
  }
  auto snap = AbcField(1);
  auto src = integrate::SteadyVelocitySource::Make(snap);
  if (!src.ok()) {
    std::fprintf(stderr, "%s\n", src.status().ToString().c_str());
    return 1;
  }
  const std::vector<Vec3> seeds = GridSeeds(0.0);
  integrate::CurveParams p;
  p.integrator.method = integrate::Method::kRK4;
  p.integrator.step_unit = integrate::StepUnit::kLength;
  p.integrator.step_size = 0.05;
  p.integrator.max_length = 20.0;
  p.integrator.max_steps = 2000;
  p.integrator.terminal_speed = 1e-12;
  p.integrator.end_on_boundary = !vtk_mode;
  std::printf("end_on_boundary %d\n", int(p.integrator.end_on_boundary));
  if (direct_only) {
    p.num_threads = 1;
    const double s = Median(repeats, [&] { (void)integrate::TraceStreamlinesToPolyData(*src, seeds, p); });
    std::printf("direct_x1_s %.4f cpu %.4f\n", s, g_last_cpu_s);
    return 0;
  }
  for (int threads : {1, 2}) {
    if (surface_only) break;
    p.num_threads = threads;
    int64_t points = 0, lines = 0;
    const double trace_s = Median(repeats, [&] {
      auto set = integrate::TraceStreamlines(*src, seeds, p);
      points = set->NumVertices();
    });
    const double total_s = Median(repeats, [&] {
      auto set = integrate::TraceStreamlines(*src, seeds, p);
      clearflow::mesh::PolyData pd = integrate::ToPolyData(*set, threads);
      lines = 0;
      for (int64_t l = 0; l < pd.NumLines(); ++l)
        lines += pd.line_offsets[size_t(l) + 1] > pd.line_offsets[size_t(l)] + 1;
    });
    const double total_cpu_s = g_last_cpu_s;
    // The server's route: straight to PolyData, no CurveSet.
    int64_t direct_points = 0;
    const double direct_s = Median(repeats, [&] {
      auto pd = integrate::TraceStreamlinesToPolyData(*src, seeds, p);
      direct_points = pd->NumPoints();
    });
    const double direct_cpu_s = g_last_cpu_s;
    std::printf("streamlines_rk4_x%d_points %lld\n", threads, (long long)points);
    std::printf("streamlines_rk4_x%d_lines_with_2plus_points %lld\n", threads, (long long)lines);
    std::printf("streamlines_rk4_x%d_trace_s %.4f\n", threads, trace_s);
    std::printf("streamlines_rk4_x%d_total_s %.4f\n", threads, total_s);
    std::printf("streamlines_rk4_x%d_total_cpu_s %.4f\n", threads, total_cpu_s);
    std::printf("streamlines_rk4_x%d_curveset_points_per_s %.4g\n", threads,
                double(points) / total_s);
    std::printf("streamlines_rk4_x%d_direct_points %lld\n", threads, (long long)direct_points);
    std::printf("streamlines_rk4_x%d_direct_s %.4f\n", threads, direct_s);
    std::printf("streamlines_rk4_x%d_direct_cpu_s %.4f\n", threads, direct_cpu_s);
    std::printf("streamlines_rk4_x%d_points_per_s %.4g\n", threads,
                double(direct_points) / direct_s);
  }
  if (long_lines && !surface_only) {
    // The anchors' "long lines": ABC on [0, 6pi]^3 (382^3, 669 MB), seeds shifted by 2pi;
    // lines run up to the 20-unit limit. Direct PolyData route.
    auto big = AbcField(3);
    auto big_src = integrate::SteadyVelocitySource::Make(big);
    const std::vector<Vec3> big_seeds = GridSeeds(2 * M_PI);
    for (int threads : {1, 2}) {
      p.num_threads = threads;
      int64_t points = 0, max_length = 0;
      const double s = Median(repeats, [&] {
        auto pd = integrate::TraceStreamlinesToPolyData(*big_src, big_seeds, p);
        points = pd->NumPoints();
        max_length = 0;
        for (float t : pd->cell_data[1].values)
          max_length += t == float(int(integrate::Termination::kMaxLength));
      });
      std::printf("long_rk4_x%d_points %lld\n", threads, (long long)points);
      std::printf("long_rk4_x%d_lines_at_max_length %lld\n", threads, (long long)max_length);
      std::printf("long_rk4_x%d_s %.4f\n", threads, s);
      std::printf("long_rk4_x%d_cpu_s %.4f\n", threads, g_last_cpu_s);
      std::printf("long_rk4_x%d_points_per_s %.4g\n", threads, double(points) / s);
    }
  }
  // RK45 with VTK's RK45 parameters (min 0.005, max 0.5, error 1e-6), for information.
  p.integrator.method = integrate::Method::kRK45;
  p.integrator.min_step_size = 0.005;
  p.integrator.max_step_size = 0.5;
  p.integrator.abs_tolerance = 1e-6;
  p.integrator.rel_tolerance = 1e-6;
  p.num_threads = 1;
  if (!surface_only) {
    int64_t points45 = 0;
    const double rk45_s = Median(repeats, [&] {
      auto set = integrate::TraceStreamlines(*src, seeds, p);
      points45 = integrate::ToPolyData(*set, 1).NumPoints();
    });
    std::printf("streamlines_rk45_x1_points %lld\n", (long long)points45);
    std::printf("streamlines_rk45_x1_total_s %.4f\n", rk45_s);
    std::printf("streamlines_rk45_x1_total_cpu_s %.4f\n", g_last_cpu_s);
  }

#ifndef CLEARFLOW_BENCH_NO_SURFACE
  namespace surface = clearflow::surface;
  surface::StreamSurfaceParams sp;
  // VTK's parameters: RK4, 0.05 length-unit steps, 20 length units. Fronts advance by equal
  // arc length (one 0.05 RK4 step per front), the front resolution target is 0.05.
  sp.integrator.method = integrate::Method::kRK4;
  sp.integrator.step_unit = integrate::StepUnit::kLength;
  sp.integrator.step_size = 0.05;
  sp.integrator.max_steps = 2000;
  sp.front_advance = surface::FrontAdvance::kArcLength;
  sp.front_step_length = 0.05;
  sp.max_length = 20.0;
  sp.max_edge_length = 0.05;
  sp.max_vertices = 5'000'000;
  const std::vector<Vec3> line = {Vec3(1, 2, M_PI), Vec3(5, 2, M_PI)};
  absl::StatusOr<surface::SeedingCurve> curve = surface::SeedingCurve::FromPolyline(line, 100);
  for (int threads : {1, 2}) {
    sp.num_threads = threads;
    absl::StatusOr<surface::IntegralSurface> s;
    const double ss_s = Median(repeats, [&] { s = surface::StreamSurface(*src, *curve, sp); });
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.status().ToString().c_str());
      return 1;
    }
    const surface::MeshQuality q = surface::ComputeQuality(s->mesh, sp.max_edge_length);
    std::printf("streamsurface_x%d_s %.4f\n", threads, ss_s);
    std::printf("streamsurface_x%d_cpu_s %.4f\n", threads, g_last_cpu_s);
    std::printf("streamsurface_x%d_triangles %zu\n", threads, s->mesh.triangles.size());
    std::printf("streamsurface_x%d_points %lld\n", threads, (long long)s->mesh.NumPoints());
    std::printf("streamsurface_area %.4f\n", q.area);
    std::printf("streamsurface_min_angle_deg %.3f\n", q.min_angle_deg);
    std::printf("streamsurface_angle_p01_deg %.3f\n", q.angle_p01_deg);
    std::printf("streamsurface_angle_median_deg %.3f\n", q.angle_median_deg);
    std::printf("streamsurface_max_edge_over_target %.3f\n", q.max_edge_over_target);
    std::printf("streamsurface_edge_p05_p95_over_target %.3f %.3f\n", q.edge_p05_over_target,
                q.edge_p95_over_target);
    if (write_surface != nullptr && threads == 1) {
      if (absl::Status w = clearflow::io::WriteVtp(s->mesh, write_surface); !w.ok()) {
        std::fprintf(stderr, "%s\n", w.ToString().c_str());
        return 1;
      }
    }
  }
#endif
  return 0;
}
