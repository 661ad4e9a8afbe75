// End to end: path lines, path surfaces and the families (streak lines, time lines, streak
// surfaces, time surfaces) through the real server and CLI; the .vtp / .pvd files the CLI
// writes are read back with our own reader.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/io/vtp_reader.h"
#include "tests/e2e/cli_suite.h"

namespace clearflow::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr char kGyre[] = "builtin/double_gyre";  // t in [0, 10], [0, 2] x [0, 1] x [0, 0.02]

std::string WriteSeeds(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

mesh::PolyData Read(const std::string& path) {
  auto poly = io::ReadVtp(path);
  EXPECT_TRUE(poly.ok()) << path << ": " << poly.status();
  return poly.ok() ? *std::move(poly) : mesh::PolyData();
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class FamilyE2eTest : public CliSuite {
 protected:
  // A failing CLI call: exit code 2 (INVALID_ARGUMENT) and a message holding `field`.
  static void ExpectInvalid(const std::vector<std::string>& args, const std::string& field) {
    const CommandResult r = Cli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(field), std::string::npos) << "wanted '" << field << "' in: " << r.err;
  }
};

TEST_F(FamilyE2eTest, PathlinesOnSteadyDataEqualStreamlines) {
  const std::string seeds = WriteSeeds(Path("steady.csv"), "0.1,0.2,0.3\n-0.5,0.5,0\n0,-0.3,0.6\n");
  const json s = CliJson({"streamlines", "builtin/saddle", "--seeds", seeds, "--step", "0.05",
                          "--max-steps", "300", "--out", Path("stream.vtp")});
  const json p = CliJson({"pathlines", "builtin/saddle", "--seeds", seeds, "--step", "0.05",
                          "--max-steps", "300", "--out", Path("path.vtp")});
  ASSERT_FALSE(s.is_null());
  ASSERT_FALSE(p.is_null());
  EXPECT_EQ(p.at("curves"), s.at("curves"));
  EXPECT_EQ(p.at("points"), s.at("points"));
  EXPECT_EQ(p.at("terminations"), s.at("terminations"));
  const mesh::PolyData a = Read(Path("stream.vtp")), b = Read(Path("path.vtp"));
  ASSERT_EQ(a.NumPoints(), b.NumPoints());
  ASSERT_EQ(a.line_offsets, b.line_offsets);
  for (size_t i = 0; i < a.points.size(); ++i)
    ASSERT_LT((a.points[i] - b.points[i]).norm(), 1e-6f) << "vertex " << i;
  const mesh::DataArray* ta = a.FindPointArray("time");
  const mesh::DataArray* tb = b.FindPointArray("time");
  ASSERT_NE(ta, nullptr);
  ASSERT_NE(tb, nullptr);
  for (size_t i = 0; i < ta->values.size(); ++i)
    ASSERT_NEAR(ta->values[i], tb->values[i], 1e-5) << "vertex " << i;
}

TEST_F(FamilyE2eTest, PathlinesInTheDoubleGyreRunFromTheSeedTimeToTheEndOfData) {
  const std::string seeds = WriteSeeds(Path("gyre.csv"), "0.5,0.5,0.01\n1.5,0.3,0.01\n");
  const json j = CliJson({"pathlines", kGyre, "--seeds", seeds, "--seed-time", "4", "--step",
                          "0.02", "--max-steps", "100000", "--out", Path("gyre_paths.vtp")});
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j.at("curves").get<int>(), 2);
  EXPECT_EQ(j.at("terminations").value("end_of_data", 0), 2) << j.dump();
  const mesh::PolyData poly = Read(Path("gyre_paths.vtp"));
  const mesh::DataArray* time = poly.FindPointArray("time");
  ASSERT_NE(time, nullptr);
  ASSERT_EQ(poly.NumLines(), 2);
  for (int l = 0; l < 2; ++l) {
    const int64_t b = poly.line_offsets[size_t(l)], e = poly.line_offsets[size_t(l) + 1];
    ASSERT_GT(e - b, 2);
    const float t0 = time->values[size_t(poly.line_connectivity[size_t(b)])];
    const float t1 = time->values[size_t(poly.line_connectivity[size_t(e) - 1])];
    // Released at t = 4 and followed to the series' end (t = 10), in absolute or relative
    // time: either way the curve spans 6 time units.
    EXPECT_NEAR(t1 - t0, 6.0f, 1e-3f);
  }
}

