// End to end over a hostile data root (issue 12, section 5): the real server and CLI. Datasets
// whose files name paths outside the root (pvd steps, detached NRRD data, a symlink) are
// refused with INVALID_ARGUMENT by describe and stats, and no message a client gets carries
// the server's absolute paths; a field with NaN velocities loads, describe counts the points,
// stats skip them and streamlines stop there with invalid_region.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "common/io/vti_writer.h"
#include "common/io/vtp_reader.h"
#include "tests/e2e/server_process.h"

namespace clearflow::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The NaN field: 11 x 3 x 3 points, spacing 1, velocity (1, 0, 0); NaN at every point with
// i >= kBlankFrom (the blanked region a solver writes), so 4 x 9 = 36 NaN points.
constexpr int kNx = 11, kBlankFrom = 7;
constexpr int64_t kPoints = kNx * 3 * 3, kBlanked = (kNx - kBlankFrom) * 9;

void WriteFile(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
}

std::string SmallVtk() {
  std::string out =
      "# vtk DataFile Version 3.0\nsecret\nASCII\nDATASET STRUCTURED_POINTS\n"
      "DIMENSIONS 2 2 2\nORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 8\nVECTORS velocity float\n";
  for (int p = 0; p < 8; ++p) out += "1 2 3\n";
  return out;
}

std::string Pvd(const std::string& file) {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n"
         "<DataSet timestep=\"0\" part=\"0\" file=\"" +
         file + "\"/>\n</Collection>\n</VTKFile>\n";
}

std::string Nhdr(const std::string& data_file) {
  return "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n"
         "data file: " +
         data_file + "\n";
}

class DataRootE2eTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = fs::temp_directory_path() / ("clearflow-e2e-data-root-" + std::to_string(getpid()));
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
    scratch_ = fs::canonical(scratch_);
    const fs::path root = scratch_ / "root", outside = scratch_ / "outside";
    WriteFile(outside / "secret.vtk", SmallVtk());
    WriteFile(outside / "secret.raw", std::string(32, '\x3f'));
    WriteFile(root / "evil" / "rel.pvd", Pvd("../../outside/secret.vtk"));
    WriteFile(root / "evil" / "abs.pvd", Pvd((outside / "secret.vtk").string()));
    WriteFile(root / "evil" / "abs.nhdr", Nhdr((outside / "secret.raw").string()));
    WriteFile(root / "evil" / "rel.nhdr", Nhdr("../../outside/secret.raw"));
    fs::create_symlink("../outside/secret.vtk", root / "escape.vtk");
    WriteFile(root / "bad" / "huge_dims.vtk",
              "# vtk DataFile Version 3.0\nbad\nBINARY\nDATASET STRUCTURED_POINTS\n"
              "DIMENSIONS 1000000 1000000 1000000\nORIGIN 0 0 0\nSPACING 1 1 1\n"
              "POINT_DATA 1000000000000000000\nSCALARS s float 1\nLOOKUP_TABLE default\nabc");
    field::Snapshot nan;
    nan.grid = field::UniformGrid::Make(math::Index3(kNx, 3, 3), math::Vec3::Zero(),
                                        math::Vec3::Ones());
    field::PointArray u{"velocity", field::ArrayKind::kVector, {}};
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < kNx; ++i) {
          const float x = i >= kBlankFrom ? std::numeric_limits<float>::quiet_NaN() : 1.0f;
          u.values.insert(u.values.end(), {x, i >= kBlankFrom ? x : 0.0f, 0.0f});
        }
    nan.arrays.push_back(std::move(u));
    fs::create_directories(root / "nan");
    ASSERT_TRUE(io::WriteVti(nan, (root / "nan" / "blanked.vti").string()).ok());
    server_ = new ServerProcess({"--data-root", root.string()});
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
    fs::remove_all(scratch_);
  }
  void SetUp() override { ASSERT_TRUE(server_ && server_->ok()) << server_->error(); }

  static CommandResult Cli(std::vector<std::string> args) {
    args.insert(args.begin(), {BinaryPath("clearflow"), "--server", server_->address()});
    return RunCommand(args);
  }
  static json CliJson(std::vector<std::string> args) {
    args.insert(args.begin(), "--json");
    const CommandResult r = Cli(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json();
  }
  // The failure a client sees carries none of the server's folders.
  static void ExpectNoServerPath(const CommandResult& r) {
    EXPECT_EQ(r.err.find(scratch_.string()), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find(scratch_.string()), std::string::npos) << r.out;
  }

  static inline ServerProcess* server_ = nullptr;
  static inline fs::path scratch_;
};

