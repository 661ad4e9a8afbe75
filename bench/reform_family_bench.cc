// Family reformation (Paper D): 20 members of ~10k triangles each, reformed (one member per
// thread), stacked and summarized per point, as ReformFamily runs it; the target is
// under 2 s on both cores. The members are synthetic but shaped like a rolling time-surface
// family: a 71 x 71 sheet rolled up a little more at each member (angle 0.9 pi t v) with a
// bulge that grows with t (so it is doubly curved: no isometric layout exists), the same
// vertices in the same order in every member, and a scalar `speed` to summarize.
//   build/bin/reform_family_bench [members] [n]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <vector>

#include <omp.h>

#include "common/reform/family_reformation.h"
#include "common/reform/point_statistics.h"

namespace {

using clearflow::mesh::PolyData;

PolyData Member(int n, double t) {
  PolyData m;
  const double pi = std::numbers::pi;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = double(i) / (n - 1), v = double(j) / (n - 1);
      const double angle = 0.9 * pi * t * v + 1e-3;
      const double radius = (1.0 + 0.25 * t * std::sin(pi * u)) / (0.9 * pi * t + 1e-3);
      m.points.emplace_back(float(2 * u), float(radius * std::sin(angle)),
                            float(radius * (1 - std::cos(angle))));
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int64_t a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  auto& speed = m.PointArray("speed", 1);
  for (size_t p = 0; p < m.points.size(); ++p)
    speed.values[p] = float(1 + t * m.points[p].y() * m.points[p].z());
  return m;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int members = argc > 1 ? std::atoi(argv[1]) : 20;
  const int n = argc > 2 ? std::atoi(argv[2]) : 71;
  std::vector<PolyData> family;
  std::vector<double> times;
  for (int k = 0; k < members; ++k) {
    times.push_back(double(k + 1) / members);
    family.push_back(Member(n, times.back()));
  }
  std::vector<const PolyData*> pointers;
  for (const PolyData& m : family) pointers.push_back(&m);
  std::printf("reform_family_bench: %d members x %zu triangles, %d threads\n", members,
              family[0].triangles.size(), omp_get_max_threads());
  for (int repeat = 0; repeat < 3; ++repeat) {
    const auto start = std::chrono::steady_clock::now();
    auto reformed = clearflow::reform::ReformFamilyMembers(pointers, times, {}, {});
    if (!reformed.ok()) {
      std::fprintf(stderr, "%s\n", std::string(reformed.status().message()).c_str());
      return 1;
    }
    const double reform_s = Seconds(start);
    const auto stats_start = std::chrono::steady_clock::now();
    auto stats = clearflow::reform::ComputePointStatistics(family, "speed");
    auto glyphs = clearflow::reform::StatisticsGlyphSet(family.back(), *stats, 12);
    const double stats_s = Seconds(stats_start);
    int iterations = 0;
    double worst = 0;
    for (const auto& m : reformed->members) {
      iterations += m.reformation.iterations;
      worst = std::max(worst, m.distortion.area_symmetric_mean);
    }
    std::printf("  repeat %d: reform + stack %.3f s, statistics + glyphs %.3f s, total %.3f s;"
                " %d iterations in all, worst area sym. mean %.4f, %zu box plots\n",
                repeat, reform_s, stats_s, Seconds(start), iterations, worst,
                glyphs.ok() ? glyphs->verts.size() : size_t(0));
  }
  return 0;
}
