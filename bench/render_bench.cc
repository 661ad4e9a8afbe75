// Render benchmark (not a test): frames/s of the headless renderer at 1024x768 for the VTK anchor
// scenes (anchors/vtk/RESULTS.md rows 4a-4c), time to first frame and PNG encode time.
//   clearflow_render_bench [--frames N] [--case all|glyphs|mesh|oit|png|ttff|one|expanded] [--png-dir D]
//                          [--mesh-raw F] [--points-raw F]   (the anchor's own geometry, see below)
//                          [--lighting auto|pixel|vertex] [--size WxH] [--gradient] [--no-subpixel-cull]
//                          [--impostors auto|always|never] [--flush-triangles N]
// `--case ttff` is meant to run in a fresh process: it times context creation + shader
// compilation + scene upload + the first frame, from the start of main().
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "server/render/primitives.h"
#include "server/render/heap_policy.h"
#include "server/render/mesh_order.h"
#include "server/render/renderer.h"
#include "server/render/subpixel_cull.h"

namespace {

using clearflow::render::Camera;
using clearflow::render::Renderer;
using clearflow::render::RenderSettings;
using clearflow::render::Scene;
using clearflow::render::Vec3f;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// Process CPU time (all threads, llvmpipe's rasterizer threads included).
double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The VTK anchor's glyph scene (bench_render.py): `count` uniform random points in [0, 2pi]^3, ABC
// velocity, arrows scaled uniformly by 0.08 |u| (thickness 0.65 x length, so the head radius
// matches vtkArrowSource's 0.1), coloured by |u| over [0, 3.5].
Scene Arrows(size_t count) {
  Scene s;
  clearflow::render::GlyphSet g;
  g.kind = clearflow::render::GlyphKind::kArrow;
  g.range_max = 3.5f;
  std::mt19937 rng(2024);
  std::uniform_real_distribution<float> uni(0.0f, 2 * std::numbers::pi_v<float>);
  for (size_t n = 0; n < count; ++n) {
    const Vec3f p(uni(rng), uni(rng), uni(rng));
    const float a = std::sqrt(3.0f), b = std::sqrt(2.0f);
    const Vec3f u(a * std::sin(p.z()) + std::cos(p.y()), b * std::sin(p.x()) + a * std::cos(p.z()),
                  std::sin(p.y()) + b * std::cos(p.x()));
    const float len = 0.08f * u.norm();
    g.instances.push_back(clearflow::render::ArrowGlyph(p, u, 0.08f, 0.65f * len, {1, 1, 1, 1}));
    g.scalars.push_back(u.norm());
  }
  s.glyphs.push_back(std::move(g));
  return s;
}

// The same arrows expanded on the CPU into one static mesh (what a non-instanced path draws).
Scene ExpandedArrows(const Scene& arrows, int sides) {
  Scene s;
  clearflow::render::TriangleMesh m;
  for (const auto& g : arrows.glyphs[0].instances) {
    const Eigen::Matrix3f r = g.rotation.toRotationMatrix();
    const unsigned base = static_cast<unsigned>(m.positions.size());
    auto add = [&](float rad, float z) {
      for (int k = 0; k < sides; ++k) {
        const float a = 2 * std::numbers::pi_v<float> * k / sides;
        const Vec3f local(rad * std::cos(a) * g.scale.x(), rad * std::sin(a) * g.scale.y(), z * g.scale.z());
        m.positions.push_back(g.position + r * local);
      }
    };
    add(0.06f, 0);
    add(0.06f, 0.7f);
    add(0.16f, 0.7f);
    m.positions.push_back(g.position + r * Vec3f(0, 0, g.scale.z()));
    const unsigned u = static_cast<unsigned>(sides);
    for (unsigned k = 0; k < u; ++k) {
      const unsigned k1 = (k + 1) % u;
      m.triangles.push_back({base + k, base + k1, base + u + k});
      m.triangles.push_back({base + k1, base + u + k1, base + u + k});
      m.triangles.push_back({base + 2 * u + k, base + 2 * u + k1, base + 3 * u});
    }
  }
  s.meshes.push_back(std::move(m));
  return s;
}

// Raw little-endian files written by run_render_vs_vtk.sh from the anchor's own data, so both
// renderers draw the same geometry:
//   mesh:   int32 nv, int32 nt, float32 xyz[nv], float32 normals[nv], int32 tri[nt][3]
//   points: int32 n, float32 xyz[n], float32 velocity[n]
std::vector<char> ReadAll(const char* path) {
  std::vector<char> data;
  std::FILE* f = std::fopen(path, "rb");
  if (f == nullptr) return data;
  char buf[1 << 16];
  for (size_t n; (n = std::fread(buf, 1, sizeof(buf), f)) > 0;) data.insert(data.end(), buf, buf + n);
  std::fclose(f);
  return data;
}

bool LoadRawMesh(const char* path, Scene& s) {
  const std::vector<char> d = ReadAll(path);
  if (d.size() < 8) return false;
  std::int32_t nv = 0, nt = 0;
  std::memcpy(&nv, d.data(), 4);
  std::memcpy(&nt, d.data() + 4, 4);
  if (nv < 0 || nt < 0 || d.size() != 8 + 24 * static_cast<size_t>(nv) + 12 * static_cast<size_t>(nt)) return false;
  clearflow::render::TriangleMesh m;
  m.positions.resize(static_cast<size_t>(nv));
  m.normals.resize(static_cast<size_t>(nv));
  m.triangles.resize(static_cast<size_t>(nt));
  std::memcpy(static_cast<void*>(m.positions.data()), d.data() + 8, 12 * static_cast<size_t>(nv));
  std::memcpy(static_cast<void*>(m.normals.data()), d.data() + 8 + 12 * static_cast<size_t>(nv), 12 * static_cast<size_t>(nv));
  std::memcpy(m.triangles.data(), d.data() + 8 + 24 * static_cast<size_t>(nv), 12 * static_cast<size_t>(nt));
  m.coloring.flat_color = {1.0f, 1.0f, 1.0f, 1.0f};
  s.meshes.clear();
  s.meshes.push_back(std::move(m));
  return true;
}

bool LoadRawPoints(const char* path, Scene& s) {
  const std::vector<char> d = ReadAll(path);
  if (d.size() < 4) return false;
  std::int32_t n = 0;
  std::memcpy(&n, d.data(), 4);
  if (n < 0 || d.size() != 4 + 24 * static_cast<size_t>(n)) return false;
  clearflow::render::GlyphSet g;
  g.kind = clearflow::render::GlyphKind::kArrow;
  g.range_max = 3.5f;
  for (std::int32_t i = 0; i < n; ++i) {
    Vec3f p, u;
    std::memcpy(p.data(), d.data() + 4 + 12 * static_cast<size_t>(i), 12);
    std::memcpy(u.data(), d.data() + 4 + 12 * static_cast<size_t>(n) + 12 * static_cast<size_t>(i), 12);
    g.instances.push_back(clearflow::render::ArrowGlyph(p, u, 0.08f, 0.65f * 0.08f * u.norm(), {1, 1, 1, 1}));
    g.scalars.push_back(u.norm());
  }
  s.glyphs.clear();
  s.glyphs.push_back(std::move(g));
  return true;
}

const char* g_mesh_raw = nullptr;    // --mesh-raw
const char* g_points_raw = nullptr;  // --points-raw

// 1,000,000-triangle torus (1000 x 500 quads), coloured by angle.
// (or the anchor's 1.02 M-triangle ABC isosurface with --mesh-raw).
Scene Mesh(float opacity) {
  Scene s;
  if (g_mesh_raw == nullptr || !LoadRawMesh(g_mesh_raw, s)) {
    if (g_mesh_raw != nullptr) std::fprintf(stderr, "cannot read %s; using the torus\n", g_mesh_raw);
    s.meshes.push_back(clearflow::render::MakeTorus(Vec3f::Zero(), 1.0f, 0.4f, 1000, 500));
  }
  s.meshes[0].opacity = opacity;
  return s;
}

Scene Glyphs() {
  Scene s;
  if (g_points_raw != nullptr && LoadRawPoints(g_points_raw, s)) return s;
  if (g_points_raw != nullptr) std::fprintf(stderr, "cannot read %s; using own points\n", g_points_raw);
  return Arrows(100000);
}

// As the anchor: fit the bounds, elevation 25, azimuth 30, zoom 1.2 for glyphs.
Camera Fit(const clearflow::render::PreparedScene& p, float zoom) {
  Camera cam;
  cam.elevation_deg = 25;
  cam.azimuth_deg = 30;
  cam.FitToBounds(p.bounds_min(), p.bounds_max(), 1024.0f / 768.0f, 1.0f);
  cam.distance /= zoom;
  return cam;
}

const char* g_png_dir = nullptr;  // --png-dir: save the last frame of each case

int g_width = 1024, g_height = 768;
clearflow::render::Lighting g_lighting = clearflow::render::Lighting::kAuto;  // --lighting auto|pixel|vertex
clearflow::render::RenderSettings::Impostors g_impostors = clearflow::render::RenderSettings::Impostors::kAuto;  // --impostors
bool g_subpixel_cull = true;  // --no-subpixel-cull: draw every triangle (subpixel_cull.h), to measure it
size_t g_flush_triangles = clearflow::render::RenderSettings{}.software_flush_triangles;  // --flush-triangles (0: one draw)
bool g_gradient = false;  // --gradient: the default gradient background (what the server draws)
int g_msaa = 0;  // the VTK anchors ran without MSAA; --case msaa measures 4x  // --size WxH (diagnostics: fill- vs vertex-bound)

RenderSettings Settings() {
  RenderSettings s;
  s.width = g_width;
  s.height = g_height;
  s.msaa_samples = g_msaa;
  s.lighting = g_lighting;
  s.subpixel_culling = g_subpixel_cull;
  s.software_flush_triangles = g_flush_triangles;
  s.glyph_impostors = g_impostors;
  if (!g_gradient) s.background_top = s.background_bottom = {0.1f, 0.1f, 0.15f, 1};
  return s;
}

int RunFrames(Renderer& r, const char* label, const Scene& scene, int frames, float zoom, const char* png_name) {
  const auto t0 = Clock::now();
  auto prepared = r.Prepare(scene);
  if (!prepared.ok()) {
    std::fprintf(stderr, "%s: %s\n", label, std::string(prepared.status().message()).c_str());
    return 1;
  }
  const auto t1 = Clock::now();
  Camera cam = Fit(**prepared, zoom);
  const auto t2 = Clock::now();
  auto first = r.Render(**prepared, cam, Settings());  // warm-up (lazy driver work)
  const double first_s = Seconds(t2, Clock::now());
  if (!first.ok()) {
    std::fprintf(stderr, "%s: %s\n", label, std::string(first.status().message()).c_str());
    return 1;
  }
  std::vector<double> times;
  double culled = 0;
  const double cpu0 = CpuSeconds();
  for (int f = 0; f < frames; ++f) {
    cam.Orbit(1.0f, 0.0f);  // +1 degree azimuth per frame, as the VTK anchor
    const auto a = Clock::now();
    auto frame = r.Render(**prepared, cam, Settings());  // includes glFinish-equivalent RGBA read-back
    times.push_back(Seconds(a, Clock::now()));
    if (!frame.ok()) return 1;
    culled += static_cast<double>(frame->culled_triangles);
    if (f + 1 == frames && g_png_dir != nullptr) {
      auto png = clearflow::render::EncodePng(frame->image);
      std::FILE* out = std::fopen((std::string(g_png_dir) + "/" + png_name + ".png").c_str(), "wb");
      if (png.ok() && out != nullptr) std::fwrite(png->data(), 1, png->size(), out);
      if (out != nullptr) std::fclose(out);
    }
  }
  const double cpu_per_frame = (CpuSeconds() - cpu0) / frames;
  std::sort(times.begin(), times.end());
  const double median = times[times.size() / 2];
  std::printf("%-36s tri %8zu  upload %.3f s  first frame %.3f s  median frame %.4f s -> %5.2f fps  "
              "(min %.4f s, CPU %.3f s/frame, %.0f%% of the triangles culled as sub-pixel)\n",
              label, (*prepared)->triangle_count(), Seconds(t0, t1), first_s, median, 1.0 / median, times.front(),
              cpu_per_frame, 100.0 * culled / frames / static_cast<double>((*prepared)->triangle_count()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  clearflow::render::KeepFreedHeapMapped();  // as the server does (heap_policy.h)
  int frames = 20;
  std::string which = "all";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--case") && i + 1 < argc) which = argv[++i];
    else if (!std::strcmp(argv[i], "--png-dir") && i + 1 < argc) g_png_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--mesh-raw") && i + 1 < argc) g_mesh_raw = argv[++i];
    else if (!std::strcmp(argv[i], "--size") && i + 1 < argc) std::sscanf(argv[++i], "%dx%d", &g_width, &g_height);
    else if (!std::strcmp(argv[i], "--points-raw") && i + 1 < argc) g_points_raw = argv[++i];
    else if (!std::strcmp(argv[i], "--gradient")) g_gradient = true;
    else if (!std::strcmp(argv[i], "--no-subpixel-cull")) g_subpixel_cull = false;
    else if (!std::strcmp(argv[i], "--flush-triangles") && i + 1 < argc) g_flush_triangles = std::strtoul(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--impostors") && i + 1 < argc) {
      const std::string mode = argv[++i];
      using Impostors = clearflow::render::RenderSettings::Impostors;
      g_impostors = mode == "always" ? Impostors::kAlways : mode == "never" ? Impostors::kNever : Impostors::kAuto;
    }
    else if (!std::strcmp(argv[i], "--lighting") && i + 1 < argc) {
      const std::string mode = argv[++i];
      g_lighting = mode == "pixel"    ? clearflow::render::Lighting::kPerPixel
                   : mode == "vertex" ? clearflow::render::Lighting::kPerVertex
                                      : clearflow::render::Lighting::kAuto;
    }
  }
  if (which == "ttff") {
    // Scene data is built before the clock starts (as the anchor, whose data exists before its
    // first Render); timed: EGL context + shader compilation + upload + first frame + read-back.
    const Scene glyphs = Glyphs(), mesh = Mesh(1.0f);
    const auto t0 = Clock::now();
    auto renderer = Renderer::Create();
    if (!renderer.ok()) return 1;
    const auto t1 = Clock::now();
    auto prepared = (*renderer)->Prepare(glyphs);
    if (!prepared.ok()) return 1;
    auto frame = (*renderer)->Render(**prepared, Fit(**prepared, 1.2f), Settings());
    const auto t2 = Clock::now();
    auto prepared_mesh = (*renderer)->Prepare(mesh);
    if (!frame.ok() || !prepared_mesh.ok()) return 1;
    auto frame2 = (*renderer)->Render(**prepared_mesh, Fit(**prepared_mesh, 1.0f), Settings());
    const auto t3 = Clock::now();
    if (!frame2.ok()) return 1;
    std::printf("ttff: context + all shaders %.3f s; first 100k-glyph frame at %.3f s after start "
                "(upload + draw + read-back %.3f s); then 1M-tri mesh upload + frame %.3f s  [%s]\n",
                Seconds(t0, t1), Seconds(t0, t2), Seconds(t1, t2), Seconds(t2, t3),
                (*renderer)->info().gl_renderer.c_str());
    return 0;
  }
  auto renderer = Renderer::Create();
  if (!renderer.ok()) {
    std::fprintf(stderr, "renderer: %s\n", std::string(renderer.status().message()).c_str());
    return 1;
  }
  Renderer& r = **renderer;
  std::printf("renderer: %s | %s | %s\n", r.info().gl_renderer.c_str(), r.info().gl_version.c_str(),
              r.info().platform.c_str());
  int rc = 0;
  if (which == "all" || which == "glyphs") rc |= RunFrames(r, "4a 100k arrow glyphs (instanced)", Glyphs(), frames, 1.2f, "glyphs");
  if (which == "one") rc |= RunFrames(r, "1 arrow (fixed per-frame cost)", Arrows(1), frames, 1.0f, "one");
  if (which == "expanded") rc |= RunFrames(r, "100k arrows as one static mesh", ExpandedArrows(Arrows(100000), 6), frames, 1.2f, "expanded");
  if (which == "cull") {
    // The CPU culling pass alone (subpixel_cull.h) on the mesh in its upload (Morton) order, under
    // the first frame's camera: its cost per frame, coverage-only and with the hidden test.
    const Scene scene = Mesh(1.0f);
    const auto& mesh = scene.meshes[0];
    const clearflow::render::LocalityOrder order = clearflow::render::OrderForLocality(mesh.positions, mesh.triangles);
    std::vector<Vec3f> positions(mesh.positions.size());
    for (size_t i = 0; i < positions.size(); ++i) positions[i] = mesh.positions[order.old_of_new[i]];
    auto prepared = r.Prepare(scene);
    if (!prepared.ok()) return 1;
    auto frame = r.Render(**prepared, Fit(**prepared, 1.0f), Settings());
    if (!frame.ok()) return 1;
    const Eigen::Matrix4f view_proj = frame->projection * frame->view;
    clearflow::render::CullScratch scratch;
    std::vector<unsigned> kept;
    // threads 0: as the renderer runs it (one part per hardware thread); 1: its CPU cost.
    for (const int threads : {0, 1}) {
      for (const bool hidden : {false, true}) {
        std::vector<double> times;
        size_t n = 0;
        for (int f = 0; f < std::max(frames, 5); ++f) {
          const auto a = Clock::now();
          n = clearflow::render::KeepCoveringTriangles(view_proj, g_width, g_height, positions, order.triangles, kept,
                                                       scratch, hidden, threads);
          times.push_back(Seconds(a, Clock::now()));
        }
        std::sort(times.begin(), times.end());
        std::printf("cull pass %-22s %-9s %zu of %zu triangles kept, median %.2f ms (min %.2f)\n",
                    hidden ? "(coverage + hidden)" : "(coverage only)", threads == 1 ? "1 thread" : "all", n,
                    order.triangles.size(), 1e3 * times[times.size() / 2], 1e3 * times.front());
      }
    }
    return rc;
  }
  if (which == "all" || which == "mesh") rc |= RunFrames(r, "4b 1M-tri mesh opaque", Mesh(1.0f), frames, 1.0f, "mesh");
  if (which == "all" || which == "oit") rc |= RunFrames(r, "4c 1M-tri mesh opacity 0.5 (WBOIT)", Mesh(0.5f), frames, 1.0f, "mesh_oit");
  if (which == "all" || which == "msaa") {
    g_msaa = 4;
    rc |= RunFrames(r, "4b mesh opaque, 4x MSAA", Mesh(1.0f), frames, 1.0f, "mesh_msaa");
    g_msaa = 0;
  }
  if (which == "all" || which == "png") {
    const Scene scene = Mesh(1.0f);
    auto frame = r.Render(scene, [] { Camera c; c.distance = 4.5f; return c; }(), Settings());
    if (!frame.ok()) return 1;
    for (int level : {1, 6}) {
      std::vector<double> times;
      size_t bytes = 0;
      for (int i = 0; i < 10; ++i) {
        const auto a = Clock::now();
        auto png = clearflow::render::EncodePng(frame->image, {.compression_level = level});
        times.push_back(Seconds(a, Clock::now()));
        bytes = png.ok() ? png->size() : 0;
      }
      std::sort(times.begin(), times.end());
      std::printf("PNG encode 1024x768 RGB, level %d, SUB filter: median %.4f s, %zu bytes\n", level,
                  times[times.size() / 2], bytes);
    }
  }
  return rc;
}
