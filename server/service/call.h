// Call: what a handler sees of the RPC it serves — the cancellation/progress control to pass
// to algorithms, stage marks (which are also cancellation points), and output accounting for
// the request's log line. ClearFlowServiceImpl::Serve makes one per request.
#pragma once

#include <atomic>
#include <cstddef>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "common/status/operation_control.h"
#include "server/service/operation_registry.h"

namespace clearflow::server {

// What the log line and the pool need to know of a request before it runs.
struct CallLabels {
  const char* method;            // "ComputeStreamlines"
  std::string_view session;      // "" when none: then the job needs no strand
  std::string_view dataset;      // "" when none
};

class Call {
 public:
  explicit Call(Operation& operation) : operation_(operation) {}
  Call(const Call&) = delete;
  Call& operator=(const Call&) = delete;

  // Pass to algorithms: `TraceStreamlines(..., call.control())`.
  const OperationControl* control() const { return &operation_.control(); }
  bool Cancelled() const { return operation_.control().Cancelled(); }

  // Marks the start of a stage that covers [lo, hi] of the request's progress, after checking
  // for cancellation: CANCELLED ("cancelled before STAGE") when the client cancelled, went
  // away or ran out of time. Use as RETURN_IF_ERROR(call.Stage("trace", 0.2, 0.9)).
  absl::Status Stage(std::string_view stage, double lo, double hi) {
    if (Cancelled())
      return absl::CancelledError(std::string("cancelled before ") + std::string(stage));
    operation_.BeginStage(stage, lo, hi);
    return absl::OkStatus();
  }
  // Progress inside the current stage, from the handler itself (e.g. chunks written).
  void Report(double fraction_of_stage) const {
    operation_.control().Report(fraction_of_stage, "");
  }

  // Bytes a streaming handler wrote (unary responses are measured by Serve).
  void AddBytesOut(size_t bytes) { bytes_out_.fetch_add(bytes, std::memory_order_relaxed); }
  size_t bytes_out() const { return bytes_out_.load(std::memory_order_relaxed); }

  const std::string& request_id() const { return operation_.id(); }

 private:
  Operation& operation_;
  std::atomic<size_t> bytes_out_{0};
};

// Null-safe forms for handlers that may also run outside Serve (e.g. from Interact's live
// objects), where nobody watches and only the caller's own checks cancel.
inline absl::Status Stage(Call* call, std::string_view stage, double lo, double hi) {
  return call ? call->Stage(stage, lo, hi) : absl::OkStatus();
}
inline const OperationControl* ControlOf(const Call* call) {
  return call ? call->control() : nullptr;
}

}  // namespace clearflow::server
