// The one exception type of the C++ API: every bad input is reported as a ridges::Error with a
// message meant for the user. The C ABI turns it into an error string; nothing else escapes.
#pragma once

#include <stdexcept>
#include <string>

namespace ridges {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace ridges