TEST_F(FamilyE2eTest, TimeSurfacesCorrespondVertexForVertexAndStartOnThePatch) {
  const json j = CliJson({"time-surfaces", kGyre, "--origin", "0.2,0.2,0.01", "--edge-p",
                          "0.6,0,0", "--edge-q", "0,0.5,0", "--res-p", "7", "--res-q", "5",
                          "--seed-time", "0", "--output-times", "0:8:5", "--step", "0.02",
                          "--out", Path("ts.vtp")});
  ASSERT_FALSE(j.is_null());
  ASSERT_EQ(j.at("members").size(), 5u);
  const std::string pvd = Slurp(Path("ts.pvd"));
  std::vector<mesh::PolyData> members;
  for (int k = 0; k < 5; ++k) {
    const json& m = j.at("members")[size_t(k)];
    EXPECT_DOUBLE_EQ(m.at("time").get<double>(), 2.0 * k);
    EXPECT_EQ(m.at("points").get<int>(), 35);
    EXPECT_EQ(m.at("alive").get<int>() + m.at("ended").get<int>(), 35);
    const std::string file = "ts_" + std::to_string(k) + ".vtp";
    EXPECT_NE(pvd.find("file=\"" + file + "\""), std::string::npos) << pvd;
    members.push_back(Read(Path(file)));
    ASSERT_EQ(members.back().NumPoints(), 35);
    const mesh::DataArray* time = members.back().FindPointArray("time");
    ASSERT_NE(time, nullptr);
    EXPECT_FLOAT_EQ(time->values[0], float(2.0 * k));
  }
  // One-to-one correspondence: the seed parameters of vertex i agree in every member.
  for (const char* name : {"p", "q"}) {
    const mesh::DataArray* first = members[0].FindPointArray(name);
    ASSERT_NE(first, nullptr) << name;
    for (const mesh::PolyData& m : members) {
      ASSERT_NE(m.FindPointArray(name), nullptr) << name;
      EXPECT_EQ(m.FindPointArray(name)->values, first->values) << name;
    }
  }
  // The member at the seed time is the patch itself: vertex i + 7 j = origin + p edge_p + q edge_q.
  for (int jq = 0; jq < 5; ++jq)
    for (int ip = 0; ip < 7; ++ip) {
      const Eigen::Vector3f expected(0.2f + 0.6f * float(ip) / 6.0f,
                                     0.2f + 0.5f * float(jq) / 4.0f, 0.01f);
      EXPECT_LT((members[0].points[size_t(ip + 7 * jq)] - expected).norm(), 1e-5f);
    }
  // The flow moves the patch: later members differ from the first.
  EXPECT_GT((members[4].points[17] - members[0].points[17]).norm(), 1e-3f);
  EXPECT_GT(members[4].triangles.size(), 0u);
}

TEST_F(FamilyE2eTest, RefinedTimeSurfacesGainVerticesAndStillCorrespond) {
  const std::vector<std::string> args = {
      "time-surfaces", kGyre, "--origin", "0.2,0.2,0.01", "--edge-p", "0.6,0,0", "--edge-q",
      "0,0.5,0", "--res-p", "5", "--res-q", "4", "--output-times", "0,5,10", "--step", "0.02"};
  std::vector<std::string> coarse = args, fine = args;
  coarse.insert(coarse.end(), {"--out", Path("coarse")});
  fine.insert(fine.end(), {"--max-edge", "0.08", "--out", Path("fine")});
  const json c = CliJson(coarse), f = CliJson(fine);
  ASSERT_FALSE(c.is_null());
  ASSERT_FALSE(f.is_null());
  const int n = f.at("members")[0].at("points").get<int>();
  EXPECT_GT(n, c.at("members")[0].at("points").get<int>()) << "refinement inserted seeds";
  for (const json& m : f.at("members")) EXPECT_EQ(m.at("points").get<int>(), n);
  // Every member has the same seed parameters per vertex.
  const mesh::PolyData first = Read(Path("fine_0.vtp")), last = Read(Path("fine_2.vtp"));
  ASSERT_NE(first.FindPointArray("p"), nullptr);
  ASSERT_NE(last.FindPointArray("p"), nullptr);
  EXPECT_EQ(first.FindPointArray("p")->values, last.FindPointArray("p")->values);
  EXPECT_EQ(first.FindPointArray("q")->values, last.FindPointArray("q")->values);
  ExpectInvalid({"time-surfaces", kGyre, "--origin", "0.2,0.2,0.01", "--edge-p", "0.6,0,0",
                 "--edge-q", "0,0.5,0", "--output-times", "1", "--max-edge", "-1", "--out",
                 Path("x")},
                "max_edge_length");
}

