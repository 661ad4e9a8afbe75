// The symmetric Hausdorff matrix (Paper E's streamline dissimilarity) on the anchor's polylines:
// n = 1024 curves of m = 500 points, the fast exact matrix on 1 and 2 threads against the brute
// force on 2 threads (checked bitwise equal), then n = 2000 x 500 fast only. Compare with
// ../shared/anchors/algos/RESULTS.md sec. 3 (scipy's directed_hausdorff, the OpenMP brute force).
//
//   hausdorff_bench [--input POLYLINES.bin] [--n 1024] [--m 500] [--big-n 2000] [--no-brute]
//
// Curves: bench_hausdorff.py's generator (smooth random walk, start uniform in the unit cube,
// direction d <- normalize(d + 3 sqrt(h) N(0, I)), length 1.5 over m points), on std::mt19937_64
// with seed 20240611: the same kind of curves, not numpy's bits. --input reads the anchor's own
// binary (int32 n; n times int32 m_i and m_i x 3 float64, little endian; write_bin() there).
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "common/seeding/hausdorff.h"

namespace {

using clearflow::seeding::CurveSet;

CurveSet Generate(int n, int m, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::normal_distribution<double> normal(0, 1);
  const double h = 1.5 / (m - 1);
  CurveSet curves;
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    pts.clear();
    Eigen::Vector3d p(uniform(rng), uniform(rng), uniform(rng));
    Eigen::Vector3d d(normal(rng), normal(rng), normal(rng));
    d.normalize();
    pts.push_back(p);
    for (int k = 1; k < m; ++k) {
      d += 3.0 * std::sqrt(h) * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      d.normalize();
      p += h * d;
      pts.push_back(p);
    }
    curves.Add(pts);
  }
  return curves;
}

bool ReadAnchorBinary(const std::string& path, CurveSet& curves) {
  std::ifstream in(path, std::ios::binary);
  int32_t n = 0;
  if (!in.read(reinterpret_cast<char*>(&n), 4) || n < 0) return false;
  std::vector<double> buf;
  for (int32_t i = 0; i < n; ++i) {
    int32_t m = 0;
    if (!in.read(reinterpret_cast<char*>(&m), 4) || m < 0) return false;
    buf.resize(3 * size_t(m));
    if (!in.read(reinterpret_cast<char*>(buf.data()), std::streamsize(8 * buf.size()))) return false;
    std::vector<Eigen::Vector3d> pts;
    for (int32_t k = 0; k < m; ++k) pts.emplace_back(buf[3 * k], buf[3 * k + 1], buf[3 * k + 2]);
    curves.Add(pts);
  }
  return true;
}

double CpuSeconds() {  // user + system time of the process, all threads
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec) + double(u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_stime.tv_usec);
}

struct Timing {
  double wall_s = 0, cpu_s = 0;
  Eigen::MatrixXd h;
};

template <typename F>
Timing Time(const char* label, int64_t n, F&& run) {
  Timing t;
  const double c0 = CpuSeconds();
  const auto w0 = std::chrono::steady_clock::now();
  absl::StatusOr<Eigen::MatrixXd> h = run();
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  t.cpu_s = CpuSeconds() - c0;
  if (!h.ok()) {
    std::fprintf(stderr, "%s: %s\n", label, std::string(h.status().message()).c_str());
    std::exit(1);
  }
  t.h = std::move(*h);
  const double pairs = double(n) * double(n - 1) / 2;
  std::printf("  %-34s wall %8.3f s  cpu %8.3f s  (cpu/wall %.2f, %.2f us/pair wall)\n", label, t.wall_s,
              t.cpu_s, t.cpu_s / t.wall_s, 1e6 * t.wall_s / pairs);
  std::fflush(stdout);
  return t;
}

void Stats(const Eigen::MatrixXd& h) {
  std::vector<double> v;
  for (int64_t i = 0; i < h.rows(); ++i)
    for (int64_t j = i + 1; j < h.cols(); ++j) v.push_back(h(i, j));
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  std::printf("  off-diagonal H min / median / max: %.3f / %.3f / %.3f\n", v.front(), v[v.size() / 2],
              v.back());
}

}  // namespace

int main(int argc, char** argv) {
  int n = 1024, m = 500, big_n = 2000;
  bool brute = true;
  std::string input;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "missing value for %s\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--n") {
      n = std::atoi(value());
    } else if (a == "--m") {
      m = std::atoi(value());
    } else if (a == "--big-n") {
      big_n = std::atoi(value());
    } else if (a == "--input") {
      input = value();
    } else if (a == "--no-brute") {
      brute = false;
    } else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  double load[1] = {0};
  getloadavg(load, 1);
  std::printf("hausdorff_bench: %d OpenMP threads available, load average (1 min) %.2f\n",
              omp_get_max_threads(), load[0]);

  CurveSet curves;
  if (!input.empty()) {
    if (!ReadAnchorBinary(input, curves)) {
      std::fprintf(stderr, "cannot read %s\n", input.c_str());
      return 1;
    }
    n = int(curves.size());
    std::printf("n = %d curves, %zu points (from %s)\n", n, curves.points.size(), input.c_str());
  } else {
    curves = Generate(n, m, 20240611);
    std::printf("n = %d curves x m = %d points (generated, seed 20240611)\n", n, m);
  }
  using clearflow::seeding::HausdorffMatrix;
  using clearflow::seeding::HausdorffMatrixBruteForce;
  const Timing fast1 = Time("fast (early break), 1 thread", n, [&] { return HausdorffMatrix(curves, 1); });
  const Timing fast2 = Time("fast (early break), 2 threads", n, [&] { return HausdorffMatrix(curves, 2); });
  bool same = fast1.h.size() == fast2.h.size() &&
              std::memcmp(fast1.h.data(), fast2.h.data(), sizeof(double) * size_t(fast1.h.size())) == 0;
  if (brute) {
    const Timing bf2 =
        Time("brute force (one pass), 2 threads", n, [&] { return HausdorffMatrixBruteForce(curves, 2); });
    same = same && std::memcmp(fast1.h.data(), bf2.h.data(), sizeof(double) * size_t(bf2.h.size())) == 0;
    std::printf("  brute force 2 threads / fast 2 threads: %.1fx wall, %.1fx cpu\n",
                bf2.wall_s / fast2.wall_s, bf2.cpu_s / fast2.cpu_s);
    std::printf("  brute force 2 threads / fast 1 thread:  %.1fx wall\n", bf2.wall_s / fast1.wall_s);
  }
  std::printf("  matrices bitwise equal: %s\n", same ? "yes" : "NO");
  if (n == 1024 && (m == 500 || !input.empty()))
    std::printf(
        "  anchors (RESULTS.md, quiet machine): scipy 169.4 s -> %.0fx; OpenMP brute force 2 threads "
        "24.2 s -> %.1fx (fast, 2 threads, wall)\n",
        169.369 / fast2.wall_s, 24.201 / fast2.wall_s);
  Stats(fast2.h);

  if (big_n > 0 && input.empty()) {
    const CurveSet big = Generate(big_n, m, 20240611 + 1);
    std::printf("n = %d curves x m = %d points (generated, seed 20240612)\n", big_n, m);
    const Timing big2 = Time("fast (early break), 2 threads", big_n, [&] { return HausdorffMatrix(big, 2); });
    Stats(big2.h);
  }
  return same ? 0 : 1;
}
