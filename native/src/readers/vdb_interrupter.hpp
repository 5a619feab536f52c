// OpenVDB's long operations ask an interrupter; this one answers from a RunControl, so cancel
// and progress reach them like every other stage. An interrupted operation returns a partial
// grid: callers check the control right after (RunControl::check throws).
#pragma once

#include <openvdb/util/NullInterrupter.h>

#include <string>

#include "ridges/run_control.hpp"

namespace ridges {

class VdbInterrupter : public openvdb::util::NullInterrupter {
 public:
  VdbInterrupter(const RunControl& control, const char* stage) : control_(control), stage_(stage) {}
  bool wasInterrupted(int percent = -1) override {
    if (percent >= 0) control_.report(stage_, 0.01 * percent);
    return control_.cancelled();
  }

 private:
  const RunControl& control_;
  const char* stage_;
};

}  // namespace ridges