TEST_F(FamilyE2eTest, TimelinesStartOnTheSeedLineAndCountEveryParticle) {
  const json j = CliJson({"timelines", kGyre, "--seed-line", "0.1,0.5,0.01:1.9,0.5,0.01",
                          "--seed-points", "50", "--seed-time", "1", "--output-times",
                          "1,3,6", "--step", "0.02", "--out", Path("tl")});
  ASSERT_FALSE(j.is_null());
  ASSERT_EQ(j.at("members").size(), 3u);
  for (const json& m : j.at("members"))
    EXPECT_EQ(m.at("alive").get<int>() + m.at("ended").get<int>(), 50) << m.dump();
  const mesh::PolyData first = Read(Path("tl_0.vtp"));
  ASSERT_EQ(first.NumPoints(), 50);
  ASSERT_NE(first.FindPointArray("q"), nullptr);
  ASSERT_NE(first.FindPointArray("time"), nullptr);
  for (const Eigen::Vector3f& p : first.points) EXPECT_NEAR(p.y(), 0.5f, 1e-6f);
  EXPECT_TRUE(fs::exists(Path("tl.pvd")));
}

TEST_F(FamilyE2eTest, StreaklinesHoldOneLinePerSeedAndEveryReleasedParticle) {
  const std::string seeds = WriteSeeds(Path("streak.csv"), "0.5,0.5,0.01\n1.2,0.4,0.01\n");
  const json j = CliJson({"streaklines", kGyre, "--seeds", seeds, "--release-times", "0:5:11",
                          "--output-times", "2,5", "--step", "0.02", "--out",
                          Path("sl.vtp")});
  ASSERT_FALSE(j.is_null());
  ASSERT_EQ(j.at("members").size(), 2u);
  // Releases every 0.5: 5 by t = 2, 11 by t = 5, from each of the 2 seeds.
  const int released[2] = {5, 11};
  for (int k = 0; k < 2; ++k) {
    const json& m = j.at("members")[size_t(k)];
    EXPECT_EQ(m.at("lines").get<int>(), 2);
    EXPECT_EQ(m.at("alive").get<int>() + m.at("ended").get<int>(), 2 * released[k]);
    const mesh::PolyData poly = Read(Path("sl_" + std::to_string(k) + ".vtp"));
    EXPECT_EQ(poly.NumPoints(), m.at("points").get<int>());
    EXPECT_NE(poly.FindPointArray("release_time"), nullptr);
    EXPECT_NE(poly.FindPointArray("time"), nullptr);
  }
}

TEST_F(FamilyE2eTest, StreakSurfaceGrowsARowPerRelease) {
  const json j = CliJson({"streak-surface", kGyre, "--seed-line", "0.4,0.3,0.01:0.4,0.7,0.01",
                          "--seed-points", "10", "--release-times", "0:4:9", "--output-times",
                          "0,2,4", "--step", "0.02", "--out", Path("ss")});
  ASSERT_FALSE(j.is_null());
  ASSERT_EQ(j.at("members").size(), 3u);
  // Rows released by t: 1, 5, 9; a strip of n rows of 10 samples has 2 * 9 * (n - 1) triangles
  // while every particle lives.
  const int rows[3] = {1, 5, 9};
  for (int k = 0; k < 3; ++k) {
    const json& m = j.at("members")[size_t(k)];
    EXPECT_EQ(m.at("points").get<int>(), 10 * rows[k]);
    if (m.at("ended").get<int>() == 0) {
      EXPECT_EQ(m.at("triangles").get<int>(), 18 * (rows[k] - 1));
    }
    const mesh::PolyData poly = Read(Path("ss_" + std::to_string(k) + ".vtp"));
    EXPECT_NE(poly.FindPointArray("q"), nullptr);
    EXPECT_NE(poly.FindPointArray("time"), nullptr);
  }
}

TEST_F(FamilyE2eTest, PathSurfaceHasParameterizationArrays) {
  const json j = CliJson({"path-surface", kGyre, "--seed-line", "0.3,0.2,0.01:0.3,0.8,0.01",
                          "--seed-points", "20", "--seed-time", "2", "--length", "3", "--front",
                          "time", "--step", "0.05", "--out", Path("psurf.vtp")});
  ASSERT_FALSE(j.is_null());
  EXPECT_GT(j.at("triangles").get<int>(), 0);
  EXPECT_EQ(j.at("seed_points_used").get<int>(), 20) << "an explicit --seed-points is kept";
  EXPECT_GE(j.at("angle_median_degrees").get<double>(), j.at("angle_p01_degrees").get<double>());
  const mesh::PolyData poly = Read(Path("psurf.vtp"));
  EXPECT_EQ(poly.NumPoints(), j.at("vertices").get<int>());
  const mesh::DataArray* q = poly.FindPointArray("q");
  const mesh::DataArray* time = poly.FindPointArray("time");
  ASSERT_NE(q, nullptr);
  ASSERT_NE(time, nullptr);
  const auto [tmin, tmax] = std::minmax_element(time->values.begin(), time->values.end());
  // Absolute time from the release at t = 2 for 3 time units.
  EXPECT_NEAR(*tmin, 2.0f, 1e-4f);
  EXPECT_NEAR(*tmax, 5.0f, 1e-3f);
}

