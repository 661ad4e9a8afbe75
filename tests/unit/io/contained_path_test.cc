// The data-root confinement (contained_path.h, file_scope.h): references leading out of the
// root by "..", absolute paths or symlinks are refused, references inside it (nested, through
// symlinks that stay inside) resolve to their canonical file, and messages never carry the
// root's absolute path.
#include "common/io/contained_path.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "common/io/file_scope.h"
#include "tests/unit/io/io_test_util.h"

namespace clearflow::io {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

// scratch/root/{a.vti, sub/b.vti, sub/deeper/c.vti, links...}, scratch/outside/secret.vtk and
// scratch/root2 (a sibling whose name starts with the root's).
class ContainedPathTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = fs::canonical(fs::path(dir_.File("")));
    root_ = scratch_ / "root";
    fs::create_directories(root_ / "sub" / "deeper");
    fs::create_directories(scratch_ / "outside");
    fs::create_directories(scratch_ / "root2");
    for (const fs::path& p : {root_ / "a.vti", root_ / "sub" / "b.vti",
                              root_ / "sub" / "deeper" / "c.vti", scratch_ / "outside" / "secret.vtk",
                              scratch_ / "root2" / "x.vti"})
      dir_.Write(fs::relative(p, scratch_).string(), "bytes");
    fs::create_symlink("../outside/secret.vtk", root_ / "out_link.vtk");
    fs::create_symlink("sub/b.vti", root_ / "in_link.vti");
    fs::create_directory_symlink("../outside", root_ / "dir_link");
    fs::create_symlink("../outside/none.vtk", root_ / "dangling.vtk");
  }
  absl::StatusOr<fs::path> Resolve(const fs::path& base, const std::string& ref) const {
    return ResolveInsideRoot(root_, base, ref);
  }

  ScratchDir dir_{"contained"};
  fs::path scratch_, root_;
};

TEST_F(ContainedPathTest, IsInsideRootComparesWholeComponents) {
  EXPECT_TRUE(IsInsideRoot("/data", "/data"));
  EXPECT_TRUE(IsInsideRoot("/data", "/data/a/b.vti"));
  EXPECT_FALSE(IsInsideRoot("/data", "/database/b.vti"));
  EXPECT_FALSE(IsInsideRoot("/data", "/"));
  EXPECT_FALSE(IsInsideRoot("/data/sub", "/data/b.vti"));
  EXPECT_TRUE(IsInsideRoot("/", "/etc/passwd"));
}

TEST_F(ContainedPathTest, NestedAndParentReferencesInsideTheRootResolve) {
  absl::StatusOr<fs::path> c = Resolve(root_, "sub/deeper/c.vti");
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(*c, root_ / "sub" / "deeper" / "c.vti");
  // From a file in sub/deeper: up to sub, still inside.
  absl::StatusOr<fs::path> b = Resolve(root_ / "sub" / "deeper", "../b.vti");
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(*b, root_ / "sub" / "b.vti");
  absl::StatusOr<fs::path> a = Resolve(root_ / "sub", "./deeper/../../a.vti");
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(*a, root_ / "a.vti");
  // An absolute path inside the root is fine too.
  absl::StatusOr<fs::path> abs = Resolve(root_ / "sub", (root_ / "a.vti").string());
  ASSERT_TRUE(abs.ok()) << abs.status();
  EXPECT_EQ(*abs, root_ / "a.vti");
}

TEST_F(ContainedPathTest, DotDotLeadingOutIsRefused) {
  for (const auto& [base, ref] : std::vector<std::pair<fs::path, std::string>>{
           {root_, "../outside/secret.vtk"},
           {root_ / "sub", "../../outside/secret.vtk"},
           {root_ / "sub" / "deeper", "../../../root2/x.vti"},
           {root_, "sub/../../outside/secret.vtk"}}) {
    absl::StatusOr<fs::path> r = Resolve(base, ref);
    ASSERT_FALSE(r.ok()) << ref;
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << ref;
    EXPECT_NE(r.status().message().find("outside the data root"), absl::string_view::npos);
  }
}

