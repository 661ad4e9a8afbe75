// Times the planar reformation (ARAP from an LSCM start, Paper D) on the CGAL anchor's meshes
// (../shared/anchors/algos/meshes: wavy100, scroll, scroll_bulge; wavy300 from the anchor's
// gen_meshes.py, passed as a path) and prints, per mesh, the median of --repeats runs:
//   iterations, seconds per iteration, total, LSCM (with the topology check), factorization,
//   the anchor's distortion figures, flips, the final ARAP energy, and for a mesh with a
//   NAME_ideal_uv.txt beside it the vertex error against that exact unrolling (rigid alignment,
//   reflection allowed)
// and "RESULT key=value" lines for scripts (bench/run_reform_vs_cgal.sh).
//
// Usage: reform_bench [--repeats 3] [--threads 0 (automatic: ReformParams::num_threads)]
//                     [MESH.vtp|MESH.off ...]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "common/io/vtp_reader.h"
#include "common/reform/arap_reformation.h"
#include "common/reform/distortion.h"

#ifndef CLEARFLOW_SHARED_DIR
#define CLEARFLOW_SHARED_DIR "../shared"
#endif

namespace {

using namespace clearflow;

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "reform_bench: %s\n", what.c_str());
  std::exit(1);
}

// The anchor's OFF files: "OFF", counts, x y z per vertex, "3 a b c" per face.
mesh::PolyData ReadOff(const std::string& path) {
  std::ifstream in(path);
  std::string magic;
  int64_t nv = 0, nf = 0, ne = 0;
  if (!(in >> magic >> nv >> nf >> ne) || magic != "OFF") Fail(path + ": not an OFF file");
  mesh::PolyData s;
  s.points.resize(size_t(nv));
  for (auto& p : s.points) {
    double x, y, z;
    if (!(in >> x >> y >> z)) Fail(path + ": short vertex list");
    p = {float(x), float(y), float(z)};
  }
  s.triangles.resize(size_t(nf));
  for (auto& t : s.triangles) {
    int n = 0;
    if (!(in >> n >> t[0] >> t[1] >> t[2]) || n != 3) Fail(path + ": not a triangle mesh");
  }
  return s;
}

mesh::PolyData ReadMesh(const std::string& path) {
  if (path.size() > 4 && path.substr(path.size() - 4) == ".off") return ReadOff(path);
  auto s = io::ReadVtp(path);
  if (!s.ok()) Fail(std::string(s.status().message()));
  return *std::move(s);
}

std::string Stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  return name.substr(0, name.find_last_of('.'));
}

std::vector<Eigen::Vector2d> ReadIdeal(const std::string& mesh_path) {
  const size_t dot = mesh_path.find_last_of('.');
  std::ifstream in(mesh_path.substr(0, dot) + "_ideal_uv.txt");
  std::vector<Eigen::Vector2d> uv;
  double u, v;
  while (in >> u >> v) uv.emplace_back(u, v);
  return uv;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

void Run(const std::string& path, int repeats, int threads) {
  const mesh::PolyData surface = ReadMesh(path);
  reform::ReformParams params;
  params.num_threads = threads;
  std::vector<double> total, conformal, factor, iterate;
  reform::Reformation r;
  for (int k = 0; k < repeats; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    auto result = reform::ReformPlanar(surface, params);
    total.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (!result.ok()) Fail(path + ": " + std::string(result.status().message()));
    r = *std::move(result);
    conformal.push_back(r.seconds_conformal);
    factor.push_back(r.seconds_factorization);
    iterate.push_back(r.seconds_iterations);
  }
  const reform::DistortionFigures d = reform::MeasureDistortion(surface, r.uv);
  const std::vector<Eigen::Vector2d> ideal = ReadIdeal(path);
  std::string vs_ideal = "-";
  reform::AlignmentError err{-1, -1};
  if (ideal.size() == r.uv.size()) {
    err = reform::RigidAlignmentError(r.uv, ideal, /*allow_reflection=*/true);
    char b[64];
    std::snprintf(b, sizeof b, "%.5f / %.5f", err.rms, err.max);
    vs_ideal = b;
  }
  const std::string name = Stem(path);
  std::printf(
      "| %s | %lld / %zu | %d%s | %.4f | %.3f | %.3f | %.3f | %.4f / %.4f / %.4f | "
      "%.4f / %.4f | %.4f / %.4f | %lld | %.4g | %s |\n",
      name.c_str(), (long long)surface.NumPoints(), surface.triangles.size(), r.iterations,
      r.converged ? "" : " (cap)", Median(iterate) / r.iterations, Median(total), Median(conformal),
      Median(factor), d.area_ratio_mean, d.area_ratio_min, d.area_ratio_max, d.area_symmetric_mean,
      d.area_symmetric_max, d.conformal_mean, d.conformal_max, (long long)d.flips, r.energy,
      vs_ideal.c_str());
  std::printf(
      "RESULT mesh=%s threads=%d total_s=%.6f conformal_s=%.6f factor_s=%.6f "
      "iterations_s=%.6f iterations=%d area_sym_mean=%.6f area_sym_max=%.6f "
      "conformal_mean=%.6f conformal_max=%.6f flips=%lld energy=%.6g ideal_rms=%.6g "
      "ideal_max=%.6g\n",
      name.c_str(), threads, Median(total), Median(conformal), Median(factor), Median(iterate),
      r.iterations, d.area_symmetric_mean, d.area_symmetric_max, d.conformal_mean, d.conformal_max,
      (long long)d.flips, r.energy, err.rms, err.max);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 3, threads = 0;
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
      threads = std::max(0, std::atoi(argv[++i]));
    } else if (argv[i][0] == '-') {
      Fail(std::string("unknown option ") + argv[i] +
           "; usage: reform_bench [--repeats N] [--threads T] [MESH.vtp|MESH.off ...]");
    } else {
      meshes.push_back(argv[i]);
    }
  }
  if (meshes.empty())
    for (const char* name : {"wavy100", "scroll", "scroll_bulge"})
      meshes.push_back(std::string(CLEARFLOW_SHARED_DIR) + "/anchors/algos/meshes/" + name +
                       ".vtp");
  if (threads > 0) {
    std::printf("ClearFlow planar reformation (ARAP from LSCM), %d thread(s), median of %d\n",
                threads, repeats);
  } else {
    std::printf(
        "ClearFlow planar reformation (ARAP from LSCM), automatic threads (one per %lld "
        "triangles, at most %d), median of %d\n",
        (long long)reform::kTrianglesPerThread, omp_get_max_threads(), repeats);
  }
  std::printf(
      "| mesh | V / F | iters | s/iter | total s | LSCM s | factor s | area ratio mean / "
      "min / max | area sym. mean / max | conformal mean / max | flips | energy | vs exact "
      "unrolling RMS / max |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& m : meshes) Run(m, repeats, threads);
  return 0;
}
