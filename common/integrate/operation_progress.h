// OperationProgress: the cancellation flag and progress counter that the threads of one
// integral-curve or integral-surface computation share, on top of an OperationControl.
// Threads poll Cancelled() at a cheap granularity (a seed chunk, a front, a particle batch);
// once one thread sees the cancellation every thread sees it through the shared flag, so a
// parallel loop winds down without exceptions or early exits from its region.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>

#include "common/status/operation_control.h"

namespace clearflow::integrate {

class OperationProgress {
 public:
  // Reports closer together than this are dropped (1 always goes out): a computation over
  // millions of seeds would otherwise call the sink millions of times.
  static constexpr double kMinIncrement = 1e-3;

  // `total_work` > 0 is the unit count that AddWork() divides by (seeds, particles, ...).
  OperationProgress(const OperationControl* control, std::string_view stage,
                    int64_t total_work = 1)
      : control_(control), stage_(stage), total_(std::max<int64_t>(1, total_work)) {}
  OperationProgress(const OperationProgress&) = delete;
  OperationProgress& operator=(const OperationProgress&) = delete;

  // True once the operation is cancelled; thread-safe, latched, one relaxed load when there
  // is no control.
  bool Cancelled() {
    if (cancelled_.load(std::memory_order_relaxed)) return true;
    if (IsCancelled(control_)) {
      cancelled_.store(true, std::memory_order_relaxed);
      return true;
    }
    return false;
  }
  // The latched flag only, without polling the control.
  bool WasCancelled() const { return cancelled_.load(std::memory_order_relaxed); }

  // Reports `fraction` unless an equal or larger one went out already. The lock keeps the
  // reports of concurrent threads in increasing order, as OperationControl promises the sink.
  void Report(double fraction) {
    if (control_ == nullptr) return;
    fraction = std::clamp(fraction, 0.0, 1.0);
    std::lock_guard<std::mutex> lock(mu_);
    if (!(fraction > last_)) return;
    if (fraction < 1.0 && fraction < last_ + kMinIncrement) return;
    last_ = fraction;
    ReportProgress(control_, fraction, stage_);
  }

  // `units` more of total_work are done; reports done / total_work.
  void AddWork(int64_t units) {
    if (control_ == nullptr || units == 0) return;
    const int64_t done = done_.fetch_add(units, std::memory_order_relaxed) + units;
    Report(double(done) / double(total_));
  }

  const OperationControl* control() const { return control_; }
  const std::string& stage() const { return stage_; }

 private:
  const OperationControl* control_;
  std::string stage_;
  int64_t total_;
  std::atomic<int64_t> done_{0};
  std::atomic<bool> cancelled_{false};
  std::mutex mu_;
  double last_ = -1.0;
};

}  // namespace clearflow::integrate
