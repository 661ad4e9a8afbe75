// WorkerPool: per-key ordering, parallelism across keys, the bounded queue, exceptions and
// draining shutdown. Jobs block on latches the test controls, so no assertion depends on
// timing; waits that would hang on a bug are bounded and fail instead.
#include "server/service/worker_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <future>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace clearflow::server {
namespace {

using namespace std::chrono_literals;

// A one-shot gate: jobs Wait() until the test Open()s it.
class Gate {
 public:
  void Open() {
    std::lock_guard<std::mutex> lock(mutex_);
    open_ = true;
    cv_.notify_all();
  }
  bool Wait(std::chrono::milliseconds timeout = 10s) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return open_; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool open_ = false;
};

// Polls `predicate` until true or 10 s passed.
template <typename Predicate>
bool Eventually(Predicate predicate) {
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (!predicate()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

TEST(WorkerPool, JobsOfOneSessionRunOneAtATimeInArrivalOrder) {
  WorkerPool pool({4, 64});
  Gate gate;
  std::atomic<int> active{0}, max_active{0};
  std::mutex order_mutex;
  std::vector<int> order;
  auto job = [&](int i) {
    return [&, i] {
      const int now = ++active;
      int seen = max_active.load();
      while (now > seen && !max_active.compare_exchange_weak(seen, now)) {
      }
      if (i == 0) gate.Wait();
      {
        std::lock_guard<std::mutex> lock(order_mutex);
        order.push_back(i);
      }
      --active;
    };
  };
  std::vector<std::future<absl::Status>> results;
  // Job 0 holds the strand; jobs 1..5 are submitted one after the other, each once the
  // previous one is known to wait, so their arrival order is 1..5.
  results.push_back(std::async(std::launch::async, [&] { return pool.Run("s1", job(0)); }));
  ASSERT_TRUE(Eventually([&] { return pool.running() == 1; }));
  for (int i = 1; i <= 5; ++i) {
    results.push_back(std::async(std::launch::async, [&, i] { return pool.Run("s1", job(i)); }));
    ASSERT_TRUE(Eventually([&] { return pool.queued() == size_t(i); }));
  }
  EXPECT_EQ(pool.running(), 1u) << "free workers must not take jobs of a busy session";
  gate.Open();
  for (auto& r : results) EXPECT_TRUE(r.get().ok());
  EXPECT_EQ(max_active.load(), 1);
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(pool.strands(), 0u) << "strands of idle sessions are dropped";
}

TEST(WorkerPool, DifferentSessionsAndSessionlessJobsRunConcurrently) {
  WorkerPool pool({3, 64});
  // Each job waits until all three run at once: serialized jobs would time out.
  std::atomic<int> arrived{0};
  std::atomic<int> timeouts{0};
  auto job = [&] {
    ++arrived;
    if (!Eventually([&] { return arrived.load() == 3; })) ++timeouts;
  };
  auto a = std::async(std::launch::async, [&] { return pool.Run("sessions/a", job); });
  auto b = std::async(std::launch::async, [&] { return pool.Run("sessions/b", job); });
  auto c = std::async(std::launch::async, [&] { return pool.Run("", job); });
  EXPECT_TRUE(a.get().ok());
  EXPECT_TRUE(b.get().ok());
  EXPECT_TRUE(c.get().ok());
  EXPECT_EQ(timeouts.load(), 0);
}

TEST(WorkerPool, FullQueueAnswersResourceExhaustedNamingTheLimit) {
  WorkerPool pool({1, 2});
  Gate gate;
  auto blocked = [&] { gate.Wait(); };
  std::vector<std::future<absl::Status>> waiting;
  waiting.push_back(std::async(std::launch::async, [&] { return pool.Run("", blocked); }));
  ASSERT_TRUE(Eventually([&] { return pool.running() == 1; }));
  waiting.push_back(std::async(std::launch::async, [&] { return pool.Run("", blocked); }));
  waiting.push_back(std::async(std::launch::async, [&] { return pool.Run("x", blocked); }));
  ASSERT_TRUE(Eventually([&] { return pool.queued() == 2; }));
  bool ran = false;
  const absl::Status rejected = pool.Run("", [&] { ran = true; });
  EXPECT_EQ(rejected.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_NE(rejected.message().find("--max-queued 2"), std::string::npos) << rejected;
  EXPECT_FALSE(ran);
  gate.Open();
  for (auto& w : waiting) EXPECT_TRUE(w.get().ok());
  // Room again once the queue drained.
  EXPECT_TRUE(pool.Run("", [&] { ran = true; }).ok());
  EXPECT_TRUE(ran);
}

TEST(WorkerPool, ReportsQueueTimeAndRethrowsOnTheCaller) {
  WorkerPool pool({1, 8});
  std::chrono::steady_clock::duration queued = -1s;
  EXPECT_TRUE(pool.Run("", [] {}, &queued).ok());
  EXPECT_GE(queued.count(), 0);
  EXPECT_THROW(pool.Run("s", [] { throw std::runtime_error("boom"); }).IgnoreError(),
               std::runtime_error);
  EXPECT_TRUE(pool.Run("s", [] {}).ok()) << "a throwing job must not wedge its strand";
}

TEST(WorkerPool, ShutdownLetsRunningJobsFinishThenRefuses) {
  WorkerPool pool({2, 8});
  Gate gate;
  std::atomic<bool> finished{false};
  auto running = std::async(std::launch::async, [&] {
    return pool.Run("s", [&] {
      gate.Wait();
      finished = true;
    });
  });
  ASSERT_TRUE(Eventually([&] { return pool.running() == 1; }));
  auto shutdown = std::async(std::launch::async, [&] { pool.Shutdown(); });
  EXPECT_EQ(shutdown.wait_for(50ms), std::future_status::timeout)
      << "Shutdown must wait for the running job";
  gate.Open();
  shutdown.get();
  EXPECT_TRUE(running.get().ok());
  EXPECT_TRUE(finished.load());
  EXPECT_EQ(pool.Run("", [] {}).code(), absl::StatusCode::kUnavailable);
}

}  // namespace
}  // namespace clearflow::server
