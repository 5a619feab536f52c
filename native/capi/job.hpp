// A background extraction behind the C ABI: runs run_extraction on its own native thread (never
// the caller's), publishes progress, honours cancellation, keeps the result until freed.
#pragma once

#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "ridges/run/extraction_run.hpp"

namespace ridges::capi {

enum class JobState { Running = 0, Done = 1, Failed = 2, Cancelled = 3 };

class Job {
 public:
  explicit Job(RunRequest request);
  ~Job();  // cancels and joins
  Job(const Job&) = delete;
  Job& operator=(const Job&) = delete;

  JobState state() const { return state_.load(std::memory_order_acquire); }
  void progress(double& fraction, std::string& stage) const;
  void cancel() { cancel_.store(true); }
  JobState wait();
  // Valid once state() is not Running.
  const std::string& error() const { return error_; }
  const RunResult* result() const { return result_ ? &*result_ : nullptr; }

 private:
  void run(RunRequest request);

  std::atomic<bool> cancel_{false};
  RunControl control_;  // cancel_ and the progress below
  std::atomic<JobState> state_{JobState::Running};
  mutable std::mutex progress_mutex_;
  std::mutex join_mutex_;  // wait() may be called from several threads
  double fraction_ = 0;
  std::string stage_ = "queued";
  std::string error_;
  std::optional<RunResult> result_;
  std::thread thread_;  // last: started after every other member exists
};

}  // namespace ridges::capi
