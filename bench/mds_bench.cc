// Classical MDS (Paper E's streamline embedding), n ~ 2000 into k = 5 dimensions, median seconds
// on 1 and 2 threads for three inputs:
//   swiss   the anchor's input kind (../shared/anchors/algos/mds/bench_mds.py): geodesic
//           distances (10-NN graph, Dijkstra) on a noisy swiss roll, n = 2000, on
//           std::mt19937_64 (the same kind of matrix, not numpy's bits)
//   euclid  Euclidean distances of 2000 random points of R^10 (normal, spreads 1..10)
//   abc     the real case: Hausdorff matrix of 45 x 45 = 2025 streamlines of the ABC flow seeded
//           on a seeding plane (RK4, 200 points each)
// and, with --spectrum, the share of the positive spectrum of B that k = 1..10 keeps (a dense
// decomposition, seconds). Compare with RESULTS.md's classical/eigsh rows (n = 2000, k = 5).
//
//   mds_bench [--n 2000] [--k 5] [--repeat 7] [--spectrum]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <queue>
#include <random>
#include <string>
#include <vector>

#include "Eigen/Eigenvalues"
#include "common/analytic/analytic_flow.h"
#include "common/seeding/hausdorff.h"
#include "common/seeding/mds.h"
#include "common/seeding/seeding_plane.h"

namespace {

using clearflow::seeding::ClassicalMds;
using clearflow::seeding::MdsResult;

Eigen::MatrixXd SwissRollGeodesic(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::normal_distribution<double> normal(0, 1);
  std::vector<Eigen::Vector3d> p(size_t(n), Eigen::Vector3d::Zero());
  for (auto& q : p) {
    const double t = 1.5 * M_PI * (1 + 2 * uniform(rng));
    q = Eigen::Vector3d(t * std::cos(t), 10 * uniform(rng), t * std::sin(t));
    q += 0.2 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  }
  constexpr int kKnn = 10;
  std::vector<std::vector<std::pair<int, double>>> adj(static_cast<size_t>(n));
  std::vector<std::pair<double, int>> order(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) order[size_t(j)] = {(p[size_t(i)] - p[size_t(j)]).norm(), j};
    std::partial_sort(order.begin(), order.begin() + kKnn + 1, order.end());
    for (int a = 1; a <= kKnn; ++a) {
      adj[size_t(i)].push_back({order[size_t(a)].second, order[size_t(a)].first});
      adj[size_t(order[size_t(a)].second)].push_back({i, order[size_t(a)].first});
    }
  }
  Eigen::MatrixXd d(n, n);
#pragma omp parallel for schedule(dynamic)
  for (int s = 0; s < n; ++s) {
    std::vector<double> dist(size_t(n), INFINITY);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    dist[size_t(s)] = 0;
    queue.push({0, s});
    while (!queue.empty()) {
      auto [du, u] = queue.top();
      queue.pop();
      if (du > dist[size_t(u)]) continue;
      for (auto [v, w] : adj[size_t(u)])
        if (du + w < dist[size_t(v)]) {
          dist[size_t(v)] = du + w;
          queue.push({du + w, v});
        }
    }
    for (int t = 0; t < n; ++t) d(t, s) = dist[size_t(t)];
  }
  if (!d.allFinite()) std::fprintf(stderr, "swiss: the 10-NN graph is not connected\n");
  const Eigen::MatrixXd sym = 0.5 * (d + d.transpose());
  d = sym;
  d.diagonal().setZero();
  return d;
}

Eigen::MatrixXd RandomEuclidean(int n, int dim, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  Eigen::MatrixXd p(dim, n);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < dim; ++c) p(c, i) = normal(rng) * (1.0 + c);
  Eigen::MatrixXd d(n, n);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) d(i, j) = (p.col(i) - p.col(j)).norm();
  return d;
}

