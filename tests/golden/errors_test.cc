// Renderer behaviour beyond pixels: determinism, error messages and limits, picking, PNG,
// colour maps, camera maths and the render thread.
#include <cmath>
#include <limits>

#include "gmock/gmock.h"
#include "golden_env.h"
#include "server/render/color_map.h"
#include "server/render/primitives.h"
#include "server/render/render_thread.h"
#include "test_scenes.h"

namespace clearflow::golden {
namespace {

using ::testing::HasSubstr;

render::RenderSettings Small() {
  render::RenderSettings s;
  s.width = 96;
  s.height = 80;
  return s;
}

TEST(RendererErrors, SameSceneRendersIdenticallyTwice) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene scene = TransparentLayersScene(0);
  const render::Camera cam = FitCamera(scene, 96.0f / 80.0f, 20, 40);
  auto a = r->Render(scene, cam, Small());
  auto b = r->Render(scene, cam, Small());
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->image.rgba, b->image.rgba);
}

TEST(RendererErrors, EmptySceneIsAnError) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  auto f = r->Render(render::Scene{}, render::Camera{}, Small());
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(f.status().message(), HasSubstr("empty"));
  render::Scene hollow;  // objects without any element are empty too
  hollow.meshes.emplace_back();
  EXPECT_FALSE(r->Render(hollow, render::Camera{}, Small()).ok());
}

TEST(RendererErrors, NanVertexNamesObjectAndIndex) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  render::Scene scene = LitTorusScene();
  scene.meshes[1].name = "probe";
  scene.meshes[1].positions[17].y() = std::numeric_limits<float>::quiet_NaN();
  auto f = r->Render(scene, render::Camera{}, Small());
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(f.status().message(), HasSubstr("mesh 1 'probe'"));
  EXPECT_THAT(f.status().message(), HasSubstr("vertex 17"));

  render::Scene lines = LinesScene();
  lines.polylines[0].lines[2][5].x() = std::numeric_limits<float>::infinity();
  auto g = r->Render(lines, render::Camera{}, Small());
  ASSERT_FALSE(g.ok());
  EXPECT_THAT(g.status().message(), HasSubstr("line 2 vertex 5"));

  render::Scene glyphs = StrainScene();
  glyphs.glyphs[0].instances[4].scale.z() = std::numeric_limits<float>::quiet_NaN();
  auto h = r->Render(glyphs, render::Camera{}, Small());
  ASSERT_FALSE(h.ok());
  EXPECT_THAT(h.status().message(), HasSubstr("instance 4"));
}

TEST(RendererErrors, BadIndicesAndSizes) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  render::Scene scene = LitTorusScene();
  scene.meshes[0].triangles[3][1] = 1u << 30;
  auto f = r->Render(scene, render::Camera{}, Small());
  ASSERT_FALSE(f.ok());
  EXPECT_THAT(f.status().message(), HasSubstr("triangle 3 references vertex 1073741824"));
  scene = LitTorusScene();
  scene.meshes[0].coloring.scalars.pop_back();
  EXPECT_FALSE(r->Render(scene, render::Camera{}, Small()).ok());
}

TEST(RendererErrors, ImageSizeLimits) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene scene = LitTorusScene();
  for (auto [w, h] : {std::pair{0, 64}, std::pair{64, 0}, std::pair{-5, 10}, std::pair{render::kMaxImageSide + 1, 16},
                      std::pair{16, 1 << 30}}) {
    render::RenderSettings s = Small();
    s.width = w;
    s.height = h;
    auto f = r->Render(scene, render::Camera{}, s);
    ASSERT_FALSE(f.ok()) << w << "x" << h;
    EXPECT_EQ(f.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(f.status().message(), HasSubstr(std::to_string(r->max_image_side())));
  }
  EXPECT_LE(r->max_image_side(), render::kMaxImageSide);
}

