// Flushed draw chunks (RenderSettings::software_flush_triangles): on a software rasterizer large
// draws go out in pieces with a flush after each; whatever the chunk size, the colour and depth
// bytes are those of one draw per object (no triangle or instance lost or drawn twice at a chunk's
// edge, the same order). On a GPU the setting is ignored and the test compares equal frames.
#include "golden_env.h"
#include "server/render/primitives.h"
#include "test_scenes.h"

namespace clearflow::golden {
namespace {

using render::Vec3f;

// A 300k-triangle torus (the sub-pixel culled path at 320x240), a 4.8k-triangle one drawn whole,
// 27,000 arrows (dense: impostors in front-to-back cells) and the lines scene.
render::Scene ChunkedScene(float opacity) {
  render::Scene scene = ArrowFieldScene(30);
  scene.meshes.push_back(render::MakeTorus(Vec3f(3.1f, 3.1f, 3.1f), 3.0f, 0.5f, 600, 250));
  scene.meshes.push_back(render::MakeTorus(Vec3f(3.1f, 3.1f, 1.0f), 2.0f, 0.3f, 80, 30));
  for (auto& m : scene.meshes) m.opacity = opacity;
  for (auto& p : LinesScene().polylines) scene.polylines.push_back(std::move(p));
  return scene;
}

TEST(FlushedChunks, AnyChunkSizeRendersTheSameBytes) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  for (const float opacity : {1.0f, 0.5f}) {  // opaque pass, and meshes in weighted blended OIT
    const render::Scene scene = ChunkedScene(opacity);
    auto prepared = r->Prepare(scene);
    ASSERT_TRUE(prepared.ok()) << prepared.status();
    const render::Camera camera = FitCamera(scene, 320.0f / 240.0f, 30, 35);
    render::RenderSettings s;
    s.width = 320;
    s.height = 240;
    s.read_depth = true;
    s.software_flush_triangles = 0;
    const auto whole = r->Render(**prepared, camera, s);
    ASSERT_TRUE(whole.ok()) << whole.status();
    for (const size_t chunk : {size_t{16384}, size_t{777}, size_t{50}}) {
      s.software_flush_triangles = chunk;
      const auto chunked = r->Render(**prepared, camera, s);
      ASSERT_TRUE(chunked.ok()) << chunked.status();
      EXPECT_EQ(chunked->image.rgba, whole->image.rgba) << "chunks of " << chunk << ", opacity " << opacity;
      EXPECT_EQ(chunked->depth, whole->depth) << "chunks of " << chunk << ", opacity " << opacity;
      EXPECT_EQ(chunked->culled_triangles, whole->culled_triangles);
    }
  }
}

}  // namespace
}  // namespace clearflow::golden
