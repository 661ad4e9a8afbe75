// DatasetRegistry over a hostile data root: datasets whose files name paths outside the root
// are refused by Open (InvalidArgument), the listing leaves out symlinks leading out, errors
// name files relative to the root, and NaN velocities load as invalid points.
#include <gtest/gtest.h>

#include <algorithm>

#include "server/dataset/dataset_registry.h"
#include "tests/server/scratch_root.h"

namespace clearflow::server {
namespace {

namespace fs = std::filesystem;
using testing::ScratchRoot;
using testing::SmallVtk;

std::string Pvd(const std::string& file) {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n"
         "<DataSet timestep=\"0\" part=\"0\" file=\"" +
         file + "\"/>\n</Collection>\n</VTKFile>\n";
}

class DataRootRegistryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_.Write("outside/secret.vtk", SmallVtk());
    scratch_.Write("outside/secret.raw", std::string(64, '\x7f'));
    scratch_.Write("root/ok/flow.vtk", SmallVtk());
    scratch_.Write("root/ok/series.pvd", Pvd("flow.vtk"));
    scratch_.Write("root/evil/rel.pvd", Pvd("../../outside/secret.vtk"));
    scratch_.Write("root/evil/abs.pvd", Pvd((scratch_.scratch() / "outside/secret.vtk").string()));
    scratch_.Write("root/evil/any.nhdr",
                   "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nendian: little\n"
                   "encoding: raw\ndata file: " +
                       (scratch_.scratch() / "outside/secret.raw").string() + "\n");
    scratch_.Write("root/nan/flow.vtk", SmallVtk(5));
    fs::create_symlink("../outside/secret.vtk", scratch_.root() / "escape.vtk");
    fs::create_symlink("../outside/none.vtk", scratch_.root() / "dangling.vtk");
    DatasetRegistry::Options options;
    options.data_root = scratch_.root();
    registry_ = std::make_unique<DatasetRegistry>(options);
  }
  ScratchRoot scratch_;
  std::unique_ptr<DatasetRegistry> registry_;
};

TEST_F(DataRootRegistryTest, DatasetsNamingFilesOutsideTheRootAreRefused) {
  for (const std::string name : {"evil/rel.pvd", "evil/abs.pvd", "evil/any.nhdr", "escape.vtk"}) {
    SCOPED_TRACE(name);
    auto series = registry_->Open(name);
    ASSERT_FALSE(series.ok());
    EXPECT_EQ(series.status().code(), absl::StatusCode::kInvalidArgument) << series.status();
    const absl::string_view msg = series.status().message();
    EXPECT_NE(msg.find("outside the data root"), absl::string_view::npos) << msg;
    EXPECT_EQ(msg.find(scratch_.root().string()), absl::string_view::npos) << msg;
    EXPECT_EQ(registry_->Derived(name, 0).status().code(), absl::StatusCode::kInvalidArgument);
  }
  auto ok = registry_->Open("ok/series.pvd");
  ASSERT_TRUE(ok.ok()) << ok.status();
  EXPECT_EQ((*ok)->NumSteps(), 1u);
}

TEST_F(DataRootRegistryTest, TheListingLeavesOutSymlinksLeadingOut) {
  std::vector<std::string> names;
  for (const DatasetEntry& e : registry_->List()) names.push_back(e.name);
  auto listed = [&](const std::string& n) {
    return std::find(names.begin(), names.end(), n) != names.end();
  };
  EXPECT_TRUE(listed("ok/series.pvd"));
  EXPECT_FALSE(listed("ok/flow.vtk")) << "a step of ok/series.pvd";
  EXPECT_TRUE(listed("nan/flow.vtk"));
  EXPECT_FALSE(listed("escape.vtk"));
  EXPECT_FALSE(listed("dangling.vtk"));
  // A dangling symlink does not end the walk early: files after it are still listed.
  EXPECT_TRUE(listed("evil/rel.pvd"));
}

TEST_F(DataRootRegistryTest, ParseErrorsNameTheDatasetNotTheServersPath) {
  scratch_.Write("root/bad/huge_dims.vtk",
                 "# vtk DataFile Version 3.0\nbad\nBINARY\nDATASET STRUCTURED_POINTS\n"
                 "DIMENSIONS 1000000 1000000 1000000\nORIGIN 0 0 0\nSPACING 1 1 1\n"
                 "POINT_DATA 1000000000000000000\nSCALARS s float 1\nLOOKUP_TABLE default\nabc");
  auto series = registry_->Open("bad/huge_dims.vtk");
  ASSERT_FALSE(series.ok());
  const absl::string_view msg = series.status().message();
  EXPECT_EQ(msg.rfind("bad/huge_dims.vtk: byte ", 0), 0u) << msg;
  EXPECT_EQ(msg.find(scratch_.scratch().string()), absl::string_view::npos) << msg;
}

TEST_F(DataRootRegistryTest, NaNVelocityLoadsAsInvalidPoints) {
  auto fields = registry_->Derived("nan/flow.vtk", 0);
  ASSERT_TRUE(fields.ok()) << fields.status();
  const field::Snapshot& s = *(*fields)->snapshot();
  EXPECT_EQ(s.nonfinite_points, 1);
  for (int64_t p = 0; p < 8; ++p) EXPECT_EQ(s.IsValid(p), p != 5) << p;
}

}  // namespace
}  // namespace clearflow::server
