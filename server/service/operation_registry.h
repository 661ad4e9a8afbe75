// In-flight operations keyed by request id: their progress (fraction done, stage), their
// cancellation switch and, once done, their final status. WatchOperation follows one from a
// second connection and CancelOperation stops one; finished operations stay visible for a
// short while so a watcher that arrives late still learns how it ended.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/status/operation_control.h"

namespace clearflow::server {

class Operation {
 public:
  using Clock = std::chrono::steady_clock;
  struct Progress {
    double fraction = 0;  // overall, in [0, 1], never decreasing
    std::string stage;
    bool done = false;
    absl::Status status;  // meaningful once done
    uint64_t version = 0;  // bumped on every visible change
  };

  // `cancel_check` (e.g. the call's ServerContext::IsCancelled) is polled by control().
  Operation(std::string id, std::string method, OperationControl::CancelCheck cancel_check);
  Operation(const Operation&) = delete;
  Operation& operator=(const Operation&) = delete;

  const std::string& id() const { return id_; }
  const std::string& method() const { return method_; }
  // What algorithms get: polls the cancel check and Cancel(), reports into this operation.
  const OperationControl& control() const { return control_; }

  // Starts a service stage that covers [lo, hi] of the whole operation: the algorithm's
  // fractions of this stage map linearly into it. Stages must be started in increasing order.
  void BeginStage(std::string_view stage, double lo, double hi);
  void Cancel() { control_.Cancel(); }
  void Finish(const absl::Status& status);

  Progress Get() const;
  // Waits until the version passes `seen`, the operation is done, or `timeout` elapsed.
  Progress WaitForChange(uint64_t seen, std::chrono::milliseconds timeout) const;
  // When Finish ran (meaningless before).
  Clock::time_point finished_at() const;

 private:
  void OnReport(double fraction, std::string_view stage);

  const std::string id_;
  const std::string method_;
  OperationControl control_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  Progress progress_;
  double stage_lo_ = 0, stage_hi_ = 1;
  Clock::time_point finished_at_{};
};

class OperationRegistry {
 public:
  struct Options {
    std::chrono::seconds keep_finished{120};  // how long a finished operation stays findable
    size_t max_finished = 1024;               // and at most this many of them
  };
  explicit OperationRegistry(Options options) : options_(options) {}
  OperationRegistry() : OperationRegistry(Options{}) {}

  // Registers a new operation. AlreadyExists when one with this id is still running (a
  // finished one with the same id is replaced).
  absl::StatusOr<std::shared_ptr<Operation>> Start(
      const std::string& id, const std::string& method,
      OperationControl::CancelCheck cancel_check);
  // Marks it finished and keeps it for keep_finished.
  void Finish(const std::shared_ptr<Operation>& operation, const absl::Status& status);
  // NotFound for an id that is unknown or finished too long ago.
  absl::StatusOr<std::shared_ptr<Operation>> Find(std::string_view id);

  size_t size() const;

  // A fresh request id: 16 random hex digits.
  static std::string NewId();
  // Validates a client-chosen id: 1-128 characters from [A-Za-z0-9._:-], so it is safe to
  // log and to pass on. InvalidArgument naming the rule otherwise.
  static absl::Status ValidateId(std::string_view id);

 private:
  void PruneLocked(Operation::Clock::time_point now);

  Options options_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Operation>, std::less<>> operations_;
  std::deque<std::shared_ptr<Operation>> finished_;  // in finishing order, for pruning
};

}  // namespace clearflow::server
