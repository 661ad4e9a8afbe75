// End to end: ListDatasets and ListObjects page (issue 12, API v1 tidy-up). A data root of
// 10,000 small files lists in pages of at most 1000 with stateless tokens; files removed
// between pages neither repeat nor skip an entry; a page_size above 1000 or a token that is
// not one is INVALID_ARGUMENT with a google.rpc.BadRequest field violation naming the field,
// from the C++ client and from the CLI (whose `datasets` follows the pages unless
// --page-size asks for one).
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "client/cpp/clearflow_client.h"
#include "common/status/field_violation.h"
#include "tests/e2e/server_process.h"

namespace clearflow::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kFiles = 10'000;
constexpr int kBuiltins =
    6;  // builtin/abc, double_gyre, tornado, burgers, saddle, converging_diverging

// The first field violation's path ("" when there is none).
std::string ViolatedField(const absl::Status& status) {
  const auto violations = status::FieldViolationsOf(status);
  return violations.empty() ? "" : violations[0].field;
}

class PaginationE2eTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("clearflow-e2e-pages-" + std::to_string(getpid()));
    fs::remove_all(root_);
    // Only the names matter to a listing (files are opened on describe), so one byte each:
    // 100 folders of 100 files.
    for (int i = 0; i < kFiles; ++i) {
      char folder[16], file[24];
      std::snprintf(folder, sizeof folder, "d%03d", i / 100);
      std::snprintf(file, sizeof file, "f%05d.vtk", i);
      if (i % 100 == 0) fs::create_directories(root_ / folder);
      std::ofstream(root_ / folder / file) << 'x';
    }
    server_ = new ServerProcess({"--data-root", root_.string(), "--no-render"});
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
    fs::remove_all(root_);
  }
  void SetUp() override {
    ASSERT_TRUE(server_ && server_->ok()) << server_->error();
    client_ = std::make_unique<client::ClearFlowClient>(server_->address());
  }

  static CommandResult Cli(std::vector<std::string> args) {
    args.insert(args.begin(), {BinaryPath("clearflow"), "--server", server_->address()});
    return RunCommand(args);
  }

  static inline ServerProcess* server_ = nullptr;
  static inline fs::path root_;
  std::unique_ptr<client::ClearFlowClient> client_;
};

TEST_F(PaginationE2eTest, TenThousandFilesListInPagesWithoutRepeatsOrGaps) {
  auto first = client_->ListDatasets();
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ(first->datasets_size(), 100) << "page_size 0 = 100";
  EXPECT_FALSE(first->next_page_token().empty());

  std::vector<std::string> names;
  std::string token;
  int pages = 0;
  do {
    auto page = client_->ListDatasets(1000, token);
    ASSERT_TRUE(page.ok()) << page.status();
    EXPECT_LE(page->datasets_size(), 1000);
    for (const auto& d : page->datasets()) names.push_back(d.name());
    token = page->next_page_token();
    ++pages;
  } while (!token.empty());
  EXPECT_EQ(pages, 11) << "10,006 entries in pages of 1000";
  ASSERT_EQ(names.size(), size_t(kFiles + kBuiltins));
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size())
      << "no dataset on two pages";
  EXPECT_EQ(names[kBuiltins], "d000/f00000.vtk");
  EXPECT_EQ(names.back(), "d099/f09999.vtk");
  EXPECT_TRUE(std::is_sorted(names.begin() + kBuiltins, names.end())) << "files in path order";

  auto all = client_->ListAllDatasets();
  ASSERT_TRUE(all.ok()) << all.status();
  ASSERT_EQ(all->datasets_size(), int(names.size()));
  for (int i = 0; i < all->datasets_size(); ++i)
    ASSERT_EQ(all->datasets(i).name(), names[size_t(i)]);
  EXPECT_EQ(all->datasets(kBuiltins).format(), v1::DATASET_FORMAT_VTK_LEGACY);
  EXPECT_EQ(all->datasets(0).format(), v1::DATASET_FORMAT_BUILTIN);
}

TEST_F(PaginationE2eTest, AFileRemovedBetweenPagesShiftsNothing) {
  // A page that ends on a file, then that file and the one after it disappear.
  auto page = client_->ListDatasets(kBuiltins + 10);
  ASSERT_TRUE(page.ok()) << page.status();
  ASSERT_EQ(page->datasets(kBuiltins + 9).name(), "d000/f00009.vtk");
  fs::remove(root_ / "d000" / "f00009.vtk");
  fs::remove(root_ / "d000" / "f00010.vtk");
  auto next = client_->ListDatasets(5, page->next_page_token());
  ASSERT_TRUE(next.ok()) << next.status();
  ASSERT_EQ(next->datasets_size(), 5);
  EXPECT_EQ(next->datasets(0).name(), "d000/f00011.vtk");
  std::ofstream(root_ / "d000" / "f00009.vtk") << 'x';
  std::ofstream(root_ / "d000" / "f00010.vtk") << 'x';
}

