// Sub-pixel culling (subpixel_cull.h): every triangle that covers a pixel centre is kept (checked
// against a brute-force point-in-triangle test), tiny triangles between centres are dropped, in
// opaque draws so are those the mesh itself hides, and a large fine mesh renders to the same bytes,
// colour and depth, with and without it.
#include <cmath>
#include <random>

#include "golden_env.h"
#include "server/render/primitives.h"
#include "server/render/subpixel_cull.h"
#include "test_scenes.h"

namespace clearflow::golden {
namespace {

using render::Vec3f;

// Does the closed triangle (a, b, c), of non-zero area, contain the point p (window coordinates)?
bool Contains(const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& c, const Eigen::Vector2f& p) {
  auto edge = [](const Eigen::Vector2f& u, const Eigen::Vector2f& v, const Eigen::Vector2f& q) {
    return (v.x() - u.x()) * (q.y() - u.y()) - (v.y() - u.y()) * (q.x() - u.x());
  };
  if (edge(a, b, c) == 0) return false;  // no area: rasterizes to nothing
  const float e0 = edge(a, b, p), e1 = edge(b, c, p), e2 = edge(c, a, p);
  return (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
}

TEST(SubpixelCull, KeepsEveryTriangleThatCoversAPixelCentre) {
  const int w = 64, h = 48;
  // World x, y in [0, w] x [0, h] map to the whole viewport (orthographic, z = 0).
  Eigen::Matrix4f view_proj = Eigen::Matrix4f::Identity();
  view_proj(0, 0) = 2.0f / w;
  view_proj(0, 3) = -1.0f;
  view_proj(1, 1) = 2.0f / h;
  view_proj(1, 3) = -1.0f;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> where(-4.0f, 68.0f), size(0.0f, 1.5f);
  std::vector<Vec3f> pos;
  std::vector<std::array<unsigned, 3>> tris;
  for (unsigned t = 0; t < 200'000; ++t) {  // mostly sub-pixel, some off the viewport
    const Vec3f o(where(rng), 0.75f * where(rng), 0);
    const float s = size(rng);
    pos.push_back(o);
    pos.push_back(o + Vec3f(s * size(rng), s * (size(rng) - 0.7f), 0));
    pos.push_back(o + Vec3f(s * (size(rng) - 0.7f), s * size(rng), 0));
    tris.push_back({3 * t, 3 * t + 1, 3 * t + 2});
  }
  // One triangle with a vertex behind the eye (clip w < 0) is always kept.
  Eigen::Matrix4f perspective = view_proj;
  perspective(3, 2) = -1.0f;
  perspective(3, 3) = 0.5f;  // w = 0.5 - z
  std::vector<unsigned> kept;
  render::CullScratch scratch;
  const size_t n = render::KeepCoveringTriangles(view_proj, w, h, pos, tris, kept, scratch);
  ASSERT_EQ(kept.size(), 3 * n);
  std::vector<bool> is_kept(tris.size(), false);
  for (size_t k = 0; k < kept.size(); k += 3) is_kept[kept[k] / 3] = true;
  size_t covering = 0, dropped_empty = 0;
  for (size_t t = 0; t < tris.size(); ++t) {
    const Eigen::Vector2f a = pos[tris[t][0]].head<2>(), b = pos[tris[t][1]].head<2>(), c = pos[tris[t][2]].head<2>();
    bool covers = false;
    for (int y = 0; y < h && !covers; ++y) {
      for (int x = 0; x < w && !covers; ++x) covers = Contains(a, b, c, Eigen::Vector2f(x + 0.5f, y + 0.5f));
    }
    covering += covers;
    if (covers) {
      ASSERT_TRUE(is_kept[t]) << "triangle " << t << " covers a pixel centre but was dropped: (" << a.transpose()
                              << ") (" << b.transpose() << ") (" << c.transpose() << ")";
    } else {
      dropped_empty += !is_kept[t];
    }
  }
  // Nearly all triangles that cover nothing go, also those whose box holds centres that they pass
  // beside (kept: those within 1/32 px of a centre, and those whose box is wider than 3 centres).
  EXPECT_GT(covering, 10'000u);
  EXPECT_GT(dropped_empty, (tris.size() - covering) * 9 / 10) << covering << " covering";
  // Kept triangles keep their order.
  for (size_t k = 3; k < kept.size(); k += 3) ASSERT_LT(kept[k - 3], kept[k]);

  // Their boxes hold the centre (5.5, 5.5); the first passes 0.07 px beside it: dropped; the second
  // has it on its long edge (the fill rule may give it the pixel), the third holds it: kept.
  const std::vector<Vec3f> beside = {Vec3f(5.0f, 5.0f, 0), Vec3f(5.9f, 5.0f, 0), Vec3f(5.0f, 5.9f, 0),
                                     Vec3f(5.0f, 5.0f, 0), Vec3f(6.0f, 5.0f, 0), Vec3f(5.0f, 6.0f, 0),
                                     Vec3f(5.0f, 5.0f, 0), Vec3f(6.1f, 5.0f, 0), Vec3f(5.0f, 6.1f, 0)};
  const std::vector<std::array<unsigned, 3>> three = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}};
  ASSERT_EQ(render::KeepCoveringTriangles(view_proj, w, h, beside, three, kept, scratch), 2u);
  EXPECT_EQ(kept[0], 3u);
  EXPECT_EQ(kept[3], 6u);

  std::vector<Vec3f> behind = {Vec3f(10, 10, 0), Vec3f(10.2f, 10, 2), Vec3f(10, 10.2f, 0)};
  std::vector<std::array<unsigned, 3>> one = {{0, 1, 2}};
  EXPECT_EQ(render::KeepCoveringTriangles(perspective, w, h, behind, one, kept, scratch), 1u);
}

// Orthographic map of world x, y in [0, w] x [0, h] to the viewport, world z = NDC z.
Eigen::Matrix4f PixelProjection(int w, int h) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m(0, 0) = 2.0f / static_cast<float>(w);
  m(0, 3) = -1.0f;
  m(1, 1) = 2.0f / static_cast<float>(h);
  m(1, 3) = -1.0f;
  return m;
}

// A triangle about the centre of pixel (i, j) at NDC depth z that holds that centre well inside
// and no other centre in its box.
void AddPixelTriangle(int i, int j, float z, std::vector<Vec3f>& pos, std::vector<std::array<unsigned, 3>>& tris) {
  const float x = static_cast<float>(i) + 0.5f, y = static_cast<float>(j) + 0.5f;
  const unsigned n = static_cast<unsigned>(pos.size());
  pos.push_back(Vec3f(x - 0.6f, y - 0.4f, z));
  pos.push_back(Vec3f(x + 0.6f, y - 0.4f, z));
  pos.push_back(Vec3f(x, y + 0.7f, z));
  tris.push_back({n, n + 1, n + 2});
}

TEST(SubpixelCull, OpaqueDrawsDropWhatTheMeshItselfHides) {
  const int w = 40, h = 30;
  const Eigen::Matrix4f view_proj = PixelProjection(w, h);
  std::vector<Vec3f> pos;
  std::vector<std::array<unsigned, 3>> tris;
  for (const float z : {0.5f, -0.5f}) {  // back layer first, then the front one with a hole at (20, 12)
    for (int j = 10; j < 15; ++j) {
      for (int i = 10; i < 30; ++i) {
        if (z < 0 && i == 20 && j == 12) continue;
        AddPixelTriangle(i, j, z, pos, tris);
      }
    }
  }
  const size_t back = 100;
  // Behind the front layer by less than the depth margin: kept, the depth test decides.
  AddPixelTriangle(11, 11, -0.5f + 1e-7f, pos, tris);
  // A wide back triangle over pixels 12..13 of row 14 and the uncovered (14, 15): kept.
  {
    const unsigned n = static_cast<unsigned>(pos.size());
    pos.push_back(Vec3f(12.3f, 14.3f, 0.7f));
    pos.push_back(Vec3f(14.8f, 14.3f, 0.7f));
    pos.push_back(Vec3f(14.8f, 15.8f, 0.7f));
    tris.push_back({n, n + 1, n + 2});
  }
  // A back triangle over two covered pixels, (25, 11) and (26, 11): dropped.
  {
    const unsigned n = static_cast<unsigned>(pos.size());
    pos.push_back(Vec3f(25.3f, 11.3f, 0.9f));
    pos.push_back(Vec3f(26.8f, 11.3f, 0.9f));
    pos.push_back(Vec3f(26.8f, 11.8f, 0.9f));
    tris.push_back({n, n + 1, n + 2});
  }
  std::vector<unsigned> kept;
  render::CullScratch scratch;
  ASSERT_EQ(render::KeepCoveringTriangles(view_proj, w, h, pos, tris, kept, scratch, false), tris.size());
  const size_t n = render::KeepCoveringTriangles(view_proj, w, h, pos, tris, kept, scratch, true);
  std::vector<bool> is_kept(tris.size(), false);
  for (size_t k = 0; k < kept.size(); k += 3) is_kept[kept[k] / 3] = true;
  for (size_t t = 0; t < back; ++t) {
    const bool under_hole = t == 2 * 20 + 10;  // row 12, column 20 of the back layer
    EXPECT_EQ(is_kept[t], under_hole) << "back triangle " << t;
  }
  for (size_t t = back; t < back + 99; ++t) EXPECT_TRUE(is_kept[t]) << "front triangle " << t;
  EXPECT_TRUE(is_kept[back + 99]) << "within the depth margin";
  EXPECT_TRUE(is_kept[back + 100]) << "partly over an uncovered pixel";
  EXPECT_FALSE(is_kept[back + 101]) << "hidden at both its centres";
  EXPECT_EQ(n, 99u + 1 + 1 + 1);
}

// The scene at 320x240 (with depth) under its fitted camera, with culling and without.
struct WithAndWithout {
  absl::StatusOr<render::Frame> culled, whole;
};
WithAndWithout RenderWithAndWithoutCulling(render::Renderer* r, const render::Scene& scene, bool silhouettes) {
  auto prepared = r->Prepare(scene);
  EXPECT_TRUE(prepared.ok()) << prepared.status();
  if (!prepared.ok()) return {prepared.status(), prepared.status()};
  const render::Camera camera = FitCamera(scene, 1, 30, 35);
  render::RenderSettings s;
  s.width = 320;
  s.height = 240;
  s.read_depth = true;
  s.silhouettes = silhouettes;
  WithAndWithout out{r->Render(**prepared, camera, s), absl::UnknownError("not rendered")};
  s.subpixel_culling = false;
  out.whole = r->Render(**prepared, camera, s);
  return out;
}

TEST(SubpixelCull, FineMeshRendersTheSameBytesWithAndWithout) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  size_t opaque_culled = 0;
  for (const float opacity : {1.0f, 0.5f}) {  // opaque pass and weighted blended OIT
    render::Scene scene;
    scene.meshes.push_back(render::MakeTorus(Vec3f::Zero(), 1.0f, 0.4f, 600, 250));  // 300,000 triangles
    scene.meshes[0].opacity = opacity;
    ASSERT_GE(scene.meshes[0].triangles.size(), render::kSubpixelCullMinTriangles);
    const auto [culled, whole] = RenderWithAndWithoutCulling(r, scene, opacity == 1.0f);
    ASSERT_TRUE(culled.ok() && whole.ok());
    EXPECT_GT(culled->culled_triangles, scene.meshes[0].triangles.size() / 4) << "opacity " << opacity;
    // The opaque draw also drops triangles of the torus's hidden far side (3.7% of all here).
    if (opacity == 1.0f) {
      opaque_culled = culled->culled_triangles;
    } else {
      EXPECT_GT(opaque_culled, culled->culled_triangles + scene.meshes[0].triangles.size() / 50);
    }
    EXPECT_EQ(whole->culled_triangles, 0u);
    EXPECT_EQ(culled->image.rgba, whole->image.rgba) << "opacity " << opacity;
    EXPECT_EQ(culled->depth, whole->depth) << "opacity " << opacity;
  }
}