TEST_F(FamilyE2eTest, SessionKeepsEveryMemberAsAnObject) {
  const json session = CliJson({"session-create"});
  ASSERT_FALSE(session.is_null());
  const std::string name = session.at("name").get<std::string>();
  const json j = CliJson({"timelines", kGyre, "--seed-line", "0.1,0.5,0.01:1.9,0.5,0.01",
                          "--output-times", "0:4:3", "--session", name});
  ASSERT_FALSE(j.is_null());
  std::set<std::string> objects;
  for (const json& m : j.at("members")) {
    EXPECT_EQ(m.at("bytes").get<int>(), 0) << "with --session alone nothing is sent";
    objects.insert(m.at("object").get<std::string>());
  }
  EXPECT_EQ(objects.size(), 3u);
  for (const std::string& o : objects) EXPECT_EQ(o.rfind(name + "/objects/", 0), 0u) << o;
}

TEST_F(FamilyE2eTest, BadInputIsRefusedNamingTheField) {
  const std::string seeds = WriteSeeds(Path("bad.csv"), "0.5,0.5,0.01\n");
  const std::string line = "0.1,0.5,0.01:1.9,0.5,0.01";
  ExpectInvalid({"timelines", kGyre, "--seed-line", line, "--output-times", "3,2", "--out",
                 Path("x")},
                "output_times must increase");
  ExpectInvalid({"timelines", kGyre, "--seed-line", line, "--output-times", "1,20", "--out",
                 Path("x")},
                "output_times[1] = 20 is outside the dataset's time range [0, 10]");
  ExpectInvalid({"timelines", kGyre, "--seed-line", line, "--seed-time", "11",
                 "--output-times", "1", "--out", Path("x")},
                "seed_time");
  ExpectInvalid({"timelines", kGyre, "--seed-line", line, "--seed-time", "5",
                 "--output-times", "1,6", "--out", Path("x")},
                "output_times[0]");
  ExpectInvalid({"timelines", kGyre, "--seed-line", "1,1,0:1,1,0", "--output-times", "1",
                 "--out", Path("x")},
                "seed_start and seed_end");
  ExpectInvalid({"timelines", kGyre, "--seed-line", line, "--seed-points", "1",
                 "--output-times", "1", "--out", Path("x")},
                "seed_points");
  ExpectInvalid({"streaklines", kGyre, "--seeds", seeds, "--release-times", "0:5:20000",
                 "--output-times", "5", "--out", Path("x")},
                "release_times.count must be <= 10000");
  ExpectInvalid({"streaklines", kGyre, "--seeds", seeds, "--release-times", "2,3",
                 "--output-times", "1", "--out", Path("x")},
                "output_times[0]");
  ExpectInvalid({"time-surfaces", kGyre, "--origin", "0.2,0.2,0.01", "--edge-p", "0.6,0,0",
                 "--edge-q", "0,0.5,0", "--res-p", "1", "--output-times", "1", "--out",
                 Path("x")},
                "res_p");
  ExpectInvalid({"time-surfaces", kGyre, "--origin", "0.2,0.2,0.01", "--edge-p", "0.6,0,0",
                 "--edge-q", "1.2,0,0", "--output-times", "1", "--out", Path("x")},
                "seeding patch");
  ExpectInvalid({"pathlines", kGyre, "--seeds", seeds, "--step", "-1", "--out", Path("x")},
                "params.step");
  ExpectInvalid({"path-surface", kGyre, "--seed-line", line, "--length", "0", "--out",
                 Path("x")},
                "length");
  // A missing dataset is NOT_FOUND (exit code 3), not a crash.
  const CommandResult r = Cli({"timelines", "builtin/nope", "--seed-line", line,
                               "--output-times", "1", "--out", Path("x")});
  EXPECT_EQ(r.exit_code, 3) << r.err;
}

}  // namespace
}  // namespace clearflow::testing
