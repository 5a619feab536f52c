// Cooperative cancellation: long loops call check_cancel, which throws ridges::Cancelled.
#pragma once

#include <atomic>

#include "ridges/error.hpp"

namespace ridges {

class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

inline void check_cancel(const std::atomic<bool>* cancel) {
  if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
}

}  // namespace ridges
