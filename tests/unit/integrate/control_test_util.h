// Helpers for the cancellation / progress tests of integrate and surface: a velocity source
// that counts its samples (to bound the work done after a cancellation without timing
// anything) and an OperationControl whose sink records every report and can cancel after N.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "common/integrate/velocity_source.h"
#include "common/status/operation_control.h"

namespace clearflow::testing {

// Forwards to a steady source through the virtual interface (so the tracers take their
// generic path) and counts Sample calls.
class CountingSource final : public integrate::VelocitySource {
 public:
  explicit CountingSource(const integrate::SteadyVelocitySource& inner) : inner_(inner) {}
  field::SampleOutcome Sample(const math::Vec3& p, double t, math::Vec3* v) const override {
    samples_.fetch_add(1, std::memory_order_relaxed);
    return inner_.Sample(p, t, v);
  }
  const field::UniformGrid& Grid() const override { return inner_.Grid(); }
  const std::vector<uint8_t>& ValidMask() const override { return inner_.ValidMask(); }
  double StartTime() const override { return inner_.StartTime(); }
  double EndTime() const override { return inner_.EndTime(); }
  int64_t Samples() const { return samples_.load(); }

 private:
  const integrate::SteadyVelocitySource& inner_;
  mutable std::atomic<int64_t> samples_{0};
};

// Records (fraction, stage) reports; after `cancel_after` reports (0 = never) it cancels
// the control and remembers the source's sample count at that moment.
class RecordingControl {
 public:
  explicit RecordingControl(int cancel_after = 0, const CountingSource* source = nullptr)
      : control_(nullptr, [this](double f, std::string_view stage) { Record(f, stage); }),
        cancel_after_(cancel_after),
        source_(source) {}

  const OperationControl* get() const { return &control_; }
  std::vector<double> Fractions() const {
    std::lock_guard<std::mutex> lock(mu_);
    return fractions_;
  }
  std::vector<std::string> Stages() const {
    std::lock_guard<std::mutex> lock(mu_);
    return stages_;
  }
  int64_t SamplesAtCancel() const { return samples_at_cancel_; }

 private:
  void Record(double f, std::string_view stage) {
    std::lock_guard<std::mutex> lock(mu_);
    fractions_.push_back(f);
    stages_.emplace_back(stage);
    if (cancel_after_ > 0 && int(fractions_.size()) == cancel_after_) {
      if (source_ != nullptr) samples_at_cancel_ = source_->Samples();
      control_.Cancel();
    }
  }

  OperationControl control_;
  int cancel_after_;
  const CountingSource* source_;
  mutable std::mutex mu_;
  std::vector<double> fractions_;
  std::vector<std::string> stages_;
  int64_t samples_at_cancel_ = -1;
};

// True when the fractions never decrease and the last one is 1.
inline bool NonDecreasingToOne(const std::vector<double>& f) {
  if (f.empty() || f.back() != 1.0) return false;
  for (size_t i = 1; i < f.size(); ++i)
    if (f[i] < f[i - 1]) return false;
  return true;
}

}  // namespace clearflow::testing
