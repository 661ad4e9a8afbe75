// End to end: `clearflow visibility` and `render --depth-complexity` on meshes the test writes
// and imports (two concentric spheres: closed forms), the pixels of the two agree with Render's
// (--pick), and bad requests name the field while the server keeps serving.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "client/cpp/clearflow_client.h"
#include "common/io/vtp_writer.h"
#include "common/status/field_violation.h"
#include "common/visibility/ray_scene.h"
#include "server/render/image.h"
#include "tests/e2e/cli_suite.h"
#include "tests/renderer_requirement.h"
#include "tests/unit/visibility/test_meshes.h"

namespace clearflow::testing {
namespace {

using nlohmann::json;

class VisibilityE2eTest : public CliSuite {
 protected:
  static void SetUpTestSuite() {
    StartServer({});
    outer_ = visibility::testing::Sphere(Eigen::Vector3f::Zero(), 1.0f, 80, 160);
    inner_ = visibility::testing::Sphere(Eigen::Vector3f::Zero(), 0.5f, 40, 80);
    ASSERT_TRUE(io::WriteVtp(outer_, Path("outer.vtp")).ok());
    ASSERT_TRUE(io::WriteVtp(inner_, Path("inner.vtp")).ok());
  }
  static std::string Import(const std::string& session, const std::string& file) {
    return CliJson({"import", "--session", session, Path(file)}).at("object");
  }
  static inline mesh::PolyData outer_, inner_;
};

TEST_F(VisibilityE2eTest, ConcentricSpheresGiveTheClosedFormsOverAViewSet) {
  const std::string s = NewSession();
  const std::string outer = Import(s, "outer.vtp"), inner = Import(s, "inner.vtp");
  const json r = CliJson({"visibility", "--session", s, "--item", outer, "--item", inner, "--views", "6",
                          "--width", "640", "--height", "480"});
  ASSERT_EQ(r.at("views").size(), 6u);
  // Render's fit: the box's bounding sphere (radius sqrt(3) * 1.1) fills the 30-degree view.
  const double d = std::sqrt(3.0) * 1.1 / std::sin(15 * std::numbers::pi / 180);
  const double expected = 0.5 * (1 - 1 / d);
  for (const json& v : r.at("views")) {
    for (const char* key : {"azimuth", "elevation", "coverage", "depth_complexity_mean", "depth_complexity_max", "items"})
      EXPECT_TRUE(v.contains(key)) << key;
    const json& items = v.at("items");
    ASSERT_EQ(items.size(), 2u);
    EXPECT_EQ(items[0].at("object"), outer);
    EXPECT_NEAR(items[0].at("visible_area_fraction").get<double>(), expected, 0.02 * expected);
    EXPECT_EQ(items[1].at("visible_area_fraction").get<double>(), 0.0);
    EXPECT_EQ(items[1].at("occluded_fraction").get<double>(), 1.0);
    EXPECT_EQ(items[1].at("occluded_by").at(outer).get<double>(), 1.0);
    EXPECT_EQ(items[0].at("occluded_fraction").get<double>(), 0.0);
    EXPECT_EQ(v.at("depth_complexity_max").get<double>(), 4.0);
    EXPECT_GT(v.at("depth_complexity_mean").get<double>(), 2.0);
    EXPECT_LT(v.at("depth_complexity_mean").get<double>(), 4.0);
  }
  const json& mean = r.at("mean");
  EXPECT_TRUE(mean.at("azimuth").is_null());
  double coverage = 0;
  for (const json& v : r.at("views")) coverage += v.at("coverage").get<double>() / 6;
  EXPECT_NEAR(mean.at("coverage").get<double>(), coverage, 1e-12);
  EXPECT_NEAR(mean.at("items")[0].at("visible_area_fraction").get<double>(), expected, 0.015 * expected);
  EXPECT_GT(r.at("seconds").get<double>(), 0);
  EXPECT_EQ(r.at("rays").get<uint64_t>(), 2ull * 6 * 640 * 480);
}

// The depth-complexity picture shows what Render draws: at every picked pixel the picture has
// layers exactly where Render's pick hits, and the picked point lies on that pixel's ray.
TEST_F(VisibilityE2eTest, DepthComplexityPixelsAreRendersPixels) {
  const std::string s = NewSession();
  const std::string outer = Import(s, "outer.vtp"), inner = Import(s, "inner.vtp");
  const int w = 320, h = 240;
  std::vector<std::string> args = {"render", "--session", s, "--item", outer, "--item", inner, "--width",
                                   std::to_string(w), "--height", std::to_string(h), "--out", Path("shaded.png")};
  // A row through the centre, across the silhouette, and a few pixels elsewhere.
  std::vector<std::pair<int, int>> pixels;
  for (int x = 60; x < 260; x += 3) pixels.emplace_back(x, h / 2);
  for (int y = 40; y < 200; y += 7) pixels.emplace_back(w / 2 + 17, y);
  for (const auto& [x, y] : pixels) args.insert(args.end(), {"--pick", std::to_string(x) + "," + std::to_string(y)});
  args.insert(args.begin(), "--json");
  const CommandResult rendered = Cli(args);
  if (rendered.exit_code != 0 && SaysNoRenderer(rendered.err)) CLEARFLOW_SKIP_WITHOUT_RENDERER(rendered.err);
  ASSERT_EQ(rendered.exit_code, 0) << rendered.err;
  const json picks = json::parse(rendered.out).at("picks");
  ASSERT_EQ(picks.size(), pixels.size());

  const json dc = CliJson({"render", "--session", s, "--item", outer, "--item", inner, "--width", std::to_string(w),
                           "--height", std::to_string(h), "--depth-complexity", "--out", Path("layers.png")});
  EXPECT_EQ(dc.at("depth_complexity_max").get<double>(), 4.0);
  std::ifstream file(Path("layers.png"), std::ios::binary);
  const std::vector<uint8_t> png((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  auto image = render::DecodePng(png);
  ASSERT_TRUE(image.ok()) << image.status();
  ASSERT_EQ(image->width, w);
  ASSERT_EQ(image->height, h);
  const uint8_t* background = image->Pixel(2, 2);  // a corner: no layers
  auto has_layers = [&](int x, int y) {
    const uint8_t* p = image->Pixel(x, y);
    return p[0] != background[0] || p[1] != background[1] || p[2] != background[2];
  };
  // The same scene as the server builds: the camera Render fits, its clip planes, its rays.
  const visibility::SceneItem items[] = {{"outer", &outer_}, {"inner", &inner_}};
  auto scene = visibility::RayScene::Build(items);
  ASSERT_TRUE(scene.ok());
  view::Camera camera;  // render's defaults: azimuth 30, elevation 25, zoom 1
  camera.FitToBounds(scene->fit_lo(), scene->fit_hi(), float(w) / float(h));
  const view::PixelRays rays(camera, w, h, view::FitDepthRange(camera, scene->vertex_lo(), scene->vertex_hi()));
  int hits = 0;
  for (size_t i = 0; i < pixels.size(); ++i) {
    const auto [x, y] = pixels[i];
    const bool hit = picks[i].at("hit").get<bool>();
    EXPECT_EQ(has_layers(x, y), hit) << x << "," << y;
    if (!hit) continue;
    ++hits;
    const Eigen::Vector3f p(picks[i].at("point")[0].get<float>(), picks[i].at("point")[1].get<float>(),
                            picks[i].at("point")[2].get<float>());
    const view::Ray ray = rays.At(x, y);
    const float t = (p - ray.origin).dot(ray.direction);
    EXPECT_LT((ray.origin + t * ray.direction - p).norm(), 2e-3f) << x << "," << y;  // on the ray
    std::vector<visibility::Hit> crossings;
    scene->AllHits(ray, crossings);
    ASSERT_FALSE(crossings.empty());
    EXPECT_NEAR(crossings[0].t, t, 0.02f) << x << "," << y;  // the first crossing is the picked point
  }
  EXPECT_GT(hits, 20);
  EXPECT_LT(hits, int(pixels.size()));
}

TEST_F(VisibilityE2eTest, BadRequestsNameTheFieldAndTheServerKeepsServing) {
  const std::string s = NewSession();
  const std::string outer = Import(s, "outer.vtp");
  mesh::PolyData points;
  points.points = {Eigen::Vector3f::Zero(), Eigen::Vector3f::Ones()};
  ASSERT_TRUE(io::WriteVtp(points, Path("points.vtp")).ok());
  const std::string dots = Import(s, "points.vtp");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--item", outer, "--views", "0"}, "views must be in [1, 1024], got 0"},
      {{"--item", outer, "--views", "1025"}, "views must be in [1, 1024], got 1025"},
      {{"--item", outer, "--width", "9000"}, "width and height must be in [1, 8192]"},
      {{"--item", dots}, "items[0] '" + dots + "' holds only points"},
      {{"--item", outer, "--elevation", "90"}, "camera.elevation_deg"},
  };
  for (const auto& [extra, message] : cases) {
    std::vector<std::string> args = {"visibility", "--session", s};
    args.insert(args.end(), extra.begin(), extra.end());
    const CommandResult r = Cli(args);
    EXPECT_EQ(r.exit_code, 2) << message << ": " << r.err;
    EXPECT_NE(r.err.find("INVALID_ARGUMENT"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  const CommandResult missing = Cli({"visibility", "--session", s, "--item", s + "/objects/99"});
  EXPECT_EQ(missing.exit_code, 3) << missing.err;
  EXPECT_NE(missing.err.find("items[0]"), std::string::npos) << missing.err;

  client::ClearFlowClient client(server_->address());
  v1::ComputeVisibilityRequest empty;
  empty.set_session(s);
  auto no_items = client.ComputeVisibility(empty);
  EXPECT_EQ(no_items.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(no_items.status().message().find("items must name at least one object"), std::string::npos);
  ASSERT_EQ(status::FieldViolationsOf(no_items.status()).size(), 1u) << no_items.status();
  EXPECT_EQ(status::FieldViolationsOf(no_items.status())[0].field, "items");

  // A non-finite vertex: refused on import, or by ComputeVisibility naming the point.
  mesh::PolyData nan = visibility::testing::Square(Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX(),
                                                   Eigen::Vector3f::UnitZ(), 1, 1);
  nan.points[3].x() = NAN;
  ASSERT_TRUE(io::WriteVtp(nan, Path("nan.vtp")).ok());
  const CommandResult imported = Cli({"--json", "import", "--session", s, Path("nan.vtp")});
  if (imported.exit_code == 0) {
    const std::string name = json::parse(imported.out).at("object");
    const CommandResult r = Cli({"visibility", "--session", s, "--item", outer, "--item", name});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("items[1].points[3] is not finite"), std::string::npos) << r.err;
  } else {
    EXPECT_EQ(imported.exit_code, 2) << imported.err;
    EXPECT_NE(imported.err.find("INVALID_ARGUMENT"), std::string::npos) << imported.err;
  }
  // Still serving: a small request succeeds.
  const json ok = CliJson({"visibility", "--session", s, "--item", outer, "--width", "64", "--height", "48"});
  EXPECT_EQ(ok.at("views").size(), 1u);
}

}  // namespace
}  // namespace clearflow::testing
