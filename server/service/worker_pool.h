// WorkerPool: the bounded Boost.Asio thread pool every compute and render job runs on.
// Jobs that name a session run one at a time, in arrival order, on that session's strand;
// the rest run on any free worker. A bounded wait queue turns overload into an immediate
// RESOURCE_EXHAUSTED instead of an ever-growing backlog.
#pragma once

#include <utility>  // before Boost.Asio: GCC 12 + Boost 1.74 in C++20 need std::exchange

#include <boost/asio/strand.hpp>
#include <boost/asio/thread_pool.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "absl/status/status.h"

namespace clearflow::server {

class WorkerPool {
 public:
  struct Options {
    int workers = 0;          // threads; 0 = std::thread::hardware_concurrency()
    size_t max_queued = 256;  // jobs allowed to wait for a worker (running ones not counted)
  };
  explicit WorkerPool(Options options);
  ~WorkerPool();  // Shutdown()
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Runs `job` on a worker and blocks until it returned. A non-empty `strand_key` (a session
  // name) serializes the job behind earlier jobs with the same key. `queued`, when given,
  // receives how long the job waited before it started. Returns ResourceExhausted (naming the
  // limit) when max_queued jobs already wait, Unavailable once Shutdown began; an exception
  // thrown by `job` is rethrown here, on the caller's thread.
  absl::Status Run(std::string_view strand_key, const std::function<void()>& job,
                   std::chrono::steady_clock::duration* queued = nullptr);

  // Refuses new jobs, lets queued and running ones finish, joins the threads. Idempotent.
  void Shutdown();

  int workers() const { return workers_; }
  size_t max_queued() const { return options_.max_queued; }
  size_t queued() const { return queued_.load(); }    // waiting for a worker now
  size_t running() const { return running_.load(); }  // on a worker now
  size_t strands() const;                              // sessions with a job queued or running

 private:
  using Strand = boost::asio::strand<boost::asio::thread_pool::executor_type>;
  struct StrandEntry {
    std::shared_ptr<Strand> strand;
    size_t users = 0;  // jobs of this key submitted and not yet finished
  };
  std::shared_ptr<Strand> AcquireStrand(std::string_view key);
  void ReleaseStrand(std::string_view key);

  Options options_;
  int workers_;
  boost::asio::thread_pool pool_;
  std::atomic<size_t> queued_{0};
  std::atomic<size_t> running_{0};
  mutable std::mutex mutex_;  // guards strands_
  std::map<std::string, StrandEntry, std::less<>> strands_;
  std::mutex state_mutex_;  // guards the three below
  std::condition_variable idle_;
  size_t inflight_ = 0;  // Run calls past admission and not yet returned
  bool accepting_ = true;
  bool joined_ = false;
};

}  // namespace clearflow::server
