// End to end: `clearflow reform` and `reform-family` (Paper D) through the real server and CLI:
// the JSON keys, the isometric unrolling of the developable scroll (CGAL's anchor
// mesh), the flat .vtp's contract (same vertices and triangles, z = 0, the metric arrays),
// derived objects that keep the user's object numbers, time surfaces that carry sampled
// attributes and a family name, the stack and the statistics, and bad requests that name
// their field while the server keeps serving.
#include <gtest/gtest.h>

#include <cmath>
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

const std::string kScroll = std::string(CLEARFLOW_SHARED_DIR) + "/anchors/algos/meshes/scroll.vtp";
constexpr char kGyre[] = "builtin/double_gyre";

class ReformE2eTest : public CliSuite {
 protected:
  // Five time surfaces of the double gyre from a vertical strip (developable members: the
  // slab's flow has no z component), vorticity sampled at every vertex.
  static json GyreFamily(const std::string& session) {
    return CliJson({"time-surfaces", kGyre, "--origin", "0.3,0.2,0.002", "--edge-p", "1.2,0.5,0",
                    "--edge-q", "0,0,0.016", "--res-p", "40", "--res-q", "6", "--output-times",
                    "0:4:5", "--attribute", "vorticity", "--step", "0.05", "--session", session});
  }
};

TEST_F(ReformE2eTest, ScrollUnrollsIsometricallyAndKeepsItsVertices) {
  const std::string s = NewSession();
  ASSERT_EQ(Cli({"import", "--session", s, kScroll}).exit_code, 0);
  const std::string out = Path("scroll_flat.vtp");
  const json r = CliJson({"reform", s + "/objects/1", "--session", s, "--tensor-lines", "20", "--out", out});
  for (const char* key : {"object", "iterations", "seconds", "energy", "area_ratio", "area_symmetric",
                          "conformal", "flips", "tensor_lines"})
    ASSERT_TRUE(r.contains(key)) << key;
  EXPECT_EQ(r.at("object"), s + "/objects/1/reformed");
  EXPECT_EQ(r.at("tensor_lines"), s + "/objects/1/tensor_lines");
  EXPECT_EQ(r.at("flips"), 0);
  // Developable: area and angles within 1e-3 of 1 (CGAL's ARAP: 1.0002 / 1.0002 here).
  EXPECT_NEAR(r.at("area_symmetric").at("mean").get<double>(), 1.0, 1e-3);
  EXPECT_NEAR(r.at("conformal").at("mean").get<double>(), 1.0, 1e-3);
  EXPECT_LT(r.at("area_ratio").at("max").get<double>(), 1.01);
  EXPECT_GT(r.at("area_ratio").at("min").get<double>(), 0.99);

  auto source = io::ReadVtp(kScroll);
  auto flat = io::ReadVtp(out);
  ASSERT_TRUE(source.ok() && flat.ok());
  ASSERT_EQ(flat->points.size(), source->points.size());
  EXPECT_EQ(flat->triangles, source->triangles);
  for (const auto& p : flat->points) ASSERT_EQ(p.z(), 0.0f);
  for (const char* array : {"metric_area", "metric_eigenvalues", "metric_e0", "metric_e1"})
    EXPECT_NE(flat->FindPointArray(array), nullptr) << array;
  // The metric of an isometry is the identity: area change 1 everywhere (interior points).
  const mesh::DataArray* area = flat->FindPointArray("metric_area");
  double mean = 0;
  for (float v : area->values) mean += v;
  EXPECT_NEAR(mean / double(area->values.size()), 1.0, 2e-3);
  EXPECT_TRUE(fs::exists(Path("scroll_flat_tensor_lines.vtp")));

  // Derived results take no ordinals: the next computed object is objects/2.
  const json objects = CliJson({"objects", s});
  ASSERT_EQ(objects.size(), 3u);
  EXPECT_EQ(objects[1].at("kind"), "reformed_surface");
  EXPECT_EQ(objects[2].at("kind"), "tensor_lines");
  const json family = GyreFamily(s);
  EXPECT_EQ(family.at("members")[0].at("object"), s + "/objects/2");
  // Reforming again replaces the reformed copy instead of adding one.
  CliJson({"reform", s + "/objects/1", "--session", s, "--iterations", "5"});
  EXPECT_EQ(CliJson({"objects", s}).size(), 3u + 5u);
}

