#pragma once
// An exclusive advisory lock (flock) on a lock file, held while the object lives: one
// writer per cached bed, one process per run folder. The file holds the holder's pid and
// host, so whoever cannot take the lock can say who has it. flock conflicts between any
// two open() calls, so it also keeps apart the worker threads of one process.

#include <functional>
#include <optional>
#include <string>

namespace spa::io {

class FileLock {
 public:
  // The lock, or nullopt when another holder has it. Throws std::runtime_error naming
  // the path when the lock file cannot be created.
  static std::optional<FileLock> try_lock(const std::string& path);
  // Waits for the lock, asking `give_up` every 0.1 s; nullopt when it said yes.
  static std::optional<FileLock> wait(const std::string& path, const std::function<bool()>& give_up);
  // "pid 1234 on node7" as the holder wrote it ("" when unknown).
  static std::string holder(const std::string& path);

  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&&) = delete;
  FileLock(const FileLock&) = delete;
  ~FileLock();

 private:
  explicit FileLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace spa::io