TEST_F(DataRootE2eTest, DatasetsNamingFilesOutsideTheRootAreInvalidArgument) {
  for (const std::string name :
       {"evil/rel.pvd", "evil/abs.pvd", "evil/abs.nhdr", "evil/rel.nhdr", "escape.vtk"}) {
    for (const std::vector<std::string>& verb :
         {std::vector<std::string>{"describe", name},
          std::vector<std::string>{"stats", name, "--attribute", "velocity_magnitude"}}) {
      SCOPED_TRACE(verb[0] + " " + name);
      const CommandResult r = Cli(verb);
      EXPECT_NE(r.exit_code, 0);
      EXPECT_NE(r.err.find("INVALID_ARGUMENT"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("outside the data root"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
      ExpectNoServerPath(r);
    }
  }
  // The server keeps serving.
  EXPECT_EQ(CliJson({"describe", "nan/blanked.vti"}).at("num_points").get<int64_t>(), kPoints);
}

TEST_F(DataRootE2eTest, ParseErrorsNameTheDatasetAndByteNotTheServersPath) {
  const CommandResult r = Cli({"describe", "bad/huge_dims.vtk"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("bad/huge_dims.vtk: byte "), std::string::npos) << r.err;
  ExpectNoServerPath(r);
}

TEST_F(DataRootE2eTest, TheListingLeavesOutTheEscapingSymlink) {
  std::set<std::string> names;
  for (const json& d : CliJson({"datasets"})) names.insert(d.at("name").get<std::string>());
  EXPECT_TRUE(names.count("nan/blanked.vti"));
  EXPECT_TRUE(names.count("evil/rel.pvd"));
  EXPECT_FALSE(names.count("escape.vtk"));
}

TEST_F(DataRootE2eTest, NaNVelocityPointsAreInvalidCountedAndSkipped) {
  const json d = CliJson({"describe", "nan/blanked.vti"});
  EXPECT_EQ(d.at("num_points").get<int64_t>(), kPoints);
  EXPECT_EQ(d.at("nonfinite_points").get<int64_t>(), kBlanked);
  EXPECT_EQ(d.at("valid_points").get<int64_t>(), kPoints - kBlanked);
  // The text form says it too.
  const CommandResult text = Cli({"describe", "nan/blanked.vti"});
  EXPECT_NE(text.out.find("36 points hold NaN/Inf"), std::string::npos) << text.out;

  // |u| = 1 at every valid point: a counted blanked point (read as 0) would pull min to 0.
  const json s = CliJson({"stats", "nan/blanked.vti", "--attribute", "velocity_magnitude"});
  EXPECT_EQ(s.at("count").get<int64_t>(), kPoints - kBlanked);
  EXPECT_DOUBLE_EQ(s.at("min").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s.at("max").get<double>(), 1.0);

  // Streamlines along +x stop in the last cell before the blanked region, with invalid_region.
  const fs::path seeds = scratch_ / "seeds.csv", lines = scratch_ / "lines.vtp";
  WriteFile(seeds, "x,y,z\n1,1,1\n2.5,0.5,1.5\n");
  const CommandResult r =
      Cli({"--json", "streamlines", "nan/blanked.vti", "--seeds", seeds.string(), "--step",
           "0.05", "--max-steps", "1000", "--out", lines.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out).at("terminations").at("invalid_region").get<int>(), 2) << r.out;
  auto poly = io::ReadVtp(lines.string());
  ASSERT_TRUE(poly.ok()) << poly.status();
  ASSERT_EQ(poly->NumLines(), 2);
  for (int l = 0; l < 2; ++l) {
    const int64_t last = poly->line_connectivity[size_t(poly->line_offsets[size_t(l) + 1]) - 1];
    const double x = poly->points[size_t(last)][0];
    EXPECT_GT(x, kBlankFrom - 1 - 0.1) << l;  // reached the cell next to the NaN points
    EXPECT_LE(x, kBlankFrom - 1 + 1e-9) << l;    // and never entered a cell touching them
  }
}

}  // namespace
}  // namespace clearflow::testing
