// A test suite that shares one real clearflow-server (started once per suite, on an ephemeral
// loopback port) and a scratch folder, with helpers to run the CLI against that server.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/e2e/server_process.h"

namespace clearflow::testing {

class CliSuite : public ::testing::Test {
 protected:
  // Suites that need server flags (e.g. --data-root) define their own SetUpTestSuite calling
  // StartServer(flags).
  static void SetUpTestSuite() { StartServer({}); }
  static void TearDownTestSuite() { StopServer(); }
  static void StartServer(const std::vector<std::string>& flags) {
    server_ = new ServerProcess(flags);
    dir_ = std::filesystem::temp_directory_path() /
           ("clearflow-e2e-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
  }
  static void StopServer() {
    delete server_;
    server_ = nullptr;
    std::filesystem::remove_all(dir_);
  }
  void SetUp() override { ASSERT_TRUE(server_ && server_->ok()) << server_->error(); }

  // `clearflow --server ADDR args...`.
  static CommandResult Cli(std::vector<std::string> args) {
    args.insert(args.begin(), {BinaryPath("clearflow"), "--server", server_->address()});
    return RunCommand(args);
  }
  // `clearflow --json ...`, expecting success; its stdout parsed (null on failure).
  static nlohmann::json CliJson(std::vector<std::string> args) {
    args.insert(args.begin(), "--json");
    const CommandResult r = Cli(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }
  // `clearflow --json ...` expected to fail with `exit_code`: the path of the first field
  // violation in its JSON error on stderr ("" when the error names no field).
  static std::string CliErrorField(std::vector<std::string> args, int exit_code = 2) {
    args.insert(args.begin(), "--json");
    const CommandResult r = Cli(args);
    EXPECT_EQ(r.exit_code, exit_code) << r.err;
    const nlohmann::json error = nlohmann::json::parse(r.err, nullptr, false);
    EXPECT_TRUE(error.is_object()) << "one JSON object on stderr: " << r.err;
    if (!error.is_object() || !error.contains("field_violations")) return "";
    return error["field_violations"][0].value("field", "");
  }
  // A new session's name ("sessions/ID").
  static std::string NewSession() { return CliJson({"session-create"}).at("name"); }
  // A file in the suite's scratch folder.
  static std::string Path(const std::string& name) { return (dir_ / name).string(); }

  static inline ServerProcess* server_ = nullptr;
  static inline std::filesystem::path dir_;
};

}  // namespace clearflow::testing
