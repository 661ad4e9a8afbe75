// Hierarchical splitting (Paper C) timings: the complexity field and the best-cut choice of a
// ~100k-triangle surface (the target: under 200 ms on both cores, the thesis's
// interactive rate), then a whole three-level split (target: under 1 s), per stage, on 1 and
// all threads. Surfaces: a synthetic Archimedean scroll of 98,540 triangles (3 turns, time
// along the spiral, q along the axis) and any .vtp given on the command line (a stream surface
// written by `clearflow stream-surface --out`).
//   build/bin/split_bench [surface.vtp ...]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "common/io/vtp_reader.h"
#include "common/splitting/complexity.h"
#include "common/splitting/cut_search.h"
#include "common/splitting/split_tree.h"
#include "tests/unit/splitting/test_surfaces.h"

namespace {

using namespace clearflow;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void Run(const std::string& name, const mesh::PolyData& surface) {
  absl::StatusOr<splitting::SurfacePiece> piece = splitting::PieceFromPolyData(surface, name);
  if (!piece.ok()) {
    std::printf("%s: %s\n", name.c_str(), std::string(piece.status().message()).c_str());
    return;
  }
  Eigen::Vector3d lo, hi;
  splitting::PieceBounds(*piece, &lo, &hi);
  const Eigen::Vector3d pivot = 0.5 * (lo + hi);
  std::printf("%s: %zu triangles, %zu points\n", name.c_str(), piece->triangles.size(), piece->points.size());
  for (int threads : {1, omp_get_max_threads()}) {
    std::vector<double> complexity_s, search_s, split_s;
    splitting::SplitTree last;
    for (int rep = 0; rep < 5; ++rep) {
      auto t = Clock::now();
      const std::vector<double> c = *splitting::ComputeComplexity(*piece, pivot, threads);
      complexity_s.push_back(Seconds(t));
      t = Clock::now();
      const splitting::CutSearch best = splitting::FindBestCut(*piece, c, true, true, 64, threads);
      search_s.push_back(Seconds(t));
      (void)best;
      splitting::SplitParams p;
      p.levels = 3;
      p.threads = threads;
      t = Clock::now();
      last = *splitting::SplitSurface(surface, p);
      split_s.push_back(Seconds(t));
    }
    const double c = Median(complexity_s), s = Median(search_s);
    std::printf(
        "  %d thread(s): complexity %.1f ms + best cut %.1f ms = %.1f ms | three-level split %.1f ms "
        "(%zu nodes; complexity %.1f, search %.1f, cut %.1f ms of the last run) [median of 5]\n",
        threads, 1e3 * c, 1e3 * s, 1e3 * (c + s), 1e3 * Median(split_s), last.nodes.size(),
        1e3 * last.complexity_seconds, 1e3 * last.search_seconds, 1e3 * last.cut_seconds);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Run("scroll (synthetic)", splitting::testing::Scroll(0.2, 1.0, 3.0, 1700, 30, 1.0));
  for (int i = 1; i < argc; ++i) {
    absl::StatusOr<mesh::PolyData> m = io::ReadVtp(argv[i]);
    if (!m.ok()) {
      std::printf("%s: %s\n", argv[i], std::string(m.status().message()).c_str());
      return 1;
    }
    Run(argv[i], *m);
  }
  return 0;
}