TEST(RendererPick, HitsSphereSurfaceAndMissesBackground) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  render::Scene scene;
  scene.meshes.push_back(render::MakeSphere(render::Vec3f(0.3f, -0.2f, 0.1f), 1.0f, 48, 64));
  render::Camera cam;
  cam.pivot = render::Vec3f(0.3f, -0.2f, 0.1f);
  cam.distance = 5;
  render::RenderSettings s = Small();
  s.read_depth = true;
  auto f = r->Render(scene, cam, s);
  ASSERT_TRUE(f.ok()) << f.status();
  // The centre pixel sees the sphere point nearest the eye.
  auto hit = r->Pick(s.width / 2, s.height / 2);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR((*hit - cam.pivot).norm(), 1.0f, 0.02f);
  const render::Vec3f toward_eye = (cam.Eye() - cam.pivot).normalized();
  EXPECT_GT((*hit - cam.pivot).normalized().dot(toward_eye), 0.95f);
  EXPECT_FALSE(r->Pick(0, 0).has_value());
  EXPECT_FALSE(r->Pick(-1, 3).has_value());
  EXPECT_FALSE(r->Pick(s.width, 3).has_value());
  ASSERT_EQ(f->depth.size(), static_cast<size_t>(s.width * s.height));
  EXPECT_EQ(f->depth[0], 1.0f);                                          // background corner
  EXPECT_LT(f->depth[static_cast<size_t>(s.height / 2 * s.width + s.width / 2)], 1.0f);
}

TEST(RendererPng, RoundTripKeepsPixels) {
  render::Image img;
  img.width = 37;
  img.height = 11;
  img.rgba.resize(37 * 11 * 4);
  for (size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = static_cast<std::uint8_t>(i % 4 == 3 ? 255 : (i * 7) % 251);
  auto png = render::EncodePng(img);
  ASSERT_TRUE(png.ok()) << png.status();
  auto back = render::DecodePng(*png);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->rgba, img.rgba);
  render::Image bad = img;
  bad.rgba.pop_back();
  EXPECT_FALSE(render::EncodePng(bad).ok());
  EXPECT_FALSE(render::DecodePng({1, 2, 3}).ok());
}

// Frames of >= 256k pixels are deflated in parallel bands (png_codec.cc): libpng must read them back
// exactly (it checks the zlib stream and its Adler-32), RGB and RGBA, odd sizes; and the size stays
// in the range of libpng's own one-stream encoding (with its adaptive filters).
TEST(RendererPng, ParallelBandsRoundTripExactly) {
  for (const auto& [w, h] : {std::pair{1024, 768}, {1023, 257}, {4096, 64}}) {
    render::Image img;
    img.width = w;
    img.height = h;
    img.rgba.resize(size_t(w) * size_t(h) * 4);
    uint32_t state = 12345;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        uint8_t* p = &img.rgba[(size_t(y) * size_t(w) + size_t(x)) * 4];
        state = state * 1664525u + 1013904223u;
        const bool noise = (x / 64 + y / 64) % 3 == 0;  // flat, gradient and noisy regions
        p[0] = uint8_t(noise ? state >> 24 : x * 255 / w);
        p[1] = uint8_t(noise ? state >> 16 : y * 255 / h);
        p[2] = uint8_t(noise ? state >> 8 : 128);
        p[3] = uint8_t(noise ? state : 255);
      }
    }
    for (const bool alpha : {false, true}) {
      render::PngOptions options;
      options.keep_alpha = alpha;
      auto png = render::EncodePng(img, options);
      ASSERT_TRUE(png.ok()) << png.status();
      auto back = render::DecodePng(*png);
      ASSERT_TRUE(back.ok()) << w << "x" << h << " alpha " << alpha << ": " << back.status();
      ASSERT_EQ(back->width, w);
      ASSERT_EQ(back->height, h);
      for (size_t i = 0; i < img.rgba.size(); ++i) {
        const uint8_t expected = (i % 4 == 3 && !alpha) ? 255 : img.rgba[i];
        ASSERT_EQ(back->rgba[i], expected) << w << "x" << h << " alpha " << alpha << " byte " << i;
      }
      // One stream (adaptive filters are never banded) as the size reference.
      options.filter = 0xF8;  // PNG_ALL_FILTERS
      auto single = render::EncodePng(img, options);
      ASSERT_TRUE(single.ok());
      EXPECT_LE(double(png->size()), 1.5 * double(single->size())) << w << "x" << h;
    }
  }
}

