// One handle that every long operation takes from its caller: whether to stop, and where to say
// how far it has come (like OpenVDB's interrupter, which readers adapt to it). Thread-safe and
// cheap: workers call check() in their loops, from any thread.
#pragma once

#include <atomic>
#include <functional>
#include <memory>

#include "ridges/error.hpp"

namespace ridges {

// Thrown by RunControl::check() once the run has been cancelled.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

class RunControl {
 public:
  // Called with a stage name and the fraction (0..1) of the whole run, possibly from several
  // threads at once: it must be thread-safe and cheap.
  using Progress = std::function<void(const char* stage, double fraction)>;

  RunControl() = default;  // never cancelled, reports nowhere
  RunControl(const std::atomic<bool>* cancel, Progress progress)
      : cancel_(cancel),
        progress_(progress ? std::make_shared<const Progress>(std::move(progress)) : nullptr) {}

  bool cancelled() const { return cancel_ && cancel_->load(std::memory_order_relaxed); }
  void check() const {
    if (cancelled()) throw Cancelled();
  }
  // `fraction` (0..1) of this control's part of the run.
  void report(const char* stage, double fraction) const {
    if (progress_) (*progress_)(stage, begin_ + (end_ - begin_) * fraction);
  }
  // The part [begin, end] of this control's span: same cancel flag, fractions rescaled.
  RunControl part(double begin, double end) const {
    RunControl c = *this;
    c.begin_ = begin_ + (end_ - begin_) * begin;
    c.end_ = begin_ + (end_ - begin_) * end;
    return c;
  }

 private:
  const std::atomic<bool>* cancel_ = nullptr;
  std::shared_ptr<const Progress> progress_;
  double begin_ = 0, end_ = 1;
};

}  // namespace ridges
