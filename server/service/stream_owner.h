// StreamOwner: owns the server's long-lived streams (Interact) from the moment gRPC asks for
// one until after gRPC is done with it, so that no stream deletes itself and none outlives the
// server. A stream is added when the call arrives, tells the owner Done() as its very last act
// (gRPC's OnDone), and is destroyed later by the owner — when the next stream arrives, or in
// WaitAll() at shutdown — never from its own thread. Its destructor joins the thread it runs
// its work on, so destroying the owner's streams is what joins them.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <vector>

namespace clearflow::server {

// What the owner needs of a stream.
class OwnedStream {
 public:
  virtual ~OwnedStream() = default;  // joins the stream's worker thread, if it started one
  // The server is shutting down: answer the request in hand, then end (UNAVAILABLE). Called
  // at most once, from the thread that drains; the stream may be ending on its own already.
  virtual void Drain() = 0;
};

class StreamOwner {
 public:
  StreamOwner() = default;
  ~StreamOwner() { WaitAll(); }
  StreamOwner(const StreamOwner&) = delete;
  StreamOwner& operator=(const StreamOwner&) = delete;

  // Takes `stream`. True when it got one of `max_open` places (it counts as open until Done),
  // false when that many streams are open already: it must then end at once with
  // RESOURCE_EXHAUSTED, and is kept (uncounted) until Done all the same. A stream added after
  // DrainAll is drained at once. Streams that were Done are destroyed here, outside the lock.
  bool Add(std::unique_ptr<OwnedStream> stream, size_t max_open) {
    std::vector<std::unique_ptr<OwnedStream>> finished;
    OwnedStream* drain_now = nullptr;
    bool admitted;
    {
      std::lock_guard<std::mutex> lock(mu_);
      TakeFinishedLocked(finished);
      admitted = open_ < max_open;
      if (admitted) ++open_;
      if (draining_) drain_now = stream.get();
      entries_.push_back({std::move(stream), admitted, false});
    }
    if (drain_now) drain_now->Drain();  // alive: it cannot be Done before it was started
    return admitted;
  }

  // The stream's last act (after gRPC's OnDone ran its course, nothing of the stream is used
  // any more): from here on the owner may destroy it, from another thread.
  void Done(const OwnedStream* stream) {
    std::lock_guard<std::mutex> lock(mu_);
    for (Entry& e : entries_)
      if (e.stream.get() == stream && !e.done) {
        e.done = true;
        if (e.counted) --open_;
      }
    done_.notify_all();
  }

  // Drains every stream that is not Done, and every stream added from now on.
  void DrainAll() {
    std::lock_guard<std::mutex> lock(mu_);
    draining_ = true;
    // Under the lock, so that no stream is destroyed meanwhile; a stream's Drain only takes
    // its own lock, and a stream never calls the owner while holding that.
    for (Entry& e : entries_)
      if (!e.done) e.stream->Drain();
  }

  // Waits until every stream is Done, then destroys them all (joining their threads). At
  // shutdown, once gRPC accepts no more calls.
  void WaitAll() {
    std::vector<std::unique_ptr<OwnedStream>> finished;
    {
      std::unique_lock<std::mutex> lock(mu_);
      done_.wait(lock, [&] {
        for (const Entry& e : entries_)
          if (!e.done) return false;
        return true;
      });
      TakeFinishedLocked(finished);
    }
  }

  // Streams holding one of the max_open places now.
  size_t open() const {
    std::lock_guard<std::mutex> lock(mu_);
    return open_;
  }
  // Streams not yet destroyed (Done ones included until the next Add / WaitAll).
  size_t held() const {
    std::lock_guard<std::mutex> lock(mu_);
    return entries_.size();
  }

 private:
  struct Entry {
    std::unique_ptr<OwnedStream> stream;
    bool counted;  // holds one of the max_open places
    bool done;
  };
  void TakeFinishedLocked(std::vector<std::unique_ptr<OwnedStream>>& out) {
    for (auto it = entries_.begin(); it != entries_.end();) {
      if (it->done) {
        out.push_back(std::move(it->stream));
        it = entries_.erase(it);
      } else {
        ++it;
      }
    }
  }

  mutable std::mutex mu_;
  std::condition_variable done_;
  std::list<Entry> entries_;
  size_t open_ = 0;
  bool draining_ = false;
};

}  // namespace clearflow::server
