// StreamOwner: admission up to max_open, a Done stream is destroyed later by the owner (on the
// next Add or in WaitAll, on the owner's caller's thread, never its own), WaitAll waits for every
// stream and joins them, DrainAll drains open streams and later ones. The fake streams run a
// worker thread like Interact's and report Done as their last act; waits that would hang on a
// bug are bounded and fail instead.
#include "server/service/stream_owner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace clearflow::server {
namespace {

using namespace std::chrono_literals;

// What the test learns about a stream after the owner destroyed it.
struct Trace {
  std::atomic<bool> destroyed{false};
  std::atomic<bool> drained{false};
  std::thread::id worker_id;
  std::thread::id destroyed_on;
  std::atomic<bool> worker_finished_before_destruction{false};
};

// A stream with a worker thread that ends when told to (End) or drained, then reports Done.
class FakeStream final : public OwnedStream {
 public:
  FakeStream(StreamOwner& owner, Trace& trace) : owner_(owner), trace_(trace) {}
  ~FakeStream() override {
    trace_.destroyed_on = std::this_thread::get_id();
    if (worker_.joinable()) worker_.join();
    trace_.worker_finished_before_destruction = worker_returned_.load();
    trace_.destroyed = true;
  }

  void Start() {
    worker_ = std::thread([this] {
      {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait(lock, [&] { return ended_; });
      }
      worker_returned_ = true;
      owner_.Done(this);  // the last act: nothing of `this` is used after it
    });
    trace_.worker_id = worker_.get_id();
  }
  void End() {
    std::lock_guard<std::mutex> lock(mu_);
    ended_ = true;
    cv_.notify_all();
  }
  void Drain() override {
    trace_.drained = true;
    End();
  }