// A fine sphere inside a larger one: the whole inner sphere is hidden, so the opaque draw drops most
// of its triangles, and the image and depth stay the same bytes.
TEST(SubpixelCull, HiddenInnerSphereRendersTheSameBytes) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  render::TriangleMesh outer = render::MakeSphere(Vec3f::Zero(), 1.0f, 300, 600);
  const render::TriangleMesh inner = render::MakeSphere(Vec3f(0.1f, 0, 0), 0.6f, 300, 600);
  const unsigned offset = static_cast<unsigned>(outer.positions.size());
  for (size_t i = 0; i < inner.positions.size(); ++i) {
    outer.positions.push_back(inner.positions[i]);
    outer.normals.push_back(inner.normals[i]);
  }
  const size_t outer_triangles = outer.triangles.size();
  for (const auto& t : inner.triangles) outer.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  render::Scene scene;
  scene.meshes.push_back(std::move(outer));
  const auto [culled, whole] = RenderWithAndWithoutCulling(r, scene, false);
  ASSERT_TRUE(culled.ok() && whole.ok());
  // More than the outer sphere's far half plus most of the inner sphere.
  EXPECT_GT(culled->culled_triangles, outer_triangles / 2 + (scene.meshes[0].triangles.size() - outer_triangles) * 3 / 4);
  EXPECT_EQ(culled->image.rgba, whole->image.rgba);
  EXPECT_EQ(culled->depth, whole->depth);
}

}  // namespace
}  // namespace clearflow::golden
