// Golden-image tests: each scene rendered at 256x256 must match its reviewed PNG in
// tests/golden/images within the tolerance of image_compare.h.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

#include "golden_env.h"
#include "server/render/glyph_geometry.h"
#include "test_scenes.h"

namespace clearflow::golden {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<render::Renderer>& Holder() {
  static std::unique_ptr<render::Renderer> r;
  return r;
}

absl::StatusOr<render::Image> ReadPng(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError("cannot open " + path.string());
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return render::DecodePng(bytes);
}

void WritePng(const fs::path& path, const render::Image& image) {
  auto png = render::EncodePng(image, {.compression_level = 9, .filter = 0xf8});  // all filters: small goldens
  ASSERT_TRUE(png.ok()) << png.status();
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(png->data()), static_cast<std::streamsize>(png->size()));
}

}  // namespace

namespace {
std::string& RendererError() {
  static std::string error;
  return error;
}
}  // namespace

const std::string& SharedRendererError() { return RendererError(); }

render::Renderer* SharedRenderer() {
  static bool tried = false;
  if (!tried) {
    tried = true;
    auto r = render::Renderer::Create();
    if (r.ok()) {
      Holder() = std::move(*r);
    } else {
      RendererError() = std::string(r.status().message());
      std::fprintf(stderr, "renderer unavailable: %s\n", SharedRendererError().c_str());
    }
  }
  return Holder().get();
}

void ExpectMatchesGolden(const std::string& name, const render::Image& image, const Tolerance& tol) {
  const fs::path golden = fs::path(CLEARFLOW_SOURCE_DIR) / "tests/golden/images" / (name + ".png");
  const char* update = std::getenv("CLEARFLOW_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    WritePng(golden, image);
    std::fprintf(stderr, "updated %s\n", golden.string().c_str());
    return;
  }
  auto expected = ReadPng(golden);
  ASSERT_TRUE(expected.ok()) << expected.status() << " (run with CLEARFLOW_UPDATE_GOLDEN=1 to create it)";
  const Comparison c = Compare(image, *expected, tol.pixel_threshold);
  if (!c.Passes(tol)) {
    const fs::path dir = fs::path(CLEARFLOW_BINARY_DIR) / "golden_failures";
    WritePng(dir / (name + "_actual.png"), image);
    WritePng(dir / (name + "_diff.png"), DiffImage(image, *expected, tol.pixel_threshold));
    ADD_FAILURE() << name << ": " << c.ToString() << " (limits: " << 100.0 * tol.max_bad_ratio << "% bad, "
                  << tol.min_psnr_db << " dB); wrote " << (dir / (name + "_actual.png")).string() << " and _diff.png";
  }
}

namespace {

render::RenderSettings Settings256() {
  render::RenderSettings s;
  s.width = 256;
  s.height = 256;
  s.msaa_samples = 4;  // goldens are anti-aliased (cheap at 256x256)
  return s;
}

render::Image RenderOrDie(render::Renderer* r, const render::Scene& scene, const render::Camera& cam,
                          const render::RenderSettings& s) {
  auto frame = r->Render(scene, cam, s);
  EXPECT_TRUE(frame.ok()) << frame.status();
  return frame.ok() ? std::move(frame->image) : render::Image{};
}

TEST(Golden, LitMeshWithSilhouettes) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene scene = LitTorusScene();
  render::RenderSettings s = Settings256();
  s.silhouettes = true;
  ExpectMatchesGolden("lit_torus", RenderOrDie(r, scene, FitCamera(scene, 1, 30, 35), s));
}

TEST(Golden, TransparentLayers) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene scene = TransparentLayersScene(0);
  ExpectMatchesGolden("transparent_layers", RenderOrDie(r, scene, FitCamera(scene, 1, 20, 40), Settings256()));
}

