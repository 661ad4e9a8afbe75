#include "common/status/operation_control.h"

#include <atomic>
#include <thread>
#include <vector>

#include "gtest/gtest.h"

namespace clearflow {
namespace {

TEST(OperationControl, NullControlIsNeverCancelledAndReportsNothing) {
  EXPECT_FALSE(IsCancelled(nullptr));
  ReportProgress(nullptr, 0.5, "stage");  // must not crash
}

TEST(OperationControl, CancelLatchesAndCheckIsPolledUntilTrue) {
  int polls = 0;
  bool external = false;
  OperationControl control([&] { ++polls; return external; }, nullptr);
  EXPECT_FALSE(control.Cancelled());
  EXPECT_FALSE(control.Cancelled());
  EXPECT_EQ(polls, 2);
  external = true;
  EXPECT_TRUE(control.Cancelled());
  external = false;  // a latched cancellation stays cancelled and stops polling
  EXPECT_TRUE(control.Cancelled());
  EXPECT_EQ(polls, 3);
}

TEST(OperationControl, InternalCancelWinsWithoutACheck) {
  OperationControl control;
  EXPECT_FALSE(IsCancelled(&control));
  control.Cancel();
  EXPECT_TRUE(IsCancelled(&control));
}

TEST(OperationControl, ProgressIsClampedAndCarriesTheStage) {
  std::vector<std::pair<double, std::string>> seen;
  OperationControl control(nullptr, [&](double f, std::string_view s) {
    seen.emplace_back(f, std::string(s));
  });
  control.Report(-0.5, "a");
  control.Report(0.25, "b");
  control.Report(7.0, "c");
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0].first, 0.0);
  EXPECT_EQ(seen[1].first, 0.25);
  EXPECT_EQ(seen[1].second, "b");
  EXPECT_EQ(seen[2].first, 1.0);
}

TEST(OperationControl, CancelFromAnotherThreadIsSeen) {
  OperationControl control;
  std::atomic<bool> saw{false};
  std::thread worker([&] {
    while (!control.Cancelled()) std::this_thread::yield();
    saw = true;
  });
  control.Cancel();
  worker.join();
  EXPECT_TRUE(saw);
}

TEST(OperationControl, CancelledDuringNamesTheStage) {
  const absl::Status s = CancelledDuring("tracing streamlines");
  EXPECT_EQ(s.code(), absl::StatusCode::kCancelled);
  EXPECT_NE(s.message().find("tracing streamlines"), std::string::npos);
}

}  // namespace
}  // namespace clearflow
