#include "server/service/worker_pool.h"

#include <boost/asio/post.hpp>
#include <exception>
#include <future>
#include <thread>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"

namespace clearflow::server {
namespace {

int WorkerCount(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : int(hw);
}

}  // namespace

WorkerPool::WorkerPool(Options options)
    : options_(options), workers_(WorkerCount(options.workers)), pool_(size_t(workers_)) {}

WorkerPool::~WorkerPool() { Shutdown(); }

std::shared_ptr<WorkerPool::Strand> WorkerPool::AcquireStrand(std::string_view key) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = strands_.find(key);
  if (it == strands_.end())
    it = strands_
             .emplace(std::string(key),
                      StrandEntry{std::make_shared<Strand>(pool_.get_executor()), 0})
             .first;
  ++it->second.users;
  return it->second.strand;
}

void WorkerPool::ReleaseStrand(std::string_view key) {
  // The entry goes when its last job finished, so the map holds only busy sessions; a later
  // job of the same session gets a fresh strand, which is fine: nothing of its is pending.
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = strands_.find(key);
  if (it != strands_.end() && --it->second.users == 0) strands_.erase(it);
}

size_t WorkerPool::strands() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return strands_.size();
}

absl::Status WorkerPool::Run(std::string_view strand_key, const std::function<void()>& job,
                             std::chrono::steady_clock::duration* queued) {
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (!accepting_) return absl::UnavailableError("the server is shutting down");
    ++inflight_;
  }
  struct Leave {  // on every way out: Shutdown waits for inflight_ to reach 0
    WorkerPool* pool;
    ~Leave() {
      std::lock_guard<std::mutex> lock(pool->state_mutex_);
      if (--pool->inflight_ == 0) pool->idle_.notify_all();
    }
  } leave{this};
  // Admission: count ourselves in first, back out when that went past the limit, so two
  // racing callers cannot both take the last place.
  if (queued_.fetch_add(1) >= options_.max_queued) {
    queued_.fetch_sub(1);
    return status::QuotaExceeded(
        "--max-queued",
        absl::StrCat("the server is busy: ", options_.max_queued,
                     " jobs already wait for a worker (--max-queued ", options_.max_queued,
                     ", --workers ", workers_, "); retry later"));
  }
  const auto submitted = std::chrono::steady_clock::now();
  std::promise<void> done;
  std::future<void> finished = done.get_future();
  auto task = [this, &job, &done, submitted, queued] {
    queued_.fetch_sub(1);
    running_.fetch_add(1);
    if (queued) *queued = std::chrono::steady_clock::now() - submitted;
    try {
      job();
      running_.fetch_sub(1);
      done.set_value();
    } catch (...) {
      running_.fetch_sub(1);
      done.set_exception(std::current_exception());
    }
  };
  if (strand_key.empty()) {
    boost::asio::post(pool_, std::move(task));
    finished.wait();
  } else {
    std::shared_ptr<Strand> strand = AcquireStrand(strand_key);
    boost::asio::post(*strand, std::move(task));
    finished.wait();
    ReleaseStrand(strand_key);
  }
  finished.get();  // rethrows the job's exception
  return absl::OkStatus();
}

void WorkerPool::Shutdown() {
  std::unique_lock<std::mutex> lock(state_mutex_);
  accepting_ = false;
  idle_.wait(lock, [this] { return inflight_ == 0; });
  if (joined_) return;
  joined_ = true;
  // Nothing is posted any more; join() without stop() lets the threads exit.
  pool_.join();
}

}  // namespace clearflow::server
