// Arrow impostors (RenderSettings::glyph_impostors): ray-cast arrows look like the 10-sided mesh
// arrows they replace (same silhouette and shading up to the facets), write a depth that matches the
// mesh's (or, for dense short arrows on llvmpipe, an interpolated one close to it), and kAuto picks
// them only for dense sets of short arrows.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include "golden_env.h"
#include "server/render/glyph_geometry.h"
#include "server/render/image.h"
#include "test_scenes.h"

namespace clearflow::golden {
namespace {

using render::Vec3f;
using Impostors = render::RenderSettings::Impostors;

// Nine large arrows pointing every which way (one at the camera), full-detail mesh under kNever.
render::Scene BigArrows() {
  render::Scene scene;
  render::GlyphSet set;
  set.kind = render::GlyphKind::kArrow;
  const Vec3f dirs[9] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {-1, 0.5f, 0.3f},
                         {0.2f, -1, 0.4f}, {0.6f, 0.6f, 0.6f}, {-0.3f, -0.4f, 1}, {0.5f, -0.2f, -1}};
  for (int i = 0; i < 9; ++i) {
    const Vec3f p(float(i % 3) * 1.3f, float(i / 3) * 1.3f, 0);
    set.instances.push_back(render::ArrowGlyph(p, dirs[i].normalized(), 1.0f, 1.0f, {0.3f, 0.55f, 0.85f, 1}));
  }
  scene.glyphs.push_back(set);
  return scene;
}

struct Views {
  render::Frame mesh, impostor;
};

// The scene as mesh arrows (kNever) and as impostors (kAlways), colour and depth, size x size;
// `closer` < 1 moves the fitted camera in.
Views RenderBoth(render::Renderer* r, const render::Scene& scene, int size, float closer, bool exact_depth = true) {
  auto prepared = r->Prepare(scene);
  EXPECT_TRUE(prepared.ok()) << prepared.status();
  if (!prepared.ok()) return {};
  render::Camera camera = FitCamera(scene, 1, 30, 35);
  camera.distance *= closer;
  render::RenderSettings s;
  s.width = size;
  s.height = size;
  s.read_depth = true;
  s.exact_impostor_depth = exact_depth;
  Views v;
  s.glyph_impostors = Impostors::kNever;
  auto a = r->Render(**prepared, camera, s);
  s.glyph_impostors = Impostors::kAlways;
  auto b = r->Render(**prepared, camera, s);
  EXPECT_TRUE(a.ok() && b.ok());
  if (a.ok()) v.mesh = std::move(*a);
  if (b.ok()) v.impostor = std::move(*b);
  return v;
}

TEST(Impostors, RayCastArrowsMatchTheMeshArrows) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const Views v = RenderBoth(r, BigArrows(), 384, 0.6f);  // arrows a few dozen pixels long
  if (const char* dir = std::getenv("CLEARFLOW_IMPOSTOR_PNG")) {  // for a look by eye
    for (const auto& [name, f] : {std::pair{"mesh", &v.mesh}, {"impostor", &v.impostor}}) {
      auto png = render::EncodePng(f->image);
      if (png.ok()) {
        std::ofstream(std::string(dir) + "/arrows_" + name + ".png", std::ios::binary)
            .write(reinterpret_cast<const char*>(png->data()), static_cast<std::streamsize>(png->size()));
      }
    }
  }
  // Silhouettes: pixels covered by one and not the other lie on the 10-gon facets' edges only.
  size_t both = 0, either = 0, depth_far = 0;
  for (size_t i = 0; i < v.mesh.depth.size(); ++i) {
    const bool m = v.mesh.depth[i] < 1.0f, q = v.impostor.depth[i] < 1.0f;
    both += m && q;
    either += m || q;
    if (m && q && std::abs(v.mesh.depth[i] - v.impostor.depth[i]) > 2e-3f) ++depth_far;
  }
  ASSERT_GT(either, 2000u) << "the arrows should cover a good part of the image";
  EXPECT_GE(double(both) / double(either), 0.93) << both << " / " << either;
  // (the 10-gon's faces lie up to 5% of a radius inside the round shaft: edge pixels differ)
  EXPECT_LE(double(depth_far) / double(both), 0.06) << depth_far << " of " << both;
  // Shading: the same lighting on the same surfaces, up to the facets.
  const Comparison c = Compare(v.impostor.image, v.mesh.image, 24);
  EXPECT_GE(c.psnr_db, 24.0) << c.ToString();
  EXPECT_LE(c.bad_ratio, 0.06) << c.ToString();
}

