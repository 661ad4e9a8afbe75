// ResolveDataRootName: names escaping the data root by "..", absolute paths or symlinks
// (to a file or a folder outside) are refused with InvalidArgument; symlinks that stay inside,
// nested names and builtin names work; messages never carry the root's absolute path.
#include "server/dataset/dataset_name.h"

#include <gtest/gtest.h>

#include "tests/server/scratch_root.h"

namespace clearflow::server {
namespace {

namespace fs = std::filesystem;
using testing::ScratchRoot;
using testing::SmallVtk;

class DatasetNameTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_.Write("root/box/box.vtk", SmallVtk());
    scratch_.Write("outside/secret.vtk", SmallVtk());
    fs::create_symlink("../outside/secret.vtk", scratch_.root() / "escape.vtk");
    fs::create_directory_symlink("../outside", scratch_.root() / "escape_dir");
    fs::create_symlink("box/box.vtk", scratch_.root() / "alias.vtk");
  }
  absl::StatusCode Code(const std::string& name) const {
    return ResolveDataRootName(scratch_.root(), name).status().code();
  }
  ScratchRoot scratch_;
};

TEST_F(DatasetNameTest, NestedNamesAndSymlinksStayingInsideResolve) {
  absl::StatusOr<fs::path> box = ResolveDataRootName(scratch_.root(), "box/box.vtk");
  ASSERT_TRUE(box.ok()) << box.status();
  EXPECT_EQ(*box, scratch_.root() / "box" / "box.vtk");
  absl::StatusOr<fs::path> alias = ResolveDataRootName(scratch_.root(), "alias.vtk");
  ASSERT_TRUE(alias.ok()) << alias.status();
  EXPECT_EQ(*alias, scratch_.root() / "box" / "box.vtk");
}

TEST_F(DatasetNameTest, SymlinksLeadingOutOfTheRootAreRefused) {
  // The target exists and is a valid dataset: only the confinement refuses it.
  ASSERT_TRUE(fs::is_regular_file(scratch_.root() / "escape.vtk"));
  for (const std::string name : {"escape.vtk", "escape_dir/secret.vtk", "escape_dir/none.vtk"}) {
    absl::StatusOr<fs::path> r = ResolveDataRootName(scratch_.root(), name);
    ASSERT_FALSE(r.ok()) << name;
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << name;
    EXPECT_NE(r.status().message().find("outside the data root"), absl::string_view::npos);
    EXPECT_EQ(r.status().message().find(scratch_.scratch().string()), absl::string_view::npos)
        << r.status();
  }
}

TEST_F(DatasetNameTest, DotDotAbsoluteAndNulNamesAreRefused) {
  EXPECT_EQ(Code("../outside/secret.vtk"), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Code("box/../../outside/secret.vtk"), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Code("box/../box/box.vtk"), absl::StatusCode::kInvalidArgument);  // any ".."
  EXPECT_EQ(Code((scratch_.scratch() / "outside" / "secret.vtk").string()),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Code(std::string("box/box.vtk\0x", 13)), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Code(""), absl::StatusCode::kInvalidArgument);
}

TEST_F(DatasetNameTest, MissingUnsupportedAndRootlessNamesAreNotFound) {
  scratch_.Write("root/notes.txt", "hello");
  EXPECT_EQ(Code("box/none.vtk"), absl::StatusCode::kNotFound);
  EXPECT_EQ(Code("box"), absl::StatusCode::kNotFound);
  EXPECT_EQ(Code("notes.txt"), absl::StatusCode::kNotFound);
  EXPECT_EQ(ResolveDataRootName("", "box/box.vtk").status().code(), absl::StatusCode::kNotFound);
  absl::StatusOr<fs::path> gone =
      ResolveDataRootName(scratch_.scratch() / "no_such_root", "box/box.vtk");
  EXPECT_EQ(gone.status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(gone.status().message().find(scratch_.scratch().string()), absl::string_view::npos)
      << gone.status();
}

TEST(DatasetName, BuiltinNamesAndFormats) {
  EXPECT_TRUE(IsBuiltinName("builtin/abc"));
  EXPECT_FALSE(IsBuiltinName("box/box.vtk"));
  EXPECT_EQ(FormatOfPath("a/b.vtk"), "vtk-legacy");
  EXPECT_EQ(FormatOfPath("a/b.nhdr"), "nrrd");
  EXPECT_EQ(FormatOfPath("a/b.txt"), "");
}

}  // namespace
}  // namespace clearflow::server
