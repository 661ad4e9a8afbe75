// Per-vertex opacity (TriangleMesh::alphas, the focus+context transfer function of a stack):
// a red quad in front of a green one, seen face-on; where the red quad's vertex alphas are 0 the
// green one shows through unchanged, where they are 1 the red one hides it, in between it blends;
// with a left-to-right ramp the colour changes across the quad. Bad alphas are refused.
#include <algorithm>

#include "golden_env.h"
#include "test_scenes.h"

namespace clearflow::golden {
namespace {

using render::Vec3f;

render::TriangleMesh Quad(float z, const render::Rgba& color) {
  render::TriangleMesh m;
  m.positions = {{-1, -1, z}, {1, -1, z}, {1, 1, z}, {-1, 1, z}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.coloring.flat_color = color;
  return m;
}

struct Probe {
  render::Camera cam;
  render::RenderSettings settings;
  Probe() {
    cam.projection = render::Projection::kOrthographic;
    cam.ortho_height = 3.0f;
    cam.azimuth_deg = -90;
    cam.elevation_deg = 90;
    cam.distance = 5;
    settings.width = 128;
    settings.height = 128;
    settings.background_top = settings.background_bottom = render::Rgba(0, 0, 0, 1);
  }
};

// The image's pixel (x, y) as RGB.
std::array<int, 3> Pixel(const render::Image& image, int x, int y) {
  const uint8_t* p = &image.rgba[4 * (static_cast<size_t>(y) * image.width + x)];
  return {p[0], p[1], p[2]};
}

absl::StatusOr<render::Image> Draw(render::Renderer* r, std::vector<float> front_alphas) {
  render::Scene scene;
  scene.meshes.push_back(Quad(0, render::Rgba(0.1f, 0.9f, 0.1f, 1)));
  render::TriangleMesh front = Quad(0.5f, render::Rgba(0.9f, 0.1f, 0.1f, 1));
  front.alphas = std::move(front_alphas);
  scene.meshes.push_back(std::move(front));
  Probe p;
  auto frame = r->Render(scene, p.cam, p.settings);
  if (!frame.ok()) return frame.status();
  return frame->image;
}

TEST(VertexAlpha, ZeroShowsWhatIsBehindOneHidesItARampBlends) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  auto green_only = Draw(r, {0, 0, 0, 0});
  auto red = Draw(r, {1, 1, 1, 1});
  auto ramp = Draw(r, {0, 1, 1, 0});  // alpha 0 on the left edge (x = -1), 1 on the right
  ASSERT_TRUE(green_only.ok()) << green_only.status();
  ASSERT_TRUE(red.ok() && ramp.ok());
  const auto g = Pixel(*green_only, 64, 64), rd = Pixel(*red, 64, 64);
  EXPECT_GT(g[1], 2 * g[0]) << "alpha 0: the green quad behind shows";
  EXPECT_GT(rd[0], 2 * rd[1]) << "alpha 1: the red quad hides it";
  // Across the ramp (along world x, whichever way the screen shows it) the red share runs from
  // green-dominated at one edge to red-dominated at the other, through the blend in the middle.
  int most_green = 0, most_red = 0;
  for (int y = 30; y <= 98; y += 4)
    for (int x = 30; x <= 98; x += 4) {
      const auto p = Pixel(*ramp, x, y);
      most_green = std::max(most_green, p[1] - p[0]);
      most_red = std::max(most_red, p[0] - p[1]);
    }
  EXPECT_GT(most_green, 60);
  EXPECT_GT(most_red, 60);
  EXPECT_NE(Pixel(*ramp, 64, 64), g);
  EXPECT_NE(Pixel(*ramp, 64, 64), rd);
}

TEST(VertexAlpha, BadAlphasAreRefused) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  auto wrong_count = Draw(r, {1, 1, 1});
  EXPECT_EQ(wrong_count.status().code(), absl::StatusCode::kInvalidArgument);
  auto out_of_range = Draw(r, {0, 1, 2, 0});
  EXPECT_EQ(out_of_range.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(out_of_range.status().message()).find("alpha"), std::string::npos);
}

}  // namespace
}  // namespace clearflow::golden