TEST(Golden, TransparencyIsOrderIndependent) {
  // Weighted blended OIT is a commutative sum / product: submission order must not matter.
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene a = TransparentLayersScene(0), b = TransparentLayersScene(1), c = TransparentLayersScene(3);
  const render::Camera cam = FitCamera(a, 1, 20, 40);
  const render::Image ia = RenderOrDie(r, a, cam, Settings256());
  for (const render::Scene* other : {&b, &c}) {
    const Comparison cmp = Compare(ia, RenderOrDie(r, *other, cam, Settings256()), 2);
    EXPECT_LE(cmp.bad_ratio, 1e-4) << cmp.ToString();
  }
}

TEST(Golden, ArrowGlyphs) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene scene = ArrowFieldScene(6);
  ExpectMatchesGolden("glyph_arrows", RenderOrDie(r, scene, FitCamera(scene, 1, 35, 25), Settings256()));
}

TEST(Golden, DenseArrowField) {
  // 28^3 = 21952 arrows: the dense path (low-detail unit, instances drawn per spatial cell front to
  // back). Submission order must not change the image: the depth test decides, whatever the cells.
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene scene = ArrowFieldScene(28);
  ASSERT_GE(scene.glyphs[0].instances.size(), render::kLowDetailInstances);
  const render::Camera cam = FitCamera(scene, 1, 35, 25);
  const render::Image image = RenderOrDie(r, scene, cam, Settings256());
  ExpectMatchesGolden("glyph_arrows_dense", image, Tolerance());
  render::Scene reversed = scene;
  std::reverse(reversed.glyphs[0].instances.begin(), reversed.glyphs[0].instances.end());
  std::reverse(reversed.glyphs[0].scalars.begin(), reversed.glyphs[0].scalars.end());
  const Comparison cmp = Compare(image, RenderOrDie(r, reversed, cam, Settings256()), 2);
  EXPECT_LE(cmp.bad_ratio, 1e-3) << cmp.ToString();
}

TEST(Golden, VorticityGlyphs) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene scene = VorticityScene();
  ExpectMatchesGolden("glyph_vorticity", RenderOrDie(r, scene, FitCamera(scene, 1, -60, 40), Settings256()));
}

TEST(Golden, StrainEllipsoids) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene scene = StrainScene();
  ExpectMatchesGolden("glyph_strain", RenderOrDie(r, scene, FitCamera(scene, 1, -70, 55), Settings256()));
}

TEST(Golden, BoxPlotGlyphs) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene scene = BoxPlotScene();
  ExpectMatchesGolden("glyph_boxplot", RenderOrDie(r, scene, FitCamera(scene, 1, -75, 12), Settings256()));
}

TEST(Golden, LinesAndTubes) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene scene = LinesScene();
  ExpectMatchesGolden("lines_tubes", RenderOrDie(r, scene, FitCamera(scene, 1, 30, 20), Settings256()));
}

TEST(Golden, Legend) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene scene = LegendScene();
  render::Camera cam = FitCamera(scene, 1, 30, 50);
  cam.pivot += 0.13f * cam.distance * cam.ViewMatrix().block<1, 3>(0, 0).transpose();  // leave room for the legends on the right
  cam.distance *= 1.3f;
  ExpectMatchesGolden("legend", RenderOrDie(r, scene, cam, Settings256()));
}

TEST(Golden, OrthographicDarkBackground) {
  CLEARFLOW_REQUIRE_RENDERER(r);
  const render::Scene scene = StrainScene();
  render::Camera cam = FitCamera(scene, 1, 0, 89);
  cam.projection = render::Projection::kOrthographic;
  render::RenderSettings s = Settings256();
  s.background_top = render::Rgba(0.12f, 0.13f, 0.16f, 1);
  s.background_bottom = render::Rgba(0.02f, 0.02f, 0.03f, 1);
  s.silhouettes = true;
  ExpectMatchesGolden("ortho_dark", RenderOrDie(r, scene, cam, s));
}

}  // namespace
}  // namespace clearflow::golden
