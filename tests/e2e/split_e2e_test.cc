// End to end: `clearflow split` (Paper C) through the real server and CLI: the issue's
// acceptance commands and JSON keys, a tree whose pieces tile their parents, the files of
// --out-dir, session objects that a later split replaces, splitting a piece again, and bad
// requests that name their field while the server keeps serving.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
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

class SplitE2eTest : public CliSuite {
 protected:
  // The stream surface of the ABC flow.
  static std::string AbcSurface(const std::string& s) {
    const json r = CliJson({"stream-surface", "builtin/abc", "--seed-line", "1,2,3.14159:5,2,3.14159", "--length",
                            "12", "--session", s});
    return r.value("object", "");
  }
};

double MeshArea(const mesh::PolyData& m) {
  double a = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d p = m.points[size_t(t[0])].cast<double>(), q = m.points[size_t(t[1])].cast<double>(),
                          r = m.points[size_t(t[2])].cast<double>();
    a += 0.5 * (q - p).cross(r - p).norm();
  }
  return a;
}

TEST_F(SplitE2eTest, AcceptanceCommandsGiveATreeThatTilesTheSurface) {
  const std::string s = NewSession();
  const std::string surface = AbcSurface(s);
  ASSERT_EQ(surface, s + "/objects/1");
  const std::string dir = Path("split");
  const json r = CliJson({"split", surface, "--session", s, "--levels", "3", "--explode", "1", "--out-dir", dir});
  for (const char* key : {"nodes", "leaves", "exploded", "seconds", "visibility"}) ASSERT_TRUE(r.contains(key)) << key;
  const json& nodes = r.at("nodes");
  ASSERT_GE(nodes.size(), 3u) << "the surface is cut at least once";
  EXPECT_TRUE(nodes[0].at("parent").is_null());
  int inner = 0;
  for (const json& n : nodes) {
    for (const char* key : {"id", "parent", "depth", "area", "mean_complexity", "object", "cut"})
      ASSERT_TRUE(n.contains(key)) << key;
    EXPECT_LE(n.at("depth").get<int>(), 3);
    const std::string id = std::to_string(n.at("id").get<int>());
    EXPECT_EQ(n.at("object"), surface + "/split/node_" + id);
    // The piece as written: q and time intact, its area the node's.
    auto piece = io::ReadVtp((fs::path(dir) / ("node_" + id + ".vtp")).string());
    ASSERT_TRUE(piece.ok()) << piece.status();
    for (const char* array : {"q", "time", "complexity"}) EXPECT_NE(piece->FindPointArray(array), nullptr) << array;
    EXPECT_NEAR(MeshArea(*piece) / n.at("area").get<double>(), 1.0, 1e-5);
    if (n.at("cut").is_null()) continue;
    ++inner;
    const json& cut = n.at("cut");
    for (const char* key : {"kind", "value", "score", "object"}) ASSERT_TRUE(cut.contains(key)) << key;
    EXPECT_TRUE(cut.at("kind") == "streamline" || cut.at("kind") == "timeline") << cut.at("kind");
    EXPECT_GT(cut.at("score").get<double>(), 0);
    EXPECT_TRUE(fs::exists(fs::path(dir) / ("cut_" + id + ".vtp")));
    const json& children = n.at("children");
    ASSERT_EQ(children.size(), 2u);
    const double a = nodes[children[0].get<size_t>()].at("area"), b = nodes[children[1].get<size_t>()].at("area");
    EXPECT_NEAR((a + b) / n.at("area").get<double>(), 1.0, 1e-9) << "node " << id;
  }
  EXPECT_EQ(inner + 1, int(r.at("leaves").size())) << "a binary tree";
  double leaves = 0;
  for (const json& l : r.at("leaves")) leaves += nodes[l.get<size_t>()].at("area").get<double>();
  EXPECT_NEAR(leaves / nodes[0].at("area").get<double>(), 1.0, 1e-9);
  // The visibility figures, and the exploded view shows more of the surface than the rolled one.
  for (const char* side : {"before", "after"})
    for (const char* key : {"visible_area_fraction", "depth_complexity_mean"})
      ASSERT_TRUE(r.at("visibility").at(side).contains(key)) << side << "." << key;
  EXPECT_GE(r.at("visibility").at("after").at("visible_area_fraction").get<double>(),
            r.at("visibility").at("before").at("visible_area_fraction").get<double>());
  // tree.json is the JSON the verb printed; the pictures exist.
  std::ifstream tree(fs::path(dir) / "tree.json");
  EXPECT_EQ(json::parse(tree).at("nodes"), nodes);
  for (const char* png : {"stage_0.png", "exploded.png"}) EXPECT_TRUE(fs::exists(fs::path(dir) / png)) << png;
  // The exploded leaves are session objects one can draw, like every node.
  EXPECT_EQ(r.at("exploded").size(), size_t(r.at("leaves").size() + inner));
  EXPECT_EQ(Cli({"render", "--session", s, "--item", nodes[1].at("object"), "--item", r.at("exploded")[0], "--out",
                 Path("node.png")})
                .exit_code,
            0);

  // Splitting again with fewer levels replaces the tree: no node of the first split is left over.
  const json again = CliJson({"split", surface, "--session", s, "--levels", "1", "--no-visibility"});
  EXPECT_EQ(again.at("nodes").size(), 3u);
  EXPECT_TRUE(again.at("visibility").is_null());
  const json objects = CliJson({"objects", s});
  int split_nodes = 0;
  for (const json& o : objects)
    if (o.at("name").get<std::string>().find("/split/node_") != std::string::npos) ++split_nodes;
  EXPECT_EQ(split_nodes, 3);
  // A piece is again a parameterized surface: it splits too.
  const json piece = CliJson({"split", again.at("nodes")[1].at("object"), "--session", s, "--levels", "1",
                              "--no-visibility"});
  EXPECT_GE(piece.at("nodes").size(), 1u);
}

