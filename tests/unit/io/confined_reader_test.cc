// The readers under a confined FileScope (the server's data root): every file a dataset names
// (a .pvd's steps, a detached NRRD's data file) must resolve inside the root, else
// InvalidArgument naming the file and field; messages name files relative to the root and
// never carry its absolute path. The same files read fine unconfined, so the refusals come
// from the confinement and not from bad data.
#include <gtest/gtest.h>

#include <filesystem>

#include "absl/strings/str_replace.h"
#include "common/io/dataset_reader.h"
#include "common/io/file_scope.h"
#include "common/io/nrrd_reader.h"
#include "common/io/pvd_reader.h"
#include "tests/unit/io/io_test_util.h"

namespace clearflow::io {
namespace {

namespace fs = std::filesystem;
using testing::FixturePath;
using testing::ReadAll;
using testing::ScratchDir;

std::string Pvd(const std::string& file) {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n"
         "<DataSet timestep=\"0\" part=\"0\" file=\"" +
         file + "\"/>\n</Collection>\n</VTKFile>\n";
}

// The header of the ids_detached fixture with another "data file:".
std::string Nhdr(const std::string& data_file) {
  return absl::StrReplaceAll(ReadAll(FixturePath("ids_detached.nhdr")),
                             {{"data file: ids_detached.raw", "data file: " + data_file}});
}

// scratch/root (the data root) with a valid step and NRRD data inside, scratch/outside with a
// valid step and NRRD data an attacker would like served.
class ConfinedReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = fs::canonical(fs::path(dir_.File("")));
    root_ = scratch_ / "root";
    fs::create_directories(root_ / "evil");
    fs::create_directories(root_ / "good" / "data");
    fs::create_directories(scratch_ / "outside");
    const std::string vti = ReadAll(FixturePath("image_ascii.vti"));
    const std::string raw = ReadAll(FixturePath("ids_detached.raw"));
    dir_.Write("outside/secret.vti", vti);
    dir_.Write("outside/secret.raw", raw);
    dir_.Write("root/good/step.vti", vti);
    dir_.Write("root/good/data/ids.raw", raw);
    fs::create_symlink("../../outside/secret.vti", root_ / "evil" / "link.vti");
    fs::create_symlink("../../outside/secret.raw", root_ / "evil" / "link.raw");
    absl::StatusOr<FileScope> scope = FileScope::InsideRoot(root_);
    ASSERT_TRUE(scope.ok()) << scope.status();
    scope_ = *scope;
  }
  std::string Write(const std::string& rel, const std::string& bytes) const {
    return dir_.Write("root/" + rel, bytes);
  }
  // Refused under the root with InvalidArgument naming `name` (relative) and `field`, without
  // the scratch folder's absolute path; fine unconfined.
  template <typename Read>
  void ExpectConfinedRefusal(Read read, const std::string& path, const std::string& name,
                             const std::string& field) const {
    SCOPED_TRACE(name);
    const auto confined = read(path, scope_);
    ASSERT_FALSE(confined.ok());
    EXPECT_EQ(confined.status().code(), absl::StatusCode::kInvalidArgument) << confined.status();
    const absl::string_view msg = confined.status().message();
    EXPECT_EQ(msg.rfind(name + ": byte ", 0), 0u) << msg;
    EXPECT_NE(msg.find(field), absl::string_view::npos) << msg;
    EXPECT_NE(msg.find("outside the data root"), absl::string_view::npos) << msg;
    EXPECT_EQ(msg.find(scratch_.string()), absl::string_view::npos) << msg;
    const auto anywhere = read(path, FileScope());
    EXPECT_TRUE(anywhere.ok()) << anywhere.status();
  }

  ScratchDir dir_{"confined"};
  fs::path scratch_, root_;
  FileScope scope_;
};

auto kReadPvd = [](const std::string& p, const FileScope& s) { return ReadPvd(p, s); };
auto kOpen = [](const std::string& p, const FileScope& s) {
  OpenDatasetOptions o;
  o.scope = s;
  return OpenDataset(p, o);
};
auto kReadSnapshot = [](const std::string& p, const FileScope& s) { return ReadSnapshot(p, s); };

TEST_F(ConfinedReaderTest, PvdStepsOutsideTheRootAreRefused) {
  const std::string rel = Write("evil/rel.pvd", Pvd("../../outside/secret.vti"));
  const std::string abs = Write("evil/abs.pvd", Pvd((scratch_ / "outside/secret.vti").string()));
  const std::string link = Write("evil/link.pvd", Pvd("link.vti"));
  ExpectConfinedRefusal(kReadPvd, rel, "evil/rel.pvd", "file=\"../../outside/secret.vti\"");
  ExpectConfinedRefusal(kReadPvd, abs, "evil/abs.pvd", "<DataSet> file=");
  ExpectConfinedRefusal(kReadPvd, link, "evil/link.pvd", "file=\"link.vti\"");
  // OpenDataset (what the server calls) refuses them the same way.
  ExpectConfinedRefusal(kOpen, rel, "evil/rel.pvd", "file=\"../../outside/secret.vti\"");
  ExpectConfinedRefusal(kOpen, abs, "evil/abs.pvd", "<DataSet> file=");
}

