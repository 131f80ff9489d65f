// Threads per run (app/threads.hpp): the default is the cores this process may use over the
// jobs, OMP_NUM_THREADS and --threads set it, and more threads than cores is warned about.

#include <gtest/gtest.h>
#include <sched.h>

#include <cstdlib>
#include <string>

#include "app/threads.hpp"

namespace spa::app {
namespace {

int cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  sched_getaffinity(0, sizeof set, &set);
  return CPU_COUNT(&set);
}

// OMP_NUM_THREADS as the test needs it, restored after.
struct Env {
  std::string saved;
  bool had;
  explicit Env(const char* value) : had(std::getenv("OMP_NUM_THREADS") != nullptr) {
    if (had) saved = std::getenv("OMP_NUM_THREADS");
    value ? setenv("OMP_NUM_THREADS", value, 1) : unsetenv("OMP_NUM_THREADS");
  }
  ~Env() { had ? setenv("OMP_NUM_THREADS", saved.c_str(), 1) : unsetenv("OMP_NUM_THREADS"); }
};

TEST(Threads, TheDefaultIsTheCoresOverTheJobs) {
  const Env none(nullptr);
  EXPECT_EQ(choose_threads(1).per_run, cores());
  EXPECT_EQ(choose_threads(cores()).per_run, 1);
  EXPECT_EQ(choose_threads(2 * cores()).per_run, 1) << "at least one";
  const ThreadChoice c = choose_threads(1);
  EXPECT_FALSE(c.from_env);
  EXPECT_EQ(c.cores, cores());
  EXPECT_NE(threads_line(c).find("threads: " + std::to_string(cores()) + " per run x 1 job(s) on " + std::to_string(cores()) +
                                 " core(s) (the default: cores / jobs"),
            std::string::npos) << threads_line(c);
  EXPECT_EQ(threads_warning(choose_threads(cores())).find("OpenMP's barriers"), std::string::npos);
}

TEST(Threads, OmpNumThreadsSetsThePerRunCountAndTooManyAreWarnedAbout) {
  const Env four("4");
  const ThreadChoice c = choose_threads(2);
  EXPECT_EQ(c.per_run, 4);
  EXPECT_TRUE(c.from_env);
  if (8 > cores())
    EXPECT_NE(threads_warning(c).find("warning: 8 threads (4 per run x 2 jobs) on " + std::to_string(cores()) + " cores"),
              std::string::npos) << threads_warning(c);
  EXPECT_EQ(choose_threads(2, 1).per_run, 1) << "--threads wins";
}

}  // namespace
}  // namespace spa::app