TEST_F(SplitE2eTest, BadRequestsNameTheirField) {
  const std::string s = NewSession();
  const std::string surface = AbcSurface(s);
  EXPECT_EQ(CliErrorField({"split", surface, "--session", s, "--levels", "17"}), "levels");
  EXPECT_EQ(CliErrorField({"split", surface, "--session", s, "--explode", "-1"}), "explode");
  EXPECT_EQ(CliErrorField({"split", surface, "--session", s, "--explode", "101"}), "explode");
  EXPECT_EQ(CliErrorField({"split", surface, "--session", s, "--min-complexity", "-0.5"}), "min_complexity");
  EXPECT_EQ(CliErrorField({"split", surface, "--session", s, "--candidates", "1"}), "candidates");
  EXPECT_EQ(CliErrorField({"split", surface, "--session", s, "--views", "5000"}), "visibility_views");
  EXPECT_EQ(CliErrorField({"split", s + "/objects/9", "--session", s}, 3), "");
  // A mesh without q and time (CGAL's scroll) and streamlines (no triangles): the object.
  ASSERT_EQ(Cli({"import", "--session", s, kScroll}).exit_code, 0);
  EXPECT_EQ(CliErrorField({"split", s + "/objects/2", "--session", s}), "object");
  const std::string seeds = Path("seed.csv");
  { std::ofstream(seeds) << "1,1,1\n"; }
  ASSERT_EQ(Cli({"streamlines", "builtin/abc", "--seeds", seeds, "--session", s}).exit_code, 0);
  EXPECT_EQ(CliErrorField({"split", s + "/objects/3", "--session", s}), "object");
  // Levels 0: the root alone, its complexity measured.
  const json root = CliJson({"split", surface, "--session", s, "--levels", "0", "--no-visibility"});
  ASSERT_EQ(root.at("nodes").size(), 1u);
  EXPECT_EQ(root.at("nodes")[0].at("stop"), "levels");
  EXPECT_TRUE(root.at("nodes")[0].at("cut").is_null());
  // The pivot given is the one used; a non-finite one is refused by the CLI before sending.
  const json pivoted = CliJson({"split", surface, "--session", s, "--levels", "1", "--no-visibility", "--pivot", "3,2,3.5"});
  EXPECT_EQ(pivoted.at("pivot"), json::array({3.0, 2.0, 3.5}));
  EXPECT_NE(Cli({"split", surface, "--session", s, "--pivot", "nan,0,0"}).exit_code, 0);
  EXPECT_NE(Cli({"split", surface, "--session", s, "--cuts", "diagonals"}).exit_code, 0);
  // Still serving.
  EXPECT_GE(CliJson({"split", surface, "--session", s, "--levels", "1", "--no-visibility"}).at("nodes").size(), 1u);
}

}  // namespace
}  // namespace clearflow::testing