TEST_F(ContainedPathTest, AbsolutePathsOutsideAreRefusedEvenWhenMissing) {
  for (const fs::path& p : {scratch_ / "outside" / "secret.vtk", fs::path("/etc/passwd"),
                            scratch_ / "outside" / "none.vtk", scratch_ / "root2" / "x.vti"}) {
    absl::StatusOr<fs::path> r = Resolve(root_, p.string());
    ASSERT_FALSE(r.ok()) << p;
    // InvalidArgument whether or not the file exists: the answer reveals nothing outside.
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << p;
  }
}

TEST_F(ContainedPathTest, SymlinksAreFollowedBeforeTheCheck) {
  for (const std::string ref : {"out_link.vtk", "dir_link/secret.vtk", "dir_link/none.vtk"}) {
    absl::StatusOr<fs::path> r = Resolve(root_, ref);
    ASSERT_FALSE(r.ok()) << ref;
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << ref;
  }
  // A symlink that stays inside resolves to its target.
  absl::StatusOr<fs::path> in = Resolve(root_, "in_link.vti");
  ASSERT_TRUE(in.ok()) << in.status();
  EXPECT_EQ(*in, root_ / "sub" / "b.vti");
  // A dangling symlink is never followed later: refused now.
  absl::StatusOr<fs::path> dangling = Resolve(root_, "dangling.vtk");
  EXPECT_FALSE(dangling.ok());
}

TEST_F(ContainedPathTest, MissingFilesFoldersAndEmptyNamesInsideAreErrors) {
  EXPECT_EQ(Resolve(root_, "sub/none.vti").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(Resolve(root_, "sub").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(Resolve(root_, "").status().code(), absl::StatusCode::kInvalidArgument);
}

TEST_F(ContainedPathTest, ConfinedScopeResolvesRelativeToTheReferencingFile) {
  absl::StatusOr<FileScope> scope = FileScope::InsideRoot(root_ / "sub" / "..");
  ASSERT_TRUE(scope.ok()) << scope.status();
  EXPECT_TRUE(scope->confined());
  EXPECT_EQ(scope->root(), root_);
  const std::string b = (root_ / "sub" / "b.vti").string();
  absl::StatusOr<std::string> c = scope->Resolve(b, "deeper/c.vti");
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(*c, (root_ / "sub" / "deeper" / "c.vti").string());
  EXPECT_EQ(scope->Resolve(b, "../../outside/secret.vtk").status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(scope->Name(*c), "sub/deeper/c.vti");
  // The unconfined scope (tools, tests) follows any reference and names files as given.
  const FileScope anywhere;
  absl::StatusOr<std::string> out = anywhere.Resolve(b, "../../outside/secret.vtk");
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(*out, (scratch_ / "outside" / "secret.vtk").string());
  EXPECT_EQ(anywhere.Name(b), b);
}

TEST_F(ContainedPathTest, ConfinedReadsRefuseOutsideFilesAndNameFilesRelatively) {
  absl::StatusOr<FileScope> scope = FileScope::InsideRoot(root_);
  ASSERT_TRUE(scope.ok()) << scope.status();
  absl::StatusOr<std::string> a = scope->ReadBytes((root_ / "a.vti").string());
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(*a, "bytes");
  for (const fs::path& p : {root_ / "out_link.vtk", scratch_ / "outside" / "secret.vtk"}) {
    absl::StatusOr<std::string> r = scope->ReadBytes(p.string());
    ASSERT_FALSE(r.ok()) << p;
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << p;
    EXPECT_EQ(r.status().message().find(scratch_.string()), absl::string_view::npos)
        << r.status();
  }
  absl::StatusOr<std::string> missing = scope->ReadBytes((root_ / "sub" / "none.vti").string());
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("sub/none.vti"), absl::string_view::npos);
  EXPECT_EQ(missing.status().message().find(scratch_.string()), absl::string_view::npos)
      << missing.status();
  // A root that does not exist: NotFound, without its path.
  absl::StatusOr<FileScope> none = FileScope::InsideRoot(scratch_ / "no_such_root");
  EXPECT_EQ(none.status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(none.status().message().find(scratch_.string()), absl::string_view::npos);
}

}  // namespace
}  // namespace clearflow::io