TEST_F(ReformE2eTest, FamilyIsReformedStackedAndSummarized) {
  const std::string s = NewSession();
  const json fam = GyreFamily(s);
  ASSERT_EQ(fam.at("members").size(), 5u);
  const std::string family = fam.at("family");
  EXPECT_EQ(family, s + "/families/1");
  // Every member has the vorticity sampled at its own time, and is listed with its family.
  for (const json& o : CliJson({"objects", s})) {
    EXPECT_EQ(o.at("family"), family);
    bool has = false;
    for (const json& a : o.at("point_arrays")) has = has || a == "vorticity";
    EXPECT_TRUE(has) << o.dump();
  }
  std::vector<std::string> args = {"reform-family"};
  for (const json& m : fam.at("members")) args.push_back(m.at("object"));
  const std::string dir = Path("family");
  for (const std::string& a : std::vector<std::string>{"--session", s, "--statistic", "vorticity_magnitude", "--reference", "0",
                              "--out-dir", dir, "--opacity-by", "vorticity_magnitude:0=0.1,3=0.9"})
    args.push_back(a);
  const json r = CliJson(args);
  for (const char* key : {"members", "stack", "statistics", "seconds"}) ASSERT_TRUE(r.contains(key)) << key;
  ASSERT_EQ(r.at("members").size(), 5u);
  for (size_t k = 0; k < 5; ++k) {
    const json& m = r.at("members")[k];
    for (const char* key : {"source", "object", "iterations", "area_symmetric_mean", "alignment_rms"})
      ASSERT_TRUE(m.contains(key)) << key;
    EXPECT_EQ(m.at("source"), fam.at("members")[k].at("object"));
    EXPECT_EQ(m.at("object"), m.at("source").get<std::string>() + "/reformed");
    // Vertical strips are developable: nearly isometric layouts.
    EXPECT_LT(m.at("area_symmetric_mean").get<double>(), 1.02) << k;
    if (k == 0) {
      EXPECT_EQ(m.at("alignment_rms").get<double>(), 0.0);
    }
    EXPECT_TRUE(std::isfinite(m.at("alignment_rms").get<double>()));
  }
  EXPECT_EQ(r.at("stack"), fam.at("members")[0].at("object").get<std::string>() + "/stack");
  EXPECT_EQ(r.at("statistics"), fam.at("members")[0].at("object").get<std::string>() + "/statistics");
  for (const char* file : {"member_0.vtp", "member_4.vtp", "stack.vtp", "statistics.vtp", "stack.png",
                           "statistics.png", "member_0_metric.png"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / file)) << file;
  auto stack = io::ReadVtp((fs::path(dir) / "stack.vtp").string());
  ASSERT_TRUE(stack.ok());
  EXPECT_EQ(stack->points.size(), 5u * 240u);
  ASSERT_NE(stack->FindPointArray("member"), nullptr);
  auto stats = io::ReadVtp((fs::path(dir) / "statistics.vtp").string());
  ASSERT_TRUE(stats.ok());
  EXPECT_GT(stats->verts.size(), 0u);
  for (const char* array : {"mean", "median", "variance", "q1", "q3", "iqr"})
    EXPECT_NE(stats->FindPointArray(array), nullptr) << array;

  // The family name stands for its members.
  const json by_name = CliJson({"reform-family", family, "--session", s, "--spacing", "0.5"});
  ASSERT_EQ(by_name.at("members").size(), 5u);
  EXPECT_TRUE(by_name.at("statistics").is_null());
}

TEST_F(ReformE2eTest, BadRequestsNameTheirField) {
  const std::string s = NewSession();
  ASSERT_EQ(Cli({"import", "--session", s, kScroll}).exit_code, 0);
  EXPECT_EQ(CliErrorField({"reform", s + "/objects/1", "--session", s, "--iterations", "20000"}),
            "params.max_iterations");
  EXPECT_EQ(CliErrorField({"reform", s + "/objects/1", "--session", s, "--tolerance", "2"}), "params.tolerance");
  EXPECT_EQ(CliErrorField({"reform", s + "/objects/1", "--session", s, "--tensor-lines", "20001"}),
            "tensor_lines");
  EXPECT_EQ(CliErrorField({"reform", s + "/objects/9", "--session", s}, 3), "");
  // Streamlines have no triangles.
  const std::string seeds = Path("seed.csv");
  { std::ofstream(seeds) << "1,1,1\n"; }
  ASSERT_EQ(Cli({"streamlines", "builtin/abc", "--seeds", seeds, "--session", s}).exit_code, 0);
  EXPECT_EQ(CliErrorField({"reform", s + "/objects/2", "--session", s}), "object");
  const json fam = GyreFamily(s);
  const std::string m0 = fam.at("members")[0].at("object"), m1 = fam.at("members")[1].at("object");
  EXPECT_EQ(CliErrorField({"reform-family", m0, s + "/objects/1", "--session", s}), "objects[1]");
  EXPECT_EQ(CliErrorField({"reform-family", m0, m1, "--session", s, "--statistic", "vorticity_magnitude",
                           "--reference", "2"}),
            "reference");
  EXPECT_EQ(CliErrorField({"reform-family", m0, m1, "--session", s, "--statistic", "no_such_array"}),
            "statistic");
  // Still serving.
  EXPECT_EQ(CliJson({"reform", s + "/objects/1", "--session", s}).at("flips"), 0);
}

}  // namespace
}  // namespace clearflow::testing