TEST_F(PaginationE2eTest, BadPageSizesAndTokensNameTheField) {
  for (int32_t size : {1001, -1}) {
    auto page = client_->ListDatasets(size);
    EXPECT_EQ(page.status().code(), absl::StatusCode::kInvalidArgument) << page.status();
    EXPECT_EQ(ViolatedField(page.status()), "page_size") << page.status();
  }
  EXPECT_NE(client_->ListDatasets(1001).status().message().find("1000"), std::string::npos)
      << "the message names the limit";
  auto session = client_->CreateSession(0);
  ASSERT_TRUE(session.ok()) << session.status();
  for (const std::string& token :
       {std::string("not a token!"), std::string("Zm9v"),
        std::string("ZGF0YXNldHMKYnVpbHRpbi9ub25l")}) {  // datasets\nbuiltin/none
    auto page = client_->ListDatasets(10, token);
    EXPECT_EQ(ViolatedField(page.status()), "page_token") << token << ": " << page.status();
    auto objects = client_->ListObjects(session->name(), 10, token);
    EXPECT_EQ(ViolatedField(objects.status()), "page_token") << token << ": " << objects.status();
  }
  // A dataset name that escapes the data root names the request's field.
  EXPECT_EQ(ViolatedField(client_->GetDataset("../outside.vtk").status()), "name");
  v1::ExportFieldRequest export_request;
  export_request.set_dataset("/etc/passwd.vtk");
  EXPECT_EQ(ViolatedField(client_->ExportField(export_request).status()), "dataset");
  // A datasets token is not an objects token.
  auto datasets = client_->ListDatasets(2);
  ASSERT_TRUE(datasets.ok());
  EXPECT_EQ(
      ViolatedField(client_->ListObjects(session->name(), 2, datasets->next_page_token()).status()),
      "page_token");
}

TEST_F(PaginationE2eTest, ObjectsPageInTheOrderTheyWereMadeAndTokensStayInTheirSession) {
  auto a = client_->CreateSession(0), b = client_->CreateSession(0);
  ASSERT_TRUE(a.ok() && b.ok());
  std::vector<std::string> made;
  for (int i = 0; i < 12; ++i) {  // 12 objects: "objects/10" sorts before "objects/2" as text
    v1::ComputeStreamlinesRequest request;
    request.set_dataset("builtin/abc");
    request.set_session(a->name());
    request.set_omit_geometry(true);
    v1::Vec3* seed = request.add_seeds();
    seed->set_x(1 + 0.1 * i), seed->set_y(1), seed->set_z(1);
    request.mutable_params()->set_max_steps(5);
    auto r = client_->ComputeStreamlines(request);
    ASSERT_TRUE(r.ok()) << r.status();
    made.push_back(r->object());
  }
  auto first = client_->ListObjects(a->name(), 5);
  ASSERT_TRUE(first.ok()) << first.status();
  ASSERT_EQ(first->objects_size(), 5);
  EXPECT_EQ(first->objects(0).kind(), v1::OBJECT_KIND_STREAMLINES);
  // The first page's last object and the next one go before the second page.
  ASSERT_TRUE(client_->DeleteObject(made[4]).ok());
  ASSERT_TRUE(client_->DeleteObject(made[5]).ok());
  std::vector<std::string> listed;
  for (const auto& o : first->objects()) listed.push_back(o.name());
  std::string token = first->next_page_token();
  while (!token.empty()) {
    EXPECT_EQ(ViolatedField(client_->ListObjects(b->name(), 5, token).status()), "page_token")
        << "a token of session a is refused in session b";
    auto page = client_->ListObjects(a->name(), 5, token);
    ASSERT_TRUE(page.ok()) << page.status();
    for (const auto& o : page->objects()) listed.push_back(o.name());
    token = page->next_page_token();
  }
  std::vector<std::string> expected(made.begin(), made.begin() + 5);
  expected.insert(expected.end(), made.begin() + 6, made.end());
  EXPECT_EQ(listed, expected);
  auto all = client_->ListAllObjects(a->name());
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->objects_size(), 10);
}

TEST_F(PaginationE2eTest, CliFollowsThePagesOrShowsOne) {
  const CommandResult all = Cli({"--json", "datasets"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  const json list = json::parse(all.out);
  ASSERT_TRUE(list.is_array());
  EXPECT_EQ(list.size(), size_t(kFiles + kBuiltins)) << "every page, as one array";
  EXPECT_EQ(list[kBuiltins].at("name"), "d000/f00000.vtk");
  EXPECT_EQ(list[kBuiltins].at("format"), "vtk-legacy") << "the names the CLI always printed";

  const CommandResult one = Cli({"--json", "datasets", "--page-size", "7"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const json page = json::parse(one.out);
  ASSERT_EQ(page.at("datasets").size(), 7u);
  const std::string token = page.at("next_page_token");
  ASSERT_FALSE(token.empty());
  const CommandResult next = Cli({"--json", "datasets", "--page-size", "7", "--page-token", token});
  ASSERT_EQ(next.exit_code, 0) << next.err;
  EXPECT_EQ(json::parse(next.out).at("datasets")[0].at("name"), list[7].at("name"));

  const CommandResult bad = Cli({"--json", "datasets", "--page-size", "5000"});
  EXPECT_EQ(bad.exit_code, 2);
  const json error = json::parse(bad.err);
  EXPECT_EQ(error.at("code"), "INVALID_ARGUMENT") << bad.err;
  EXPECT_EQ(error.at("field_violations")[0].at("field"), "page_size") << bad.err;
  const CommandResult plain = Cli({"datasets", "--page-token", "garbage"});
  EXPECT_EQ(plain.exit_code, 2);
  EXPECT_NE(plain.err.find("\n  page_token: "), std::string::npos) << plain.err;
}

}  // namespace
}  // namespace clearflow::testing
