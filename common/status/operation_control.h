// OperationControl: cooperative cancellation and progress reporting for long computations.
// The service layer makes one per request (wired to the gRPC call's cancellation and deadline)
// and passes a pointer down; algorithms poll Cancelled() every few thousand steps from any
// thread and return CancelledError, so a cancelled request stops promptly and frees its memory
// on the way out. A null control means "never cancelled, nobody listens".
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <string_view>

#include "absl/status/status.h"

namespace clearflow {

class OperationControl {
 public:
  // Polled by Cancelled(); it may be called from several threads at once, so it must be
  // thread-safe (grpc::ServerContext::IsCancelled() is). Kept cheap: it is called often.
  using CancelCheck = std::function<bool()>;
  // Receives the fraction done in [0, 1] and the stage name. Called from any thread, possibly
  // concurrently: the sink synchronizes. Fractions from one stage never decrease.
  using ProgressSink = std::function<void(double fraction, std::string_view stage)>;

  OperationControl() = default;
  OperationControl(CancelCheck cancel_check, ProgressSink progress_sink)
      : cancel_check_(std::move(cancel_check)), progress_sink_(std::move(progress_sink)) {}
  OperationControl(const OperationControl&) = delete;
  OperationControl& operator=(const OperationControl&) = delete;

  // Cancels from inside (a deadline timer, a server shutdown, a test).
  void Cancel() { cancelled_.store(true, std::memory_order_relaxed); }

  bool Cancelled() const {
    if (cancelled_.load(std::memory_order_relaxed)) return true;
    if (cancel_check_ && cancel_check_()) {
      cancelled_.store(true, std::memory_order_relaxed);  // latch: later polls skip the call
      return true;
    }
    return false;
  }

  void Report(double fraction, std::string_view stage) const {
    if (progress_sink_) progress_sink_(fraction < 0 ? 0 : (fraction > 1 ? 1 : fraction), stage);
  }

 private:
  mutable std::atomic<bool> cancelled_{false};
  CancelCheck cancel_check_;
  ProgressSink progress_sink_;
};

// Null-safe helpers for algorithms that take `const OperationControl* control = nullptr`.
inline bool IsCancelled(const OperationControl* control) {
  return control != nullptr && control->Cancelled();
}
inline void ReportProgress(const OperationControl* control, double fraction,
                           std::string_view stage) {
  if (control != nullptr) control->Report(fraction, stage);
}
// The error every cancelled algorithm returns, naming where it stopped.
inline absl::Status CancelledDuring(std::string_view stage) {
  return absl::CancelledError(std::string("cancelled during ") + std::string(stage));
}

}  // namespace clearflow