Eigen::MatrixXd AbcHausdorff(int lattice, int points) {
  using namespace clearflow;
  const analytic::AnalyticFlow* flow = analytic::FindAnalyticFlow("abc");
  const Eigen::Vector3d centre(3.0, 3.0, 3.0);
  auto plane = seeding::MakeSeedingPlane(centre, flow->Velocity(centre, 0), 1.0, lattice);
  if (!plane.ok()) return {};
  const std::vector<Eigen::Vector3d> seeds = plane->Nodes();
  std::vector<std::vector<Eigen::Vector3d>> lines(seeds.size());
  const double h = 0.02;
#pragma omp parallel for schedule(dynamic)
  for (size_t s = 0; s < seeds.size(); ++s) {
    Eigen::Vector3d x = seeds[s];
    auto v = [&](const Eigen::Vector3d& q) { return flow->Velocity(q, 0).normalized(); };
    lines[s].push_back(x);
    for (int step = 1; step < points; ++step) {  // unit-speed RK4: arc length (points-1) h
      const Eigen::Vector3d k1 = v(x), k2 = v(x + 0.5 * h * k1), k3 = v(x + 0.5 * h * k2),
                            k4 = v(x + h * k3);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      lines[s].push_back(x);
    }
  }
  seeding::CurveSet curves;
  for (const auto& l : lines) curves.Add(l);
  auto d = seeding::HausdorffMatrix(curves);
  return d.ok() ? *d : Eigen::MatrixXd();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void Run(const char* name, const Eigen::MatrixXd& d, int k, int repeat, bool spectrum) {
  std::printf("%s: n = %ld, k = %d\n", name, long(d.rows()), k);
  MdsResult last;
  for (int threads : {1, 2}) {
    std::vector<double> times;
    for (int r = 0; r < repeat; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      auto mds = ClassicalMds(d, k, threads);
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (!mds.ok()) {
        std::printf("  error: %s\n", std::string(mds.status().message()).c_str());
        return;
      }
      last = *std::move(mds);
    }
    std::printf("  %d thread%s: median %.4f s (min %.4f, max %.4f, %d runs)\n", threads,
                threads > 1 ? "s" : " ", Median(times),
                *std::min_element(times.begin(), times.end()),
                *std::max_element(times.begin(), times.end()), repeat);
  }
  std::printf("  dimensions %d, eigenvalues", last.dimensions);
  for (int c = 0; c < last.dimensions; ++c) std::printf(" %.6g", last.eigenvalues[c]);
  std::printf("\n  stress-1 %.5f, captured ||B||_F^2 share %.5f\n", last.stress_relative,
              last.captured_fraction);
  if (!spectrum) return;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(clearflow::seeding::DoubleCentre(d),
                                                       Eigen::EigenvaluesOnly);
  const Eigen::VectorXd all = dense.eigenvalues().reverse();
  double positive = 0, negative = 0;
  for (double l : all) (l > 0 ? positive : negative) += std::abs(l);
  std::printf("  dense check: top-k max |dl| / l1 = %.2e; negative mass %.4f of |spectrum|\n",
              (all.head(last.dimensions) - last.eigenvalues).cwiseAbs().maxCoeff() / all[0],
              negative / (positive + negative));
  std::printf("  share of the positive spectrum kept by k:");
  double sum = 0;
  for (int c = 0; c < 10 && c < all.size(); ++c) {
    sum += std::max(0.0, all[c]);
    std::printf(" %d:%.4f", c + 1, sum / positive);
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  int n = 2000, k = 5, repeat = 7;
  bool spectrum = false;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--n") && a + 1 < argc)
      n = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--k") && a + 1 < argc)
      k = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--repeat") && a + 1 < argc)
      repeat = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--spectrum"))
      spectrum = true;
    else {
      std::fprintf(stderr, "usage: mds_bench [--n 2000] [--k 5] [--repeat 7] [--spectrum]\n");
      return 2;
    }
  }
  std::printf("OpenMP max threads %d\n", omp_get_max_threads());
  Run("swiss (10-NN geodesic, the anchor's kind)", SwissRollGeodesic(n, 20240611), k, repeat,
      spectrum);
  Run("euclid (random R^10)", RandomEuclidean(n, 10, 1), k, repeat, spectrum);
  const int lattice = int(std::lround(std::sqrt(double(n))));
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::MatrixXd abc = AbcHausdorff(lattice, 200);
  std::printf("(abc: %d x %d streamlines traced + Hausdorff in %.2f s)\n", lattice, lattice,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  if (abc.size()) Run("abc (Hausdorff of seeding-plane streamlines)", abc, k, repeat, spectrum);
  return 0;
}
