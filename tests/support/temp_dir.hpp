// A directory of its own for one test, removed with it. ctest runs the tests of one binary as
// parallel processes: a fixed name in the shared temporary directory lets one test read the file
// another test just wrote (CI saw the noisy scan's noise measured on the clean scan).
#pragma once

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>

namespace ridges::test {

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    static std::atomic<int> count{0};
    path = std::filesystem::temp_directory_path() /
           ("ridges-test-" + std::to_string(::getpid()) + "-" + std::to_string(count++));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path / name).string(); }
};

}  // namespace ridges::test
