// Visibility figures (common/visibility, Embree) at 1024x768 on the render benchmark's mesh (the
// anchor's 1.02 M-triangle ABC isosurface with --mesh-raw, else a 1 M-triangle torus): the BVH
// build, one view and a 26-view set, rays/s, on all cores (OpenMP) or --threads N.
// bench/run_visibility_vs_vtk.sh runs it next to VTK's vtkModifiedBSPTree on the same rays.
//   visibility_bench [--mesh-raw F] [--views 26] [--repeats 3] [--threads N] [--dump-rays F --stride S]
// --dump-rays writes every S-th pixel's centre ray (origin, direction, t_near, t_far: 8 float32)
// and our crossing count (int32) of the one view, for the VTK side to count on the same rays.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "common/view/view_sphere.h"
#include "common/visibility/view_figures.h"

namespace {

using Clock = std::chrono::steady_clock;
using clearflow::mesh::PolyData;
namespace visibility = clearflow::visibility;
namespace view = clearflow::view;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// bench/run_render_vs_vtk.sh's raw mesh: int32 vertices, triangles; float32 xyz, normals; int32 ids.
bool LoadRawMesh(const char* path, PolyData& g) {
  std::ifstream f(path, std::ios::binary);
  int32_t counts[2];
  if (!f.read(reinterpret_cast<char*>(counts), sizeof counts)) return false;
  std::vector<float> xyz(3 * static_cast<size_t>(counts[0]));
  std::vector<float> normals(xyz.size());
  std::vector<int32_t> ids(3 * static_cast<size_t>(counts[1]));
  if (!f.read(reinterpret_cast<char*>(xyz.data()), std::streamsize(xyz.size() * 4)) ||
      !f.read(reinterpret_cast<char*>(normals.data()), std::streamsize(normals.size() * 4)) ||
      !f.read(reinterpret_cast<char*>(ids.data()), std::streamsize(ids.size() * 4)))
    return false;
  for (size_t p = 0; p < xyz.size(); p += 3) g.points.emplace_back(xyz[p], xyz[p + 1], xyz[p + 2]);
  for (size_t t = 0; t < ids.size(); t += 3) g.triangles.push_back({ids[t], ids[t + 1], ids[t + 2]});
  return true;
}

// 1000 x 500 quads of a torus (R = 1, r = 0.4): 1 M triangles, as the render bench's fallback.
PolyData Torus() {
  PolyData g;
  const int nu = 1000, nv = 500;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
      g.points.emplace_back(float((1 + 0.4 * std::cos(v)) * std::cos(u)), float((1 + 0.4 * std::cos(v)) * std::sin(u)),
                            float(0.4 * std::sin(v)));
    }
  auto id = [&](int i, int j) { return int64_t((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      g.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      g.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return g;
}

}  // namespace

int main(int argc, char** argv) {
  const char* mesh_raw = nullptr;
  const char* dump = nullptr;
  int views = 26, repeats = 3, stride = 8, width = 1024, height = 768;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--mesh-raw") mesh_raw = next();
    else if (a == "--views") views = std::atoi(next());
    else if (a == "--repeats") repeats = std::max(1, std::atoi(next()));
    else if (a == "--threads") omp_set_num_threads(std::atoi(next()));
    else if (a == "--dump-rays") dump = next();
    else if (a == "--stride") stride = std::max(1, std::atoi(next()));
    else {
      std::fprintf(stderr, "unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  PolyData mesh;
  const char* what = "1M-triangle torus";
  if (mesh_raw != nullptr && LoadRawMesh(mesh_raw, mesh)) {
    what = "ABC isosurface (anchor)";
  } else {
    if (mesh_raw != nullptr) std::fprintf(stderr, "cannot read %s; using the torus\n", mesh_raw);
    mesh = Torus();
  }
  std::printf("mesh: %s, %zu vertices, %zu triangles; %dx%d; %d threads\n", what, mesh.points.size(),
              mesh.triangles.size(), width, height, omp_get_max_threads());

  const visibility::SceneItem items[] = {{"mesh", &mesh}};
  const auto b0 = Clock::now();
  auto scene = visibility::RayScene::Build(items);
  const double build = Seconds(b0, Clock::now());
  if (!scene.ok()) {
    std::fprintf(stderr, "%s\n", std::string(scene.status().message()).c_str());
    return 1;
  }
  std::printf("BVH build (Embree, robust): %.3f s\n", build);

  // The render benchmark's camera: azimuth 30, elevation 25, the bounds fitted.
  view::Camera camera;
  camera.FitToBounds(scene->fit_lo(), scene->fit_hi(), float(width) / float(height));
  const double pixels = double(width) * height;
  double best = 1e9;
  visibility::ViewFigures one;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    auto f = visibility::ComputeViewFigures(*scene, camera, width, height);
    best = std::min(best, Seconds(t0, Clock::now()));
    one = *f;
  }
  std::printf("one view: %.3f s (best of %d) = %.2f M rays/s (2 rays per pixel: all crossings + area sample); "
              "coverage %.4f, depth complexity mean %.3f max %.0f, visible area fraction %.4f\n",
              best, repeats, 2 * pixels / best / 1e6, one.coverage, one.depth_complexity_mean,
              one.depth_complexity_max, one.items[0].visible_area_fraction);
  std::printf("one view + BVH build: %.3f s\n", best + build);

  const auto s0 = Clock::now();
  std::vector<visibility::ViewFigures> set;
  for (const view::ViewAngles& a : view::FibonacciViews(views)) {
    view::Camera c = camera;
    c.azimuth_deg = a.azimuth_deg;
    c.elevation_deg = a.elevation_deg;
    set.push_back(*visibility::ComputeViewFigures(*scene, c, width, height));
  }
  const double set_seconds = Seconds(s0, Clock::now());
  const visibility::ViewFigures mean = visibility::MeanFigures(set);
  std::printf("%d views: %.3f s = %.3f s/view, %.2f M rays/s; mean coverage %.4f, depth complexity mean %.3f, "
              "visible area fraction %.4f\n",
              views, set_seconds, set_seconds / views, 2 * pixels * views / set_seconds / 1e6, mean.coverage,
              mean.depth_complexity_mean, mean.items[0].visible_area_fraction);

  if (dump != nullptr) {
    const view::PixelRays rays(camera, width, height,
                               view::FitDepthRange(camera, scene->vertex_lo(), scene->vertex_hi()));
    std::ofstream out(dump, std::ios::binary);
    std::vector<visibility::Hit> hits;
    int64_t n = 0;
    double dump_seconds = 0;
    for (int y = stride / 2; y < height; y += stride)
      for (int x = stride / 2; x < width; x += stride) {
        const view::Ray ray = rays.At(x, y);
        const auto t0 = Clock::now();
        scene->AllHits(ray, hits);
        dump_seconds += Seconds(t0, Clock::now());
        const float record[8] = {ray.origin.x(), ray.origin.y(), ray.origin.z(), ray.direction.x(),
                                 ray.direction.y(), ray.direction.z(), ray.t_near, ray.t_far};
        const int32_t count = int32_t(hits.size());
        out.write(reinterpret_cast<const char*>(record), sizeof record);
        out.write(reinterpret_cast<const char*>(&count), sizeof count);
        ++n;
      }
    std::printf("dumped %lld rays (every %d-th pixel) to %s; our all-crossings query on them, one thread: "
                "%.2f us/ray, %.3f M rays/s\n",
                (long long)n, stride, dump, 1e6 * dump_seconds / double(n), double(n) / dump_seconds / 1e6);
  }
  return 0;
}
