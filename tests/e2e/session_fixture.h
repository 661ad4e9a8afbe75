// Fixture of the e2e suites that drive the server through the C++ client: one clearflow-server
// and one scratch folder per suite, and per test a client with a fresh session of its own.
// `Suite` names the scratch folder (Suite::kName) and gets its own server (static members per
// instantiation).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include "client/cpp/clearflow_client.h"
#include "tests/e2e/server_process.h"

namespace clearflow::testing {

template <typename Suite>
class SessionFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new ServerProcess();
    dir_ = std::filesystem::temp_directory_path() /
           ("clearflow-" + std::string(Suite::kName) + "-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
    std::filesystem::remove_all(dir_);
  }
  void SetUp() override {
    ASSERT_TRUE(server_->ok()) << server_->error();
    client_ =
        std::make_unique<client::ClearFlowClient>(server_->address(), std::chrono::seconds(120));
    auto session = client_->CreateSession(0);
    ASSERT_TRUE(session.ok()) << session.status();
    session_ = session->name();
  }

  static inline ServerProcess* server_ = nullptr;
  static inline std::filesystem::path dir_;
  std::unique_ptr<client::ClearFlowClient> client_;
  std::string session_;
};

}  // namespace clearflow::testing
