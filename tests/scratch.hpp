#pragma once
// A scratch folder for one test process: unique per process (ctest runs a binary's tests
// side by side), created on first use and removed with everything in it when the process
// ends, so a test that writes files leaves nothing behind.

#include <unistd.h>

#include <filesystem>
#include <string>

namespace spa::testing {

class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix)
      : path_(std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace spa::testing
