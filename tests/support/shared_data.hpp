// Where the workplace's real data is (../shared/data, or $RIDGES_SHARED_DATA); empty when it is
// not there (a user's clone has none: the tests that need it skip).
#pragma once

#include <cstdlib>
#include <filesystem>

namespace ridges::test {

inline std::filesystem::path shared_data() {
  namespace fs = std::filesystem;
  for (const char* p : {"../shared/data", "../../shared/data", "../../../shared/data"})
    if (fs::exists(fs::path(p) / "README.md")) return fs::path(p);
  if (const char* env = std::getenv("RIDGES_SHARED_DATA")) return env;
  return {};
}

}  // namespace ridges::test
