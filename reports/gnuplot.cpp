#include "gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <deque>
#include <fstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace spa::reports {
namespace {

// Enough of the log to show gnuplot's error and the script line it points at.
constexpr std::size_t kLogTailLines = 8;

std::string log_tail(const std::string& log_path) {
  std::ifstream in(log_path);
  std::deque<std::string> tail;
  for (std::string line; std::getline(in, line);) {
    tail.push_back(line);
    if (tail.size() > kLogTailLines) tail.pop_front();
  }
  std::string out;
  for (const std::string& line : tail) out += "\n  " + line;
  return out.empty() ? " (log is empty)" : out;
}

// Frees the spawn file actions on every way out of run_gnuplot.
struct FileActions {
  posix_spawn_file_actions_t actions;
  FileActions() { posix_spawn_file_actions_init(&actions); }
  ~FileActions() { posix_spawn_file_actions_destroy(&actions); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
};

}  // namespace

void run_gnuplot(const std::string& script_path) {
  const std::string log_path = script_path + ".log";
  FileActions fa;
  if (posix_spawn_file_actions_addopen(&fa.actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                       0644) != 0 ||
      posix_spawn_file_actions_adddup2(&fa.actions, STDOUT_FILENO, STDERR_FILENO) != 0)
    throw std::runtime_error("gnuplot " + script_path + ": cannot set up the log " + log_path);

  std::string program = "gnuplot";
  std::string script = script_path;
  std::vector<char*> argv = {program.data(), script.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, argv[0], &fa.actions, nullptr, argv.data(), environ);
  if (spawned == ENOENT) throw std::runtime_error("gnuplot not found: install gnuplot-nox (scripts/install-deps.sh)");
  if (spawned != 0)
    throw std::runtime_error("gnuplot " + script_path + ": cannot start gnuplot: " + std::strerror(spawned));

  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw std::runtime_error("gnuplot " + script_path + ": waiting for gnuplot failed: " + std::strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  const std::string how = WIFEXITED(status) ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                            : "was killed by signal " + std::to_string(WTERMSIG(status));
  throw std::runtime_error("gnuplot " + script_path + " " + how + "; last lines of " + log_path + ":" +
                           log_tail(log_path));
}

}  // namespace spa::reports
