// End to end: streamlines, stream surfaces and field export through the real server and CLI;
// the files the CLI writes are read back with our own VTK XML readers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "common/io/vti_reader.h"
#include "common/io/vtp_reader.h"
#include "tests/e2e/cli_suite.h"

namespace clearflow::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using IntegralE2eTest = CliSuite;

TEST_F(IntegralE2eTest, StreamlinesWriteOnePolylinePerSeedInSeedOrder) {
  // Seeds inside the saddle field's [-1, 1]^3, plus one outside the domain.
  {
    std::ofstream seeds(Path("seeds.csv"));
    seeds << "x,y,z\n0.1,0.2,0.3\n-0.5,0.5,0.0\n5,5,5\n0.0,-0.3,0.6\n";
  }
  const CommandResult r = Cli({"--json", "streamlines", "builtin/saddle", "--seeds",
                               Path("seeds.csv"), "--integrator", "rk4", "--step", "0.05",
                               "--max-steps", "2000", "--out", Path("lines.vtp")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary.at("curves").get<int>(), 4);
  auto poly = io::ReadVtp(Path("lines.vtp"));
  ASSERT_TRUE(poly.ok()) << poly.status();
  ASSERT_EQ(poly->NumLines(), 4);
  EXPECT_EQ(summary.at("points").get<int64_t>(), poly->NumPoints());
  const mesh::DataArray* time = poly->FindPointArray("time");
  ASSERT_NE(time, nullptr);
  // Each polyline starts at its seed, at time 0; the outside seed gives an empty line.
  const double expected_first[4][3] = {{0.1, 0.2, 0.3}, {-0.5, 0.5, 0.0}, {5, 5, 5}, {0, -0.3, 0.6}};
  for (int l = 0; l < 4; ++l) {
    const int64_t begin = poly->line_offsets[size_t(l)], end = poly->line_offsets[size_t(l) + 1];
    if (l == 2) {
      EXPECT_EQ(end - begin, 0) << "seed outside the domain";
      continue;
    }
    ASSERT_GT(end - begin, 1);
    const int64_t first = poly->line_connectivity[size_t(begin)];
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(poly->points[size_t(first)][a], expected_first[l][a], 1e-6);
    EXPECT_EQ(time->values[size_t(first)], 0.0f);
    EXPECT_GT(time->values[size_t(poly->line_connectivity[size_t(end) - 1])], 0.0f);
  }
  EXPECT_EQ(summary.at("terminations").at("out_of_domain").get<int>(), 4);
}

TEST_F(IntegralE2eTest, BadStreamlineArgumentsNameTheField) {
  {
    std::ofstream seeds(Path("one.csv"));
    seeds << "0,0,0\n";
  }
  CommandResult r = Cli({"streamlines", "builtin/saddle", "--seeds", Path("one.csv"), "--step",
                         "-1", "--out", Path("x.vtp")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("params.step_size"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\n  params.step_size: must be finite and > 0"), std::string::npos)
      << "plain errors list the field violations: " << r.err;
  EXPECT_EQ(CliErrorField({"streamlines", "builtin/saddle", "--seeds", Path("one.csv"), "--step",
                           "-1", "--out", Path("x.vtp")}),
            "params.step_size");
  EXPECT_EQ(CliErrorField({"streamlines", "builtin/saddle", "--seeds", Path("one.csv"),
                           "--max-steps", "2000000000", "--out", Path("x.vtp")}),
            "params.max_steps");
  EXPECT_EQ(CliErrorField({"stream-surface", "builtin/saddle", "--seed-line", "0,0,0:1,0,0",
                           "--length", "-2", "--out", Path("x.vtp")}),
            "arc_length");
  EXPECT_EQ(
      CliErrorField({"stream-surface", "builtin/saddle", "--seed-line", "0,0,0:1,0,0", "--length",
                     "2", "--front", "time", "--direction", "both", "--out", Path("x.vtp")}),
      "params.direction");
  r = Cli({"streamlines", "builtin/saddle", "--seeds", Path("one.csv"), "--attribute", "bogus",
           "--out", Path("x.vtp")});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("attributes[0]"), std::string::npos) << r.err;
}

TEST_F(IntegralE2eTest, StreamSurfaceCarriesParameterization) {
  // Time fronts: every front is a time line, so the last one sits at time = length.
  const CommandResult r =
      Cli({"--json", "stream-surface", "builtin/saddle", "--seed-line", "-0.5,0.1,0:0.5,0.1,0",
           "--length", "1.0", "--front", "time", "--out", Path("surface.vtp")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto poly = io::ReadVtp(Path("surface.vtp"));
  ASSERT_TRUE(poly.ok()) << poly.status();
  EXPECT_GT(poly->triangles.size(), 10u);
  const mesh::DataArray* q = poly->FindPointArray("q");
  const mesh::DataArray* time = poly->FindPointArray("time");
  ASSERT_NE(q, nullptr);
  ASSERT_NE(time, nullptr);
  float qmin = 1, qmax = 0, tmax = 0;
  for (float v : q->values) qmin = std::min(qmin, v), qmax = std::max(qmax, v);
  for (float v : time->values) tmax = std::max(tmax, v);
  EXPECT_FLOAT_EQ(qmin, 0.0f);
  EXPECT_FLOAT_EQ(qmax, 1.0f);
  EXPECT_GT(tmax, 0.0f);
  EXPECT_LE(tmax, 1.0f + 1e-5f);
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("triangles").get<size_t>(), poly->triangles.size());
  // Triangle quality: the smallest angle's minimum <= 1st percentile <= median.
  EXPECT_GT(j.at("min_angle_degrees").get<double>(), 0.0);
  EXPECT_GE(j.at("angle_p01_degrees").get<double>(), j.at("min_angle_degrees").get<double>());
  EXPECT_GE(j.at("angle_median_degrees").get<double>(), j.at("angle_p01_degrees").get<double>());
  // The default seed count follows the front spacing: 0.05 x the median speed on the line.
  EXPECT_GE(j.at("seed_points_used").get<int>(), 2);

  // Default (equal arc length) fronts carry the same arrays.
  const CommandResult arc =
      Cli({"--json", "stream-surface", "builtin/saddle", "--seed-line", "-0.5,0.1,0:0.5,0.1,0",
           "--length", "1.0", "--out", Path("surface_arc.vtp")});
  ASSERT_EQ(arc.exit_code, 0) << arc.err;
  // No --seed-points: the 1.0-long line gets the fronts' 0.05 spacing, 1.0 / 0.05 + 1 = 21.
  EXPECT_EQ(json::parse(arc.out).at("seed_points_used").get<int>(), 21);
  auto arc_poly = io::ReadVtp(Path("surface_arc.vtp"));
  ASSERT_TRUE(arc_poly.ok()) << arc_poly.status();
  EXPECT_NE(arc_poly->FindPointArray("q"), nullptr);
  EXPECT_NE(arc_poly->FindPointArray("time"), nullptr);
  EXPECT_GT(arc_poly->triangles.size(), 10u);
}

TEST_F(IntegralE2eTest, ExportFieldWritesVtiWithDerivedArrays) {
  const CommandResult r = Cli({"--json", "export-field", "builtin/saddle", "--attribute", "q",
                               "--attribute", "vorticity", "--out", Path("saddle.vti")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto snapshot = io::ReadVti(Path("saddle.vti"));
  ASSERT_TRUE(snapshot.ok()) << snapshot.status();
  ASSERT_NE(snapshot->FindArray("velocity"), nullptr);
  const field::PointArray* q = snapshot->FindArray("q");
  ASSERT_NE(q, nullptr);
  ASSERT_NE(snapshot->FindArray("vorticity"), nullptr);
  EXPECT_EQ(snapshot->FindArray("vorticity")->kind, field::ArrayKind::kVector);
  // A linear field has one gradient everywhere, so Q is uniform.
  for (float v : q->values) EXPECT_NEAR(v, q->values[0], 1e-4);
}

}  // namespace
}  // namespace clearflow::testing
