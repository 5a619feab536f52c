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

// What every front end says for a std::bad_alloc (the CLI, the C ABI's calls and its jobs).
inline constexpr const char* kOutOfMemoryMessage =
    "out of memory: the input or the options ask for more memory than this machine has";

}  // namespace ridges
