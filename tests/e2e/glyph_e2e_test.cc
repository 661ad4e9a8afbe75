// End to end: `clearflow glyphs` (ComputeGlyphs) on the embedded ABC flow: the JSON keys,
// the counts the technique promises (every relevant sample covered once, pruning fewer glyphs,
// tau = 1 the regular grid, more glyphs for a higher tau), the .vtp it writes, drawing the stored
// set, and bad requests that name their field while the server keeps serving.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "common/io/vtp_reader.h"
#include "tests/e2e/cli_suite.h"
#include "tests/renderer_requirement.h"

namespace clearflow::testing {
namespace {

using nlohmann::json;

class GlyphE2eTest : public CliSuite {};

int64_t Sum(const json& attributes, const char* key) {
  int64_t total = 0;
  for (const json& a : attributes) total += a.at(key).get<int64_t>();
  return total;
}

TEST_F(GlyphE2eTest, PresetBoxReportsCountsAndTheClutterOfEachStage) {
  const std::string out = Path("abc_glyphs.vtp");
  // Stride 8 (16^3 samples): the clutter pass casts rays at the triangles of every stage's
  // glyphs, 12k in the regular grid.
  const json r = CliJson({"glyphs", "builtin/abc", "--preset", "box", "--threshold", "0.9", "--stride", "8",
                          "--out", out});
  for (const char* key : {"glyphs", "attributes", "threshold", "clutter", "seconds", "object", "out"})
    ASSERT_TRUE(r.contains(key)) << key;
  EXPECT_EQ(r.at("threshold").get<double>(), 0.9);
  EXPECT_TRUE(r.at("object").is_null());
  EXPECT_EQ(r.at("out"), out);
  const json& attributes = r.at("attributes");
  ASSERT_EQ(attributes.size(), 3u);
  const char* names[] = {"velocity", "vorticity", "strain"};
  for (size_t a = 0; a < 3; ++a) {
    const json& s = attributes[a];
    EXPECT_EQ(s.at("attribute"), names[a]);
    for (const char* key : {"samples", "relevant", "glyphs", "covered_samples"}) ASSERT_TRUE(s.contains(key)) << key;
    EXPECT_EQ(s.at("covered_samples"), s.at("relevant"));  // every relevant sample in one region
    EXPECT_GT(s.at("relevant").get<int64_t>(), 0);
    EXPECT_LE(s.at("relevant").get<int64_t>(), s.at("samples").get<int64_t>());
    EXPECT_LT(s.at("glyphs").get<int64_t>(), s.at("relevant").get<int64_t>());  // pruning thins
    EXPECT_GT(s.at("glyphs").get<int64_t>(), 0);
  }
  EXPECT_EQ(r.at("glyphs").get<int64_t>(), Sum(attributes, "glyphs"));
  const json& clutter = r.at("clutter");
  for (const char* stage : {"grid", "relevance", "pruned"}) {
    for (const char* key : {"glyphs", "coverage", "depth_complexity_mean", "occluded_fraction"})
      ASSERT_TRUE(clutter.at(stage).contains(key)) << stage << "." << key;
    EXPECT_GT(clutter.at(stage).at("coverage").get<double>(), 0) << stage;
    EXPECT_LE(clutter.at(stage).at("coverage").get<double>(), 1) << stage;
  }
  EXPECT_EQ(clutter.at("grid").at("glyphs").get<int64_t>(), Sum(attributes, "samples"));
  EXPECT_EQ(clutter.at("relevance").at("glyphs").get<int64_t>(), Sum(attributes, "relevant"));
  EXPECT_EQ(clutter.at("pruned").at("glyphs"), r.at("glyphs"));
  // Fewer glyphs at each stage; the regular grid of every sample is the most cluttered.
  EXPECT_LT(clutter.at("relevance").at("depth_complexity_mean").get<double>(),
            clutter.at("grid").at("depth_complexity_mean").get<double>());

  // The .vtp: one vertex per glyph, the documented arrays.
  auto poly = io::ReadVtp(out);
  ASSERT_TRUE(poly.ok()) << poly.status();
  EXPECT_EQ(int64_t(poly->verts.size()), r.at("glyphs").get<int64_t>());
  for (const char* array : {"attribute", "value", "magnitude", "radius", "opacity", "relevance", "coherency"})
    EXPECT_NE(poly->FindPointArray(array), nullptr) << array;
}

// The grid and relevance stages do not depend on tau (the server keeps their figures): the same
// for two thresholds, but a new transfer function is measured afresh.
TEST_F(GlyphE2eTest, ClutterOfTheTauIndependentStagesFollowsTheTransferFunctions) {
  const std::vector<std::string> base = {"glyphs", "builtin/abc", "--stride", "8"};
  auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return CliJson(args);
  };
  const json a = run({"--preset", "box", "--threshold", "0.8"});
  const json b = run({"--preset", "box", "--threshold", "0.95"});
  EXPECT_EQ(a.at("clutter").at("grid"), b.at("clutter").at("grid"));
  EXPECT_EQ(a.at("clutter").at("relevance"), b.at("clutter").at("relevance"));
  EXPECT_LE(a.at("glyphs").get<int64_t>(), b.at("glyphs").get<int64_t>());
  const json c = run({"--preset", "box", "--threshold", "0.8", "--relevance", "vorticity:q:2=0,3=1"});
  ASSERT_EQ(c.at("attributes").size(), 3u);  // the preset's three, one function replaced
  EXPECT_EQ(c.at("attributes")[1].at("relevance"), json::parse("[[2, 0], [3, 1]]"));
  EXPECT_EQ(c.at("clutter").at("grid"), a.at("clutter").at("grid"));
  EXPECT_LT(c.at("clutter").at("relevance").at("glyphs").get<int64_t>(),
            a.at("clutter").at("relevance").at("glyphs").get<int64_t>());
  EXPECT_EQ(c.at("clutter").at("relevance").at("glyphs").get<int64_t>(), Sum(c.at("attributes"), "relevant"));
}

TEST_F(GlyphE2eTest, TauOneIsTheRegularGridAndAHigherTauNeverGivesFewerGlyphs) {
  int64_t previous = 0;
  for (const char* tau : {"0.3", "0.7", "0.9", "0.97", "1"}) {
    const json r = CliJson({"glyphs", "builtin/abc", "--preset", "box", "--threshold", tau, "--no-clutter"});
    EXPECT_GE(r.at("glyphs").get<int64_t>(), previous) << tau;
    previous = r.at("glyphs").get<int64_t>();
    EXPECT_TRUE(r.at("clutter").is_null());
    if (std::string(tau) == "1") {
      EXPECT_EQ(previous, Sum(r.at("attributes"), "relevant"));
    }
  }
}

TEST_F(GlyphE2eTest, OwnTransferFunctionsAndAttributeChoice) {
  // Only vorticity, where Q > 1 (opacity ramps to 1 at Q = 2).
  const json r = CliJson({"glyphs", "builtin/abc", "--relevance", "vorticity:q:1=0,2=1", "--threshold", "1",
                          "--stride", "8", "--no-clutter"});
  ASSERT_EQ(r.at("attributes").size(), 1u);
  const json& a = r.at("attributes")[0];
  EXPECT_EQ(a.at("attribute"), "vorticity");
  EXPECT_EQ(a.at("detector"), "q");
  EXPECT_EQ(a.at("relevance"), json::parse("[[1, 0], [2, 1]]"));
  EXPECT_EQ(r.at("stride"), 8);
  EXPECT_GT(a.at("relevant").get<int64_t>(), 0);
  EXPECT_LT(a.at("relevant").get<int64_t>(), a.at("samples").get<int64_t>());
  // A preset restricted to one attribute.
  const json only = CliJson({"glyphs", "builtin/abc", "--preset", "box", "--attribute", "strain", "--no-clutter"});
  ASSERT_EQ(only.at("attributes").size(), 1u);
  EXPECT_EQ(only.at("attributes")[0].at("attribute"), "strain");
}

TEST_F(GlyphE2eTest, AStoredGlyphSetRendersWithLegends) {
  const std::string s = CliJson({"session-create"}).at("name");
  const json r = CliJson({"glyphs", "builtin/abc", "--preset", "box", "--session", s, "--no-clutter"});
  const std::string object = r.at("object");
  EXPECT_EQ(object.rfind(s + "/objects/", 0), 0u);
  const std::string png = Path("glyphs.png");
  const CommandResult render = Cli({"render", "--session", s, "--item", object, "--legend", "--out", png});
  if (render.exit_code != 0 && SaysNoRenderer(render.err)) CLEARFLOW_SKIP_WITHOUT_RENDERER(render.err);
  ASSERT_EQ(render.exit_code, 0) << render.err;
  EXPECT_GT(std::filesystem::file_size(png), 10'000u);
  const json objects = CliJson({"objects", s});
  EXPECT_NE(objects.dump().find("\"glyphs\""), std::string::npos) << objects.dump();
}

TEST_F(GlyphE2eTest, BadRequestsNameTheirFieldAndTheServerKeepsServing) {
  struct Case {
    std::vector<std::string> args;
    std::string field;
  };
  const std::vector<Case> cases = {
      {{"--preset", "box", "--threshold", "1.5"}, "threshold"},
      {{"--preset", "box", "--threshold", "-0.1"}, "threshold"},
      {{"--relevance", "velocity:q:1=0,0=1"}, "attributes[0].relevance.points[1].value"},
      {{"--relevance", "velocity:q:nan=1"}, "attributes[0].relevance.points[0].value"},
      {{"--relevance", "velocity:q:0=2"}, "attributes[0].relevance.points[0].opacity"},
      {{"--relevance", "vorticity:lambda3:0=1"}, "attributes[0].detector"},
      {{"--preset", "box", "--stride", "100000"}, "stride"},
      {{"--preset", "box", "--max-radius", "65"}, "max_radius"},
      {{"--preset", "manifold", "--main-flow", "0,0,0"}, "main_flow"},
      {{"--attribute", "velocity"}, "attributes[0]"},
      {{}, "attributes"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"glyphs", "builtin/abc", "--no-clutter"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const CommandResult r = Cli(args);
    EXPECT_NE(r.exit_code, 0) << c.field;
    EXPECT_NE(r.err.find("INVALID_ARGUMENT"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.field), std::string::npos) << c.field << ": " << r.err;
  }
  EXPECT_EQ(Cli({"glyphs", "builtin/nope", "--preset", "box"}).exit_code != 0, true);
  EXPECT_EQ(Cli({"describe", "builtin/abc"}).exit_code, 0);
}

}  // namespace
}  // namespace clearflow::testing
