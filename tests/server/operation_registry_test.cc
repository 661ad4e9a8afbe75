// OperationRegistry / Operation: ids, duplicates, progress mapping and monotonicity,
// cancellation, waking watchers, and how long finished operations stay findable.
#include "server/service/operation_registry.h"

#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <set>
#include <thread>

namespace clearflow::server {
namespace {

using namespace std::chrono_literals;

TEST(OperationRegistry, FindsRunningOperationsAndRejectsDuplicateIds) {
  OperationRegistry registry;
  auto op = registry.Start("req-1", "ComputeStreamlines", nullptr);
  ASSERT_TRUE(op.ok()) << op.status();
  auto found = registry.Find("req-1");
  ASSERT_TRUE(found.ok());
  EXPECT_EQ(found->get(), op->get());
  EXPECT_EQ((*found)->method(), "ComputeStreamlines");
  auto duplicate = registry.Start("req-1", "Render", nullptr);
  EXPECT_EQ(duplicate.status().code(), absl::StatusCode::kAlreadyExists);
  EXPECT_NE(duplicate.status().message().find("req-1"), std::string::npos);
  EXPECT_EQ(registry.Find("nope").status().code(), absl::StatusCode::kNotFound);
  // Once finished, the id may be used again; the newer operation replaces the old one.
  registry.Finish(*op, absl::OkStatus());
  auto again = registry.Start("req-1", "Render", nullptr);
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ((*registry.Find("req-1"))->method(), "Render");
}

TEST(Operation, StageFractionsMapIntoTheWholeAndNeverDecrease) {
  Operation op("id", "M", nullptr);
  op.BeginStage("load", 0.0, 0.2);
  op.control().Report(0.5, "");
  EXPECT_DOUBLE_EQ(op.Get().fraction, 0.1);
  EXPECT_EQ(op.Get().stage, "load");
  op.BeginStage("trace", 0.2, 1.0);
  op.control().Report(0.5, "streamlines");  // an algorithm's own stage name wins
  EXPECT_DOUBLE_EQ(op.Get().fraction, 0.6);
  EXPECT_EQ(op.Get().stage, "streamlines");
  op.control().Report(0.25, "streamlines");  // late report from another thread
  EXPECT_DOUBLE_EQ(op.Get().fraction, 0.6);
  op.control().Report(7.0, "");  // clamped by OperationControl
  EXPECT_DOUBLE_EQ(op.Get().fraction, 1.0);
  EXPECT_FALSE(op.Get().done);
}

TEST(Operation, FinishRecordsTheStatusAndStopsProgress) {
  Operation op("id", "M", nullptr);
  op.BeginStage("trace", 0, 1);
  op.control().Report(0.3, "");
  op.Finish(absl::CancelledError("cancelled during streamlines"));
  const uint64_t version = op.Get().version;
  op.control().Report(0.9, "");
  const Operation::Progress p = op.Get();
  EXPECT_TRUE(p.done);
  EXPECT_EQ(p.status.code(), absl::StatusCode::kCancelled);
  EXPECT_DOUBLE_EQ(p.fraction, 0.3) << "a cancelled operation is not reported complete";
  EXPECT_EQ(p.version, version);
}

TEST(Operation, CancelAndTheCancelCheckBothStopTheControl) {
  Operation plain("a", "M", nullptr);
  EXPECT_FALSE(plain.control().Cancelled());
  plain.Cancel();
  EXPECT_TRUE(plain.control().Cancelled());
  std::atomic<bool> client_gone{false};
  Operation wired("b", "M", [&] { return client_gone.load(); });
  EXPECT_FALSE(wired.control().Cancelled());
  client_gone = true;
  EXPECT_TRUE(IsCancelled(&wired.control()));
}

TEST(Operation, WaitForChangeWakesOnProgressAndOnFinish) {
  Operation op("id", "M", nullptr);
  const uint64_t v0 = op.Get().version;
  EXPECT_EQ(op.WaitForChange(v0, 1ms).version, v0) << "no change: times out unchanged";
  auto waiter = std::async(std::launch::async, [&] { return op.WaitForChange(v0, 10s); });
  op.BeginStage("trace", 0, 1);
  EXPECT_GT(waiter.get().version, v0);
  const uint64_t v1 = op.Get().version;
  auto done = std::async(std::launch::async, [&] { return op.WaitForChange(v1, 10s); });
  op.Finish(absl::OkStatus());
  const Operation::Progress p = done.get();
  EXPECT_TRUE(p.done);
  EXPECT_DOUBLE_EQ(p.fraction, 1.0);
}

TEST(OperationRegistry, FinishedOperationsExpireByAgeAndCount) {
  OperationRegistry::Options options;
  options.keep_finished = std::chrono::seconds(0);
  OperationRegistry aged(options);
  auto op = aged.Start("x", "M", nullptr);
  ASSERT_TRUE(op.ok());
  aged.Finish(*op, absl::OkStatus());
  std::this_thread::sleep_for(2ms);
  EXPECT_EQ(aged.Find("x").status().code(), absl::StatusCode::kNotFound);

  options.keep_finished = std::chrono::seconds(600);
  options.max_finished = 2;
  OperationRegistry counted(options);
  for (const char* id : {"a", "b", "c"}) {
    auto o = counted.Start(id, "M", nullptr);
    ASSERT_TRUE(o.ok());
    counted.Finish(*o, absl::OkStatus());
  }
  EXPECT_EQ(counted.Find("a").status().code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(counted.Find("b").ok());
  EXPECT_TRUE(counted.Find("c").ok());
  EXPECT_EQ(counted.size(), 2u);
}

TEST(OperationRegistry, IdsAreFreshAndValidated) {
  std::set<std::string> ids;
  for (int i = 0; i < 100; ++i) {
    const std::string id = OperationRegistry::NewId();
    EXPECT_TRUE(OperationRegistry::ValidateId(id).ok()) << id;
    ids.insert(id);
  }
  EXPECT_EQ(ids.size(), 100u);
  EXPECT_TRUE(OperationRegistry::ValidateId("job-7:run_2.a").ok());
  EXPECT_EQ(OperationRegistry::ValidateId("").code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(OperationRegistry::ValidateId(std::string(129, 'a')).code(),
            absl::StatusCode::kInvalidArgument);
  const absl::Status bad = OperationRegistry::ValidateId("a b");
  EXPECT_EQ(bad.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(bad.message().find("character 1"), std::string::npos) << bad;
}

}  // namespace
}  // namespace clearflow::server