 private:
  StreamOwner& owner_;
  Trace& trace_;
  std::thread worker_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool ended_ = false;
  std::atomic<bool> worker_returned_{false};
};

// Adds a started fake stream; returns it (owned by `owner`) and whether it was admitted.
std::pair<FakeStream*, bool> AddStream(StreamOwner& owner, Trace& trace, size_t max_open) {
  auto stream = std::make_unique<FakeStream>(owner, trace);
  FakeStream* raw = stream.get();
  const bool admitted = owner.Add(std::move(stream), max_open);
  raw->Start();
  return {raw, admitted};
}

// Waits (bounded) until `stream`'s Done has been seen: open() dropped to `open`.
bool WaitForOpen(const StreamOwner& owner, size_t open) {
  for (int i = 0; i < 1000 && owner.open() != open; ++i) std::this_thread::sleep_for(5ms);
  return owner.open() == open;
}

TEST(StreamOwnerTest, AdmitsUpToMaxOpenAndFreesThePlaceOnDone) {
  StreamOwner owner;
  Trace a, b, c, d;
  auto [sa, admitted_a] = AddStream(owner, a, 2);
  auto [sb, admitted_b] = AddStream(owner, b, 2);
  auto [sc, admitted_c] = AddStream(owner, c, 2);
  EXPECT_TRUE(admitted_a);
  EXPECT_TRUE(admitted_b);
  EXPECT_FALSE(admitted_c) << "a third stream past max_open 2";
  EXPECT_EQ(owner.open(), 2u) << "a refused stream holds no place";
  EXPECT_EQ(owner.held(), 3u) << "but it is kept until its Done";

  sc->End();  // the refused one ends: the places stay taken
  sa->End();
  ASSERT_TRUE(WaitForOpen(owner, 1));
  auto [sd, admitted_d] = AddStream(owner, d, 2);
  EXPECT_TRUE(admitted_d) << "a's place is free again";
  sb->End();
  sd->End();
  owner.WaitAll();
  EXPECT_EQ(owner.open(), 0u);
  EXPECT_EQ(owner.held(), 0u);
}

TEST(StreamOwnerTest, ADoneStreamIsDestroyedLaterByTheOwnerNotByItself) {
  StreamOwner owner;
  Trace first, second;
  auto [s1, ok1] = AddStream(owner, first, 4);
  ASSERT_TRUE(ok1);
  s1->End();
  ASSERT_TRUE(WaitForOpen(owner, 0));
  // Done only hands the stream back: it still exists until the owner reaps it.
  EXPECT_FALSE(first.destroyed);
  EXPECT_EQ(owner.held(), 1u);

  auto [s2, ok2] = AddStream(owner, second, 4);  // the next stream reaps the finished one
  ASSERT_TRUE(ok2);
  EXPECT_TRUE(first.destroyed);
  EXPECT_TRUE(first.worker_finished_before_destruction) << "the destructor joined the worker";
  EXPECT_EQ(first.destroyed_on, std::this_thread::get_id()) << "destroyed by Add's caller";
  EXPECT_NE(first.destroyed_on, first.worker_id) << "never on its own thread";
  EXPECT_FALSE(second.destroyed);
  EXPECT_EQ(owner.held(), 1u);
  s2->End();
  owner.WaitAll();
  EXPECT_TRUE(second.destroyed);
}

TEST(StreamOwnerTest, WaitAllWaitsForEveryStreamThenJoinsThem) {
  StreamOwner owner;
  constexpr int kStreams = 8;
  std::vector<Trace> traces(kStreams);
  std::vector<FakeStream*> streams;
  for (Trace& t : traces) streams.push_back(AddStream(owner, t, kStreams).first);
  std::atomic<bool> returned{false};
  auto waiting = std::async(std::launch::async, [&] {
    owner.WaitAll();
    returned = true;
  });
  // All but the last end: WaitAll must still wait for that one.
  for (int i = 0; i + 1 < kStreams; ++i) streams[size_t(i)]->End();
  ASSERT_TRUE(WaitForOpen(owner, 1));
  EXPECT_EQ(waiting.wait_for(100ms), std::future_status::timeout);
  EXPECT_FALSE(returned);
  for (int i = 0; i + 1 < kStreams; ++i)
    EXPECT_FALSE(traces[size_t(i)].destroyed) << "WaitAll destroys them once all are Done";
  streams.back()->End();
  ASSERT_EQ(waiting.wait_for(10s), std::future_status::ready) << "WaitAll never returned";
  for (const Trace& t : traces) {
    EXPECT_TRUE(t.destroyed);
    EXPECT_TRUE(t.worker_finished_before_destruction);
  }
  EXPECT_EQ(owner.held(), 0u);
}

TEST(StreamOwnerTest, DrainAllEndsOpenStreamsAndThoseThatComeLater) {
  StreamOwner owner;
  Trace open1, open2, ended, late;
  auto [s1, ok1] = AddStream(owner, open1, 4);
  auto [s2, ok2] = AddStream(owner, open2, 4);
  auto [s3, ok3] = AddStream(owner, ended, 4);
  ASSERT_TRUE(ok1 && ok2 && ok3);
  s3->End();
  ASSERT_TRUE(WaitForOpen(owner, 2));
  owner.DrainAll();
  EXPECT_TRUE(open1.drained);
  EXPECT_TRUE(open2.drained);
  EXPECT_FALSE(ended.drained) << "a Done stream is not drained";
  // Drained streams end on their own; WaitAll returns once they did.
  auto waiting = std::async(std::launch::async, [&] { owner.WaitAll(); });
  ASSERT_EQ(waiting.wait_for(10s), std::future_status::ready) << "drained streams never ended";
  EXPECT_TRUE(open1.destroyed && open2.destroyed && ended.destroyed);

  // A stream that arrives during the shutdown is drained at once.
  auto [s4, ok4] = AddStream(owner, late, 4);
  EXPECT_TRUE(ok4);
  EXPECT_TRUE(late.drained);
  owner.WaitAll();
  EXPECT_TRUE(late.destroyed);
}

TEST(StreamOwnerTest, TheOwnersDestructorWaitsForItsStreams) {
  Trace trace;
  auto owner = std::make_unique<StreamOwner>();
  FakeStream* stream = AddStream(*owner, trace, 1).first;
  std::thread ender([stream] {
    std::this_thread::sleep_for(50ms);
    stream->End();
  });
  owner.reset();  // waits for the stream's Done, then destroys it
  EXPECT_TRUE(trace.destroyed);
  EXPECT_TRUE(trace.worker_finished_before_destruction);
  ender.join();
}

}  // namespace
}  // namespace clearflow::server
