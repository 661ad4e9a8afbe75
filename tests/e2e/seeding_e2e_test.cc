// End to end: `clearflow seed-surfaces` (Paper E) through the real server and CLI: the JSON keys
// the issue names, the files of --out-dir, the session objects, every method, a stream surface
// from a curved --seed-curve, and bad requests that name their field while the server serves on.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "common/io/vtp_reader.h"
#include "tests/e2e/cli_suite.h"

namespace clearflow::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class SeedingE2eTest : public CliSuite {};

// The inputs on the flow of Fig. 4.11, less the count.
const std::vector<std::string> kSeedAny = {"seed-surfaces", "builtin/converging_diverging", "--point", "-0.6,0.3,0",
                                           "--width", "0.3", "--length", "1.6", "--views", "6"};

std::vector<std::string> With(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}
const std::vector<std::string> kSeed = With(kSeedAny, {"--count", "2"});

TEST_F(SeedingE2eTest, JsonKeysFilesAndObjects) {
  const std::string s = NewSession();
  const std::string dir = Path("seeding");
  const json r = CliJson(With(kSeed, {"--session", s, "--out-dir", dir, "--image-width", "320", "--image-height", "240"}));
  for (const char* key : {"method", "surfaces", "plane", "streamlines", "stages", "figures", "seconds"})
    ASSERT_TRUE(r.contains(key)) << key;
  EXPECT_EQ(r.at("method"), "similarity");
  ASSERT_EQ(r.at("surfaces").size(), 2u);
  for (const char* stage : {"streamlines", "hausdorff", "mds", "tensor", "curves", "surfaces"})
    EXPECT_GT(r.at("stages").at(stage).get<double>(), 0.0) << stage;
  for (const char* figure :
       {"depth_complexity_mean", "visible_area_fraction", "occluded_fraction", "self_intersections", "redundancy"})
    ASSERT_TRUE(r.at("figures").contains(figure)) << figure;
  EXPECT_GT(r.at("streamlines").get<int>(), 100);
  for (size_t k = 0; k < 2; ++k) {
    const json& surface = r.at("surfaces")[k];
    for (const char* key : {"object", "seed_curve", "triangles", "area"}) ASSERT_TRUE(surface.contains(key)) << key;
    EXPECT_GT(surface.at("triangles").get<int>(), 0);
    EXPECT_GT(surface.at("area").get<double>(), 0.0);
    EXPECT_EQ(surface.at("seed_curve"), surface.at("object").get<std::string>() + "/seed_curve");
    const auto mesh = io::ReadVtp(fs::path(dir) / ("surface_" + std::to_string(k) + ".vtp"));
    ASSERT_TRUE(mesh.ok()) << mesh.status();
    EXPECT_EQ(mesh->triangles.size(), surface.at("triangles").get<size_t>());
    const auto curve = io::ReadVtp(fs::path(dir) / ("seed_curve_" + std::to_string(k) + ".vtp"));
    ASSERT_TRUE(curve.ok()) << curve.status();
    EXPECT_EQ(curve->NumLines(), 1);
  }
  const auto plane = io::ReadVtp(fs::path(dir) / "plane.vtp");
  ASSERT_TRUE(plane.ok()) << plane.status();
  for (const char* name : {"lambda_min", "lambda_max", "e_min", "e_max"})
    EXPECT_NE(plane->FindPointArray(name), nullptr) << name;
  for (const char* png : {"plane.png", "view.png"}) {
    ASSERT_TRUE(fs::exists(fs::path(dir) / png)) << png;
    EXPECT_GT(fs::file_size(fs::path(dir) / png), 1000u) << png;
  }
  // The objects are the session's: the surfaces, their curves, the plane.
  const json objects = CliJson({"objects", s});
  std::string listed = objects.dump();
  for (const json& surface : r.at("surfaces")) {
    EXPECT_NE(listed.find(surface.at("object").get<std::string>()), std::string::npos);
    EXPECT_NE(listed.find(surface.at("seed_curve").get<std::string>()), std::string::npos);
  }
  EXPECT_NE(listed.find(r.at("plane").get<std::string>()), std::string::npos);
  EXPECT_NE(listed.find("seeding_plane"), std::string::npos);
}

TEST_F(SeedingE2eTest, EveryMethodWithoutASession) {
  for (const std::string method : {"similarity", "edmunds2011", "edmunds2012"}) {
    const json r = CliJson(With(kSeed, {"--method", method, "--no-figures"}));
    ASSERT_TRUE(r.is_object()) << method;
    EXPECT_EQ(r.at("method"), method);
    EXPECT_GE(r.at("surfaces").size(), 1u) << method;
    EXPECT_TRUE(r.at("figures").is_null()) << "--no-figures";
  }
}

TEST_F(SeedingE2eTest, AStreamSurfaceFromACurvedSeedCurve) {
  const std::string csv = Path("curve.csv");
  std::ofstream(csv) << "x,y,z\n-0.6,0.2,0\n-0.6,0.15,0.15\n-0.6,0,0.2\n";
  const json r = CliJson(
      {"stream-surface", "builtin/converging_diverging", "--seed-curve", csv, "--length", "1", "--out", Path("c.vtp")});
  ASSERT_TRUE(r.is_object());
  EXPECT_GT(r.value("triangles", 0), 100);
  EXPECT_EQ(CliErrorField({"stream-surface", "builtin/converging_diverging", "--seed-curve", csv, "--seed-line",
                           "0,0,0:1,0,0", "--length", "1", "--out", Path("c.vtp")}),
            "");
  std::ofstream(Path("one.csv")) << "0,0,0\n";
  EXPECT_EQ(CliErrorField({"stream-surface", "builtin/converging_diverging", "--seed-curve", Path("one.csv"),
                           "--length", "1", "--out", Path("c.vtp")}),
            "seed_curve");
}

TEST_F(SeedingE2eTest, BadRequestsNameTheirField) {
  EXPECT_EQ(CliErrorField({"seed-surfaces", "builtin/converging_diverging", "--point", "5,0,0", "--width", "0.3",
                           "--length", "1"}),
            "point");
  EXPECT_EQ(CliErrorField(With(kSeedAny, {"--count", "0"})), "count");
  EXPECT_EQ(CliErrorField(With(kSeedAny, {"--count", "65"})), "count");
  EXPECT_EQ(CliErrorField({"seed-surfaces", "builtin/converging_diverging", "--point", "-0.6,0.3,0", "--width", "0",
                           "--length", "1"}),
            "width");
  EXPECT_EQ(CliErrorField({"seed-surfaces", "builtin/converging_diverging", "--point", "-0.6,0.3,0", "--width",
                           "-0.2", "--length", "1"}),
            "width");
  EXPECT_EQ(CliErrorField(With(kSeed, {"--grid", "300"})), "grid");
  // A stagnation point: FAILED_PRECONDITION (exit 1) naming the point.
  const CommandResult stagnant =
      Cli({"--json", "seed-surfaces", "builtin/saddle", "--point", "0,0,0", "--width", "0.3", "--length", "1"});
  EXPECT_EQ(stagnant.exit_code, 1) << stagnant.err;
  EXPECT_NE(stagnant.err.find("FAILED_PRECONDITION"), std::string::npos) << stagnant.err;
  EXPECT_NE(stagnant.err.find("point"), std::string::npos) << stagnant.err;
  // The server still serves.
  EXPECT_TRUE(CliJson(With(kSeedAny, {"--count", "1", "--no-figures"})).is_object());
}

}  // namespace
}  // namespace clearflow::testing