TEST_F(ConfinedReaderTest, PvdStepsInsideTheRootLoad) {
  const std::string pvd = Write("evil/ok.pvd", Pvd("../good/step.vti"));
  absl::StatusOr<std::vector<PvdEntry>> e = ReadPvd(pvd, scope_);
  ASSERT_TRUE(e.ok()) << e.status();
  ASSERT_EQ(e->size(), 1u);
  EXPECT_EQ(e->front().path, (root_ / "good" / "step.vti").string());
  OpenDatasetOptions o;
  o.scope = scope_;
  absl::StatusOr<std::shared_ptr<field::TimeSeries>> ts = OpenDataset(pvd, o);
  ASSERT_TRUE(ts.ok()) << ts.status();
  auto step = (*ts)->Load(0);
  ASSERT_TRUE(step.ok()) << step.status();
  EXPECT_NE((*step)->FindArray("velocity"), nullptr);
}

TEST_F(ConfinedReaderTest, DetachedNrrdDataOutsideTheRootIsRefused) {
  const std::string rel = Write("evil/rel.nhdr", Nhdr("../../outside/secret.raw"));
  const std::string abs = Write("evil/abs.nhdr", Nhdr((scratch_ / "outside/secret.raw").string()));
  const std::string link = Write("evil/link.nhdr", Nhdr("link.raw"));
  auto read_nrrd = [](const std::string& p, const FileScope& s) { return ReadNrrd(p, s); };
  ExpectConfinedRefusal(read_nrrd, rel, "evil/rel.nhdr", "data file \"../../outside/secret.raw\"");
  ExpectConfinedRefusal(read_nrrd, abs, "evil/abs.nhdr", "data file \"");
  ExpectConfinedRefusal(read_nrrd, link, "evil/link.nhdr", "data file \"link.raw\"");
  ExpectConfinedRefusal(kReadSnapshot, rel, "evil/rel.nhdr", "data file");
  ExpectConfinedRefusal(kOpen, abs, "evil/abs.nhdr", "data file");
}

TEST_F(ConfinedReaderTest, DetachedNrrdDataInsideTheRootLoads) {
  const std::string hdr = Write("good/ids.nhdr", Nhdr("data/ids.raw"));
  absl::StatusOr<field::Snapshot> s = ReadNrrd(hdr, scope_);
  ASSERT_TRUE(s.ok()) << s.status();
  ASSERT_EQ(s->arrays.size(), 1u);
  EXPECT_EQ(s->arrays[0].values[size_t(s->grid.Index(4, 3, 2))], float(-(4 + 30 + 200)));
  // A missing data file inside is NotFound, named relative to the root.
  const std::string missing = Write("good/missing.nhdr", Nhdr("data/none.raw"));
  absl::StatusOr<field::Snapshot> m = ReadNrrd(missing, scope_);
  EXPECT_EQ(m.status().code(), absl::StatusCode::kNotFound) << m.status();
  EXPECT_EQ(m.status().message().rfind("good/missing.nhdr: byte ", 0), 0u) << m.status();
  EXPECT_EQ(m.status().message().find(scratch_.string()), absl::string_view::npos);
}

TEST_F(ConfinedReaderTest, TopLevelFilesOutsideTheRootAreRefused) {
  // The registry resolves dataset names itself; the readers check again.
  for (const fs::path& p : {scratch_ / "outside" / "secret.vti", root_ / "evil" / "link.vti"}) {
    absl::StatusOr<field::Snapshot> s = ReadSnapshot(p.string(), scope_);
    EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument) << p << s.status();
  }
}

TEST_F(ConfinedReaderTest, ParseErrorsNameTheFileRelativeToTheRoot) {
  // Dimensions whose product overflows: an error at a byte offset of the header.
  const std::string huge = Write(
      "good/huge_dims.vtk",
      "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET STRUCTURED_POINTS\n"
      "DIMENSIONS 1000000 1000000 1000000\nORIGIN 0 0 0\nSPACING 1 1 1\n"
      "POINT_DATA 1000000000000000000\nSCALARS s float 1\nLOOKUP_TABLE default\nabc");
  const std::string broken_step = Write("good/broken.pvd", Pvd("huge_dims.vtk"));
  for (const std::string& path : {huge, broken_step}) {
    OpenDatasetOptions o;
    o.scope = scope_;
    absl::StatusOr<std::shared_ptr<field::TimeSeries>> ts = OpenDataset(path, o);
    ASSERT_FALSE(ts.ok()) << path;
    const absl::string_view msg = ts.status().message();
    EXPECT_NE(msg.find("good/huge_dims.vtk: byte "), absl::string_view::npos) << msg;
    EXPECT_EQ(msg.find(scratch_.string()), absl::string_view::npos) << msg;
    // Unconfined (tools), the message names the path as given.
    absl::StatusOr<std::shared_ptr<field::TimeSeries>> tool = OpenDataset(path, 1 << 20);
    EXPECT_NE(tool.status().message().find(huge + ": byte "), absl::string_view::npos)
        << tool.status();
  }
}

}  // namespace
}  // namespace clearflow::io
