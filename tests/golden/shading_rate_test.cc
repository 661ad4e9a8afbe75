// Mesh upload order (mesh_order.h) and the per-vertex / per-pixel lighting choice (shading_rate.h):
// the reorder keeps every triangle and improves vertex reuse; per-vertex lighting of a finely
// tessellated mesh gives the per-pixel image; kAuto picks it only where triangles are tiny.
#include <algorithm>
#include <limits>
#include <memory>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "golden_env.h"
#include "server/render/mesh_order.h"
#include "server/render/primitives.h"
#include "server/render/shading_rate.h"
#include "test_scenes.h"

namespace clearflow::golden {
namespace {

using render::Vec3f;

// A triangle as its three positions, rotated so the smallest vertex comes first (winding kept).
std::array<std::array<float, 3>, 3> Canonical(const std::vector<Vec3f>& pos, const std::array<unsigned, 3>& t) {
  std::array<std::array<float, 3>, 3> c;
  for (size_t k = 0; k < 3; ++k) c[k] = {pos[t[k]].x(), pos[t[k]].y(), pos[t[k]].z()};
  const size_t first = static_cast<size_t>(std::min_element(c.begin(), c.end()) - c.begin());
  std::rotate(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(first), c.end());
  return c;
}

TEST(MeshOrder, KeepsEveryTriangleAndImprovesVertexReuse) {
  render::TriangleMesh torus = render::MakeTorus(Vec3f::Zero(), 1.0f, 0.4f, 200, 100);  // 40,000 triangles
  // Shuffle the triangles: a worst case for the vertex cache.
  std::mt19937 rng(7);
  std::shuffle(torus.triangles.begin(), torus.triangles.end(), rng);
  const double before = render::SimulatedVertexFetchesPerTriangle(torus.triangles);
  const render::LocalityOrder order = render::OrderForLocality(torus.positions, torus.triangles);
  ASSERT_EQ(order.triangles.size(), torus.triangles.size());
  ASSERT_EQ(order.old_of_new.size(), torus.positions.size());
  // old_of_new is a permutation.
  std::vector<unsigned> sorted = order.old_of_new;
  std::sort(sorted.begin(), sorted.end());
  for (size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
  // Same triangles (as positions, same winding).
  std::vector<Vec3f> moved(torus.positions.size());
  for (size_t v = 0; v < moved.size(); ++v) moved[v] = torus.positions[order.old_of_new[v]];
  std::multiset<std::array<std::array<float, 3>, 3>> a, b;
  for (const auto& t : torus.triangles) a.insert(Canonical(torus.positions, t));
  for (const auto& t : order.triangles) b.insert(Canonical(moved, t));
  EXPECT_TRUE(a == b);
  const double after = render::SimulatedVertexFetchesPerTriangle(order.triangles);
  // 2 triangles per vertex on a torus: ideal 0.5 per triangle; a shuffled order refetches ~3.
  EXPECT_GT(before, 2.0);
  EXPECT_LT(after, 0.8);
}

TEST(MeshOrder, UnusedVerticesGoLast) {
  const std::vector<Vec3f> pos = {Vec3f(0, 0, 0), Vec3f(9, 9, 9), Vec3f(1, 0, 0), Vec3f(0, 1, 0)};
  const render::LocalityOrder order = render::OrderForLocality(pos, {{0, 2, 3}});
  ASSERT_EQ(order.old_of_new.size(), 4u);
  EXPECT_EQ(order.old_of_new.back(), 1u);
  EXPECT_EQ(order.triangles[0], (std::array<unsigned, 3>{0, 1, 2}));
}

TEST(ShadingRate, PixelsPerUnitFollowsTheProjection) {
  render::Camera cam;
  cam.pivot = Vec3f::Zero();
  cam.distance = 10;
  cam.fov_y_deg = 30;
  const Eigen::Matrix4f view = cam.ViewMatrix();
  const Eigen::Matrix4f proj = cam.ProjectionMatrix(1.0f, 1.0f, 100.0f);
  // A unit box around the pivot: nearest corner at depth 10 - 1 (at most; the camera looks at it
  // from an orbit, so the nearest corner is between 10 - sqrt(3) and 10 - 1).
  const double ppu = render::PixelsPerUnit(Vec3f::Constant(-1), Vec3f::Constant(1), view, proj, 600);
  const double focal = 300.0 / std::tan(15.0 * std::numbers::pi / 180.0);
  EXPECT_GE(ppu, focal / 9.0 * 0.999);
  EXPECT_LE(ppu, focal / (10.0 - std::sqrt(3.0)) * 1.001);
  // A box around the eye: unbounded.
  EXPECT_TRUE(std::isinf(render::PixelsPerUnit(Vec3f::Constant(-20), Vec3f::Constant(20), view, proj, 600)));
  // Orthographic: viewport height / ortho height, wherever the box is.
  cam.projection = render::Projection::kOrthographic;
  cam.ortho_height = 4;
  const Eigen::Matrix4f ortho = cam.ProjectionMatrix(1.0f, 1.0f, 100.0f);
  EXPECT_NEAR(render::PixelsPerUnit(Vec3f::Constant(-1), Vec3f::Constant(1), view, ortho, 600), 150.0, 1e-3);
}

TEST(ShadingRate, AutoLightsPerVertexOnlyBelowTheLimit) {
  using render::Lighting;
  // 1e-4 world units^2 per triangle at 100 px/unit = 1 px: per vertex; at 1000 px/unit = 100 px: per pixel.
  EXPECT_TRUE(render::UseVertexLighting(Lighting::kAuto, 1e-4, 100));
  EXPECT_FALSE(render::UseVertexLighting(Lighting::kAuto, 1e-4, 1000));
  EXPECT_FALSE(render::UseVertexLighting(Lighting::kAuto, 1e-4, std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(render::UseVertexLighting(Lighting::kPerPixel, 1e-9, 1));
  EXPECT_TRUE(render::UseVertexLighting(Lighting::kPerVertex, 1e3, 1e3));
}

// Renders a scene uploaded once under each lighting mode asked for, same camera.
class Views {
 public:
  Views(render::Renderer* r, const render::Scene& scene) : r_(r), camera_(FitCamera(scene, 1, 30, 35)) {
    auto prepared = r->Prepare(scene);
    EXPECT_TRUE(prepared.ok()) << prepared.status();
    if (prepared.ok()) prepared_ = std::move(*prepared);
  }
  render::Image Render(render::Lighting lighting) {
    if (!prepared_) return {};
    render::RenderSettings s;
    s.width = 256;
    s.height = 256;
    s.lighting = lighting;
    auto frame = r_->Render(*prepared_, camera_, s);
    EXPECT_TRUE(frame.ok()) << frame.status();
    return frame.ok() ? std::move(frame->image) : render::Image{};
  }

 private:
  render::Renderer* r_;
  render::Camera camera_;
  std::unique_ptr<render::PreparedScene> prepared_;
};

// A torus of 300,000 triangles covers ~ 25,000 pixels at 256x256: < 0.1 px per triangle.
render::Scene FineTorus(float opacity) {
  render::Scene scene;
  scene.meshes.push_back(render::MakeTorus(Vec3f::Zero(), 1.0f, 0.4f, 600, 250));
  scene.meshes[0].coloring.range_min = 0;
  scene.meshes[0].coloring.range_max = 1;
  scene.meshes[0].opacity = opacity;
  return scene;
}

TEST(ShadingRate, VertexLightingOfATinyTriangleMeshMatchesPixelLighting) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  for (const float opacity : {1.0f, 0.5f}) {  // opaque and weighted blended OIT paths
    Views views(r, FineTorus(opacity));
    const render::Image per_pixel = views.Render(render::Lighting::kPerPixel);
    const render::Image per_vertex = views.Render(render::Lighting::kPerVertex);
    const Comparison c = Compare(per_vertex, per_pixel, 4);
    EXPECT_LE(c.bad_ratio, 1e-3) << "opacity " << opacity << ": " << c.ToString();
    EXPECT_GE(c.psnr_db, 45.0) << "opacity " << opacity << ": " << c.ToString();
    // kAuto picks per-vertex lighting here: the very same image.
    const Comparison same = Compare(views.Render(render::Lighting::kAuto), per_vertex, 0);
    EXPECT_EQ(same.bad_ratio, 0.0) << same.ToString();
  }
}

TEST(ShadingRate, AutoKeepsPixelLightingForCoarseMeshesTubesAndGlyphs) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  // Coarse torus (2,304 triangles of ~ 100 px): vertex lighting would show, kAuto must not use it.
  render::Scene coarse_torus;
  coarse_torus.meshes.push_back(render::MakeTorus(Vec3f::Zero(), 1.0f, 0.38f, 48, 24));
  Views torus(r, coarse_torus);
  const render::Image per_pixel = torus.Render(render::Lighting::kPerPixel);
  EXPECT_EQ(Compare(torus.Render(render::Lighting::kAuto), per_pixel, 0).bad_ratio, 0.0);
  const Comparison coarse = Compare(torus.Render(render::Lighting::kPerVertex), per_pixel, 4);
  EXPECT_GT(coarse.bad_ratio, 1e-3) << "the coarse torus should look different per vertex: " << coarse.ToString();
  // Tubes (a polyline style) and lit lines stay per pixel under kAuto, thin as they are.
  Views lines(r, LinesScene());
  EXPECT_EQ(Compare(lines.Render(render::Lighting::kAuto), lines.Render(render::Lighting::kPerPixel), 0).bad_ratio, 0.0);
  // Dense glyphs stay per pixel under kAuto.
  Views arrows(r, ArrowFieldScene(12));
  EXPECT_EQ(Compare(arrows.Render(render::Lighting::kAuto), arrows.Render(render::Lighting::kPerPixel), 0).bad_ratio,
            0.0);
}

TEST(MeshOrder, ReorderedUploadDrawsTheSameImage) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  // One 80,000-triangle mesh (reordered on upload) vs the same triangles as 10 meshes of 8,000
  // (below kReorderMinTriangles: uploaded as they are).
  render::TriangleMesh torus = render::MakeTorus(Vec3f::Zero(), 1.0f, 0.4f, 200, 200);
  ASSERT_GE(torus.triangles.size(), render::kReorderMinTriangles);
  render::Scene whole;
  whole.meshes.push_back(torus);
  render::Scene pieces;
  const size_t per = 8000;
  ASSERT_LT(per, render::kReorderMinTriangles);
  for (size_t first = 0; first < torus.triangles.size(); first += per) {
    render::TriangleMesh m = torus;
    m.triangles.assign(torus.triangles.begin() + static_cast<std::ptrdiff_t>(first),
                       torus.triangles.begin() + static_cast<std::ptrdiff_t>(std::min(first + per, torus.triangles.size())));
    pieces.meshes.push_back(std::move(m));
  }
  const Comparison c = Compare(Views(r, whole).Render(render::Lighting::kPerPixel),
                               Views(r, pieces).Render(render::Lighting::kPerPixel), 2);
  EXPECT_LE(c.bad_ratio, 1e-3) << c.ToString();
}

}  // namespace
}  // namespace clearflow::golden