TEST(ColorMaps, EndsMatchColorBrewerAndDivergingMiddleIsNeutral) {
  const render::Vec3f blues_hi = render::SampleColorMap(render::ColorMapId::kBlues, 1.0f);
  EXPECT_NEAR(blues_hi.x(), 0x08 / 255.0f, 1e-6f);
  EXPECT_NEAR(blues_hi.z(), 0x6b / 255.0f, 1e-6f);
  const render::Vec3f mid = render::SampleColorMap(render::ColorMapId::kRdBu, 0.5f);
  EXPECT_NEAR(mid.x(), 0xf7 / 255.0f, 1e-6f);
  EXPECT_EQ(render::SampleColorMap(render::ColorMapId::kReds, 0.2f, true),
            render::SampleColorMap(render::ColorMapId::kReds, 0.8f));
  // Sequential maps get darker monotonically (ColorBrewer's design).
  for (auto id : {render::ColorMapId::kBlues, render::ColorMapId::kGreens, render::ColorMapId::kYlGnBu}) {
    float prev = 10;
    for (int i = 0; i <= 16; ++i) {
      const float l = render::SampleColorMap(id, static_cast<float>(i) / 16.0f).sum();
      EXPECT_LT(l, prev + 1e-6f) << render::ColorMapName(id) << " at " << i;
      prev = l;
    }
  }
  EXPECT_NE(render::DefaultColorMap(render::GlyphKind::kArrow), render::DefaultColorMap(render::GlyphKind::kVorticity));
}

TEST(Camera, LookAtRoundTripsAndFitContainsBounds) {
  render::Camera cam;
  const render::Vec3f eye(3, -2, 1.5f), target(0.5f, 0.25f, -0.5f);
  cam.LookAt(eye, target, render::Vec3f::UnitZ());
  EXPECT_LT((cam.Eye() - eye).norm(), 1e-4f);
  cam.FitToBounds(render::Vec3f(-1, -2, -3), render::Vec3f(1, 2, 3), 1.5f);
  const Eigen::Matrix4f vp = cam.ProjectionMatrix(1.5f, 0.1f, 100.0f) * cam.ViewMatrix();
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector4f p((c & 1) ? 1.f : -1.f, (c & 2) ? 2.f : -2.f, (c & 4) ? 3.f : -3.f, 1.f);
    const Eigen::Vector4f q = vp * p;
    EXPECT_LE(std::abs(q.x() / q.w()), 1.0f);
    EXPECT_LE(std::abs(q.y() / q.w()), 1.0f);
  }
  const float el = cam.elevation_deg;
  cam.Orbit(10, 500);
  EXPECT_LE(cam.elevation_deg, 89.0f);
  EXPECT_GT(cam.elevation_deg, el);
}

TEST(StrainGlyph, AxesFollowEigenvectorsAndCompressionShrinks) {
  Eigen::Matrix3f s = Eigen::Vector3f(0.5f, -0.8f, 0.3f).asDiagonal();
  const render::GlyphInstance g = render::StrainEllipsoid(render::Vec3f::Zero(), s, 1.0f, 1.0f, render::Rgba(1, 1, 1, 1));
  // Every radius positive; the compressive axis (world y) is the shortest.
  const Eigen::Matrix3f r = g.rotation.toRotationMatrix();
  int shortest = 0;
  g.scale.minCoeff(&shortest);
  EXPECT_GT(g.scale.minCoeff(), 0.0f);
  EXPECT_NEAR(std::abs(r.col(shortest).y()), 1.0f, 1e-5f);
  EXPECT_NEAR(g.scale[shortest], std::exp(-0.8f), 1e-5f);
  EXPECT_NEAR(g.params[shortest], -0.8f, 1e-5f);
}

TEST(RenderThread, RunsJobsOnItsThread) {
  if (SharedRenderer() == nullptr) CLEARFLOW_SKIP_WITHOUT_RENDERER(SharedRendererError());
  auto rt = render::RenderThread::Start();
  ASSERT_TRUE(rt.ok()) << rt.status();
  EXPECT_FALSE((*rt)->info().gl_renderer.empty());
  const render::Scene scene = LitTorusScene();
  auto fut = (*rt)->Post([&](render::Renderer& r) { return r.Render(scene, FitCamera(scene, 1, 0, 30), Small()); });
  auto frame = fut.get();
  ASSERT_TRUE(frame.ok()) << frame.status();
  EXPECT_EQ(frame->image.width, 96);
  auto err = (*rt)->Post([](render::Renderer& r) { return r.Render(render::Scene{}, render::Camera{}, Small()); });
  EXPECT_FALSE(err.get().ok());
}

}  // namespace
}  // namespace clearflow::golden
