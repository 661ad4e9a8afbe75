// Stream ribbons (LineStyle::kRibbon): bands across the given normals, so their orientation shows
// (a band seen face-on is its width wide, edge-on a sliver), twisting with the flow's rotation
// (golden: stream ribbons of a helical vortex, math::StreamRibbonNormals), and bad normals are
// refused with a message naming them.
#include <cmath>
#include <numbers>

#include "common/math/curve_frames.h"
#include "golden_env.h"
#include "test_scenes.h"

namespace clearflow::golden {
namespace {

using render::Vec3f;

// A straight ribbon along x at the origin, `width` wide, whose normals all point along `normal`.
render::Scene StraightRibbon(const Vec3f& normal, float width) {
  render::Scene scene;
  render::Polylines pl;
  pl.style = render::LineStyle::kRibbon;
  pl.width = width;
  std::vector<Vec3f> line, normals;
  for (int i = 0; i <= 20; ++i) {
    line.emplace_back(-1.0f + 0.1f * static_cast<float>(i), 0, 0);
    normals.push_back(normal);
  }
  pl.lines.push_back(line);
  pl.normals.push_back(normals);
  scene.polylines.push_back(pl);
  return scene;
}

// Rows of the middle column not showing the background (the top-left pixel).
int CoveredRowsInTheMiddle(const render::Image& image) {
  const auto at = [&](int x, int y) { return &image.rgba[4 * (static_cast<size_t>(y) * image.width + x)]; };
  int rows = 0;
  for (int y = 0; y < image.height; ++y) {
    const uint8_t* p = at(image.width / 2, y);
    const uint8_t* bg = at(0, y);  // the background gradient runs vertically
    rows += std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) > 12;
  }
  return rows;
}

// (Also a flat scene seen face-on: its near and far planes once clipped it all.)
TEST(Ribbons, FaceOnTheyAreTheirWidthWideEdgeOnASliver) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  render::Camera cam;  // orthographic, looking down -y at the x-z plane, 2.56 units = 256 px high
  cam.projection = render::Projection::kOrthographic;
  cam.ortho_height = 2.56f;
  cam.azimuth_deg = -90;
  cam.elevation_deg = 0;
  cam.distance = 5;
  render::RenderSettings s;
  s.width = 256;
  s.height = 256;
  s.background_top = s.background_bottom = render::Rgba(0, 0, 0, 1);
  // Normal towards the eye: the band spans z, 0.5 units = 50 px.
  auto face_on = r->Render(StraightRibbon(Vec3f(0, -1, 0), 0.5f), cam, s);
  ASSERT_TRUE(face_on.ok()) << face_on.status();
  EXPECT_NEAR(CoveredRowsInTheMiddle(face_on->image), 50, 2);
  // Normal along z: the band lies in the view direction.
  auto edge_on = r->Render(StraightRibbon(Vec3f(0, 0, 1), 0.5f), cam, s);
  ASSERT_TRUE(edge_on.ok()) << edge_on.status();
  EXPECT_LE(CoveredRowsInTheMiddle(edge_on->image), 2);
  // Normals with a component along the line are made perpendicular to it: the same band.
  auto slanted = r->Render(StraightRibbon(Vec3f(3, -1, 0), 0.5f), cam, s);
  ASSERT_TRUE(slanted.ok()) << slanted.status();
  EXPECT_EQ(slanted->image.rgba, face_on->image.rgba);
}

// Stream ribbons in solid-body rotation about z with axial flow, u = (-w y, w x, a): each twists
// once about its helix per turn, as the fluid does.
render::Scene VortexRibbons() {
  constexpr float kPi = std::numbers::pi_v<float>;
  const float w = 1.0f, a = 0.25f;
  render::Scene scene;
  render::Polylines pl;
  pl.name = "ribbons";
  pl.style = render::LineStyle::kRibbon;
  pl.width = 0.25f;
  pl.coloring.color_map = render::ColorMapId::kPuOr;
  pl.coloring.range_min = 0;
  pl.coloring.range_max = 1;
  for (int k = 0; k < 3; ++k) {
    const float radius = 0.35f + 0.3f * static_cast<float>(k), phase = 2.0f * kPi * static_cast<float>(k) / 3.0f;
    std::vector<Vec3f> line, velocity, vorticity;
    std::vector<float> scalars;
    for (int i = 0; i <= 300; ++i) {
      const float t = 2.0f * kPi * static_cast<float>(i) / 300.0f;
      const Vec3f p(radius * std::cos(w * t + phase), radius * std::sin(w * t + phase), a * t - 0.8f);
      line.push_back(p);
      velocity.emplace_back(-w * p.y(), w * p.x(), a);
      vorticity.emplace_back(0, 0, 2 * w);
      scalars.push_back(static_cast<float>(i) / 300.0f);
    }
    pl.normals.push_back(math::StreamRibbonNormals(line, velocity, vorticity));
    pl.lines.push_back(std::move(line));
    pl.scalars.push_back(std::move(scalars));
  }
  scene.polylines.push_back(std::move(pl));
  return scene;
}

TEST(Ribbons, VortexStreamRibbonsMatchTheGolden) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene scene = VortexRibbons();
  render::RenderSettings s;
  s.width = 256;
  s.height = 256;
  s.msaa_samples = 4;
  auto frame = r->Render(scene, FitCamera(scene, 1, 30, 25), s);
  ASSERT_TRUE(frame.ok()) << frame.status();
  ExpectMatchesGolden("lines_ribbons", frame->image);
}

TEST(Ribbons, BadNormalsAreRefusedNamingThem) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  render::Scene scene = StraightRibbon(Vec3f(0, 0, 1), 0.2f);
  scene.polylines[0].normals[0].pop_back();
  auto short_normals = r->Render(scene, render::Camera(), render::RenderSettings());
  ASSERT_EQ(short_normals.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(short_normals.status().message().find("20 normals"), std::string::npos) << short_normals.status();
  scene = StraightRibbon(Vec3f(0, 0, 1), 0.2f);
  scene.polylines[0].normals[0][3] = Vec3f(0, NAN, 1);
  auto nan_normal = r->Render(scene, render::Camera(), render::RenderSettings());
  ASSERT_EQ(nan_normal.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(nan_normal.status().message().find("vertex 3 normal is not finite"), std::string::npos) << nan_normal.status();
  scene = StraightRibbon(Vec3f(0, 0, 1), 0.2f);
  scene.polylines[0].normals.push_back({});
  auto extra = r->Render(scene, render::Camera(), render::RenderSettings());
  ASSERT_EQ(extra.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(extra.status().message().find("2 normal arrays for 1 lines"), std::string::npos) << extra.status();
}

}  // namespace
}  // namespace clearflow::golden
