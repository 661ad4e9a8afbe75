#include "server/service/operation_registry.h"

#include <algorithm>
#include <random>

#include "absl/strings/str_cat.h"

namespace clearflow::server {

Operation::Operation(std::string id, std::string method,
                     OperationControl::CancelCheck cancel_check)
    : id_(std::move(id)),
      method_(std::move(method)),
      control_(std::move(cancel_check),
               [this](double fraction, std::string_view stage) { OnReport(fraction, stage); }) {}

void Operation::BeginStage(std::string_view stage, double lo, double hi) {
  std::lock_guard<std::mutex> lock(mutex_);
  stage_lo_ = std::clamp(lo, 0.0, 1.0);
  stage_hi_ = std::clamp(hi, stage_lo_, 1.0);
  progress_.stage = std::string(stage);
  progress_.fraction = std::max(progress_.fraction, stage_lo_);
  ++progress_.version;
  changed_.notify_all();
}

void Operation::OnReport(double fraction, std::string_view stage) {
  // Called from the algorithm's threads, possibly concurrently and out of order: keep the
  // maximum so watchers see a non-decreasing fraction, and wake them only on a visible step
  // (0.1 %) so a tight loop of reports costs a lock, not a wake-up each.
  std::lock_guard<std::mutex> lock(mutex_);
  if (progress_.done) return;
  const double overall = stage_lo_ + fraction * (stage_hi_ - stage_lo_);
  const bool renamed = !stage.empty() && stage != progress_.stage;
  if (!renamed && overall < progress_.fraction + 1e-3) return;
  if (renamed) progress_.stage = std::string(stage);
  progress_.fraction = std::max(progress_.fraction, overall);
  ++progress_.version;
  changed_.notify_all();
}

void Operation::Finish(const absl::Status& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (progress_.done) return;
  progress_.done = true;
  progress_.status = status;
  if (status.ok()) progress_.fraction = 1;
  ++progress_.version;
  finished_at_ = Clock::now();
  changed_.notify_all();
}

Operation::Progress Operation::Get() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return progress_;
}

Operation::Progress Operation::WaitForChange(uint64_t seen,
                                             std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, timeout,
                    [&] { return progress_.version > seen || progress_.done; });
  return progress_;
}

Operation::Clock::time_point Operation::finished_at() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return finished_at_;
}

absl::StatusOr<std::shared_ptr<Operation>> OperationRegistry::Start(
    const std::string& id, const std::string& method,
    OperationControl::CancelCheck cancel_check) {
  std::lock_guard<std::mutex> lock(mutex_);
  PruneLocked(Operation::Clock::now());
  auto it = operations_.find(id);
  if (it != operations_.end() && !it->second->Get().done)
    return absl::AlreadyExistsError(absl::StrCat(
        "x-request-id '", id, "' names an operation that is still running (",
        it->second->method(), "); use a fresh id per request"));
  auto operation = std::make_shared<Operation>(id, method, std::move(cancel_check));
  operations_[id] = operation;
  return operation;
}

void OperationRegistry::Finish(const std::shared_ptr<Operation>& operation,
                               const absl::Status& status) {
  operation->Finish(status);
  std::lock_guard<std::mutex> lock(mutex_);
  finished_.push_back(operation);
  PruneLocked(Operation::Clock::now());
}

void OperationRegistry::PruneLocked(Operation::Clock::time_point now) {
  while (!finished_.empty() &&
         (finished_.size() > options_.max_finished ||
          now - finished_.front()->finished_at() > options_.keep_finished)) {
    const std::shared_ptr<Operation>& old = finished_.front();
    auto it = operations_.find(old->id());
    // The id may have been reused by a newer operation: drop only this one.
    if (it != operations_.end() && it->second == old) operations_.erase(it);
    finished_.pop_front();
  }
}

absl::StatusOr<std::shared_ptr<Operation>> OperationRegistry::Find(std::string_view id) {
  std::lock_guard<std::mutex> lock(mutex_);
  PruneLocked(Operation::Clock::now());
  auto it = operations_.find(id);
  if (it == operations_.end())
    return absl::NotFoundError(absl::StrCat(
        "no operation with request id '", std::string(id), "' is running or finished in the last ",
        options_.keep_finished.count(), " s"));
  return it->second;
}

size_t OperationRegistry::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return operations_.size();
}

std::string OperationRegistry::NewId() {
  thread_local std::mt19937_64 rng(std::random_device{}());
  static constexpr char kHex[] = "0123456789abcdef";
  uint64_t bits = rng();
  std::string id(16, '0');
  for (char& c : id) {
    c = kHex[bits & 15];
    bits >>= 4;
  }
  return id;
}

absl::Status OperationRegistry::ValidateId(std::string_view id) {
  constexpr size_t kMaxIdLength = 128;
  if (id.empty() || id.size() > kMaxIdLength)
    return absl::InvalidArgumentError(absl::StrCat("x-request-id must have 1 to ", kMaxIdLength,
                                                   " characters, got ", id.size()));
  for (size_t i = 0; i < id.size(); ++i) {
    const char c = id[i];
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == ':' || c == '-';
    if (!ok)
      return absl::InvalidArgumentError(absl::StrCat(
          "x-request-id may hold only letters, digits and . _ : -; character ", i, " is not one"));
  }
  return absl::OkStatus();
}

}  // namespace clearflow::server