// In a dense field the round arrows contain the 4-sided low-detail mesh arrows: wherever a mesh
// arrow shows, an impostor at least as near shows too (up to silhouette pixels).
TEST(Impostors, DenseRayCastArrowsHideNothingTheMeshArrowsShow) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const Views v = RenderBoth(r, ArrowFieldScene(28), 256, 1.0f);
  const auto& mesh = v.mesh;
  const auto& impostor = v.impostor;
  ASSERT_FALSE(mesh.depth.empty() || impostor.depth.empty());
  size_t mesh_nearer = 0, covered_mesh = 0, covered_impostor = 0;
  for (size_t i = 0; i < mesh.depth.size(); ++i) {
    covered_mesh += mesh.depth[i] < 1;
    covered_impostor += impostor.depth[i] < 1;
    mesh_nearer += mesh.depth[i] < impostor.depth[i] - 1e-3f;
  }
  ASSERT_GT(covered_mesh, 10000u);
  EXPECT_GE(covered_impostor, covered_mesh);
  EXPECT_LE(double(mesh_nearer) / double(covered_mesh), 0.015) << mesh_nearer << " of " << covered_mesh;
}

// The interpolated depth of dense short arrows (the default there) changes only which arrow shows
// where two overlap at nearly the same depth: the same pixels are covered (coverage comes from the
// ray cast), the depth is within an arrow's length of the exact one everywhere and within a head
// radius almost everywhere (95% here), and the images agree closely (here: identical).
TEST(Impostors, InterpolatedDepthOfDenseArrowsStaysCloseToTheExactOne) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene scene = ArrowFieldScene(28);
  const Views exact = RenderBoth(r, scene, 256, 1.0f, true);
  const Views interpolated = RenderBoth(r, scene, 256, 1.0f, false);
  const auto& a = exact.impostor;
  const auto& b = interpolated.impostor;
  ASSERT_FALSE(a.depth.empty() || b.depth.empty());
  size_t covered = 0, differ = 0;
  for (size_t i = 0; i < a.depth.size(); ++i) {
    const bool ca = a.depth[i] < 1, cb = b.depth[i] < 1;
    differ += ca != cb;
    covered += ca;
  }
  ASSERT_GT(covered, 10000u);
  EXPECT_EQ(differ, 0u) << "pixels covered by one and not the other";
  // Eye distance of a window depth under the frame's perspective projection.
  const float p22 = a.projection(2, 2), p23 = a.projection(2, 3);
  auto distance = [&](float window) { return p23 / (2.0f * window - 1.0f + p22); };
  const float h = 2 * std::numbers::pi_v<float> / 28,  // ArrowFieldScene(28)'s spacing
               length = 0.9f * h, head = render::kArrowHeadRadius * 0.9f * h;
  size_t beyond_head = 0;
  float worst = 0;
  for (size_t i = 0; i < a.depth.size(); ++i) {
    if (a.depth[i] >= 1) continue;
    const float e = std::abs(distance(b.depth[i]) - distance(a.depth[i]));
    worst = std::max(worst, e);
    beyond_head += e > head;
  }
  EXPECT_LE(worst, length) << "eye distance, exact vs interpolated";
  EXPECT_LE(double(beyond_head) / double(covered), 0.08) << beyond_head << " of " << covered << " beyond a head radius";
  const Comparison c = Compare(b.image, a.image, 24);
  EXPECT_GE(c.psnr_db, 30.0) << c.ToString();
  EXPECT_LE(c.bad_ratio, 0.03) << c.ToString();
}

TEST(Impostors, AutoUsesThemOnlyForDenseSetsOfShortArrows) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  auto same = [&](const render::Scene& scene, Impostors mode) {
    auto prepared = r->Prepare(scene);
    EXPECT_TRUE(prepared.ok());
    const render::Camera camera = FitCamera(scene, 1, 30, 35);
    render::RenderSettings s;
    s.width = 256;
    s.height = 256;
    auto a = r->Render(**prepared, camera, s);  // kAuto
    s.glyph_impostors = mode;
    auto b = r->Render(**prepared, camera, s);
    return a.ok() && b.ok() && a->image.rgba == b->image.rgba;
  };
  // Nine big arrows: sparse, auto draws the meshes.
  EXPECT_TRUE(same(BigArrows(), Impostors::kNever));
  // 28^3 arrows a few pixels long: dense and short, auto ray-casts them.
  const render::Scene dense = ArrowFieldScene(28);
  ASSERT_GE(dense.glyphs[0].instances.size(), render::kLowDetailInstances);
  EXPECT_TRUE(same(dense, Impostors::kAlways));
}

}  // namespace
}  // namespace clearflow::golden
