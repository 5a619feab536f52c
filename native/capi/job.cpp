#include "job.hpp"

#include <new>

namespace ridges::capi {

Job::Job(RunRequest request)
    : control_(&cancel_, [this](const char* stage, double fraction) {
        std::lock_guard<std::mutex> lock(progress_mutex_);
        // Workers report out of order; the bar never moves back.
        if (fraction >= fraction_) {
          fraction_ = fraction;
          stage_ = stage;
        }
      }) {
  thread_ = std::thread([this, r = std::move(request)]() mutable { run(std::move(r)); });
}

Job::~Job() {
  cancel();
  wait();
}

void Job::run(RunRequest request) {
  JobState end = JobState::Failed;
  try {
    result_ = run_extraction(request, control_);
    end = JobState::Done;
  } catch (const Cancelled&) {
    error_ = "cancelled";
    end = JobState::Cancelled;
  } catch (const std::bad_alloc&) {
    error_ = kOutOfMemoryMessage;
  } catch (const std::exception& e) {
    error_ = e.what();
  } catch (...) {
    error_ = "unknown error";
  }
  // A cancel that arrives after the last check still counts as done: the result is complete.
  state_.store(end, std::memory_order_release);
}

void Job::progress(double& fraction, std::string& stage) const {
  std::lock_guard<std::mutex> lock(progress_mutex_);
  fraction = fraction_;
  stage = stage_;
}

JobState Job::wait() {
  std::lock_guard<std::mutex> lock(join_mutex_);
  if (thread_.joinable()) thread_.join();
  return state();
}

}  // namespace ridges::capi
