#include "app/threads.hpp"

#include <sched.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace spa::app {

namespace {

int affinity_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return std::max(1, CPU_COUNT(&set));
}

double load_average() {
  std::ifstream in("/proc/loadavg");
  double load = 0.0;
  in >> load;
  return load;
}

}  // namespace

ThreadChoice choose_threads(int jobs, int explicit_threads) {
  ThreadChoice c;
  c.jobs = std::max(1, jobs);
  c.cores = affinity_cores();
  c.load = load_average();
  const char* env = std::getenv("OMP_NUM_THREADS");
  const int from_env = env ? std::atoi(env) : 0;
  c.from_env = explicit_threads > 0 || from_env > 0;
  c.per_run = explicit_threads > 0 ? explicit_threads : from_env > 0 ? from_env : std::max(1, c.cores / c.jobs);
  return c;
}

std::string threads_line(const ThreadChoice& c) {
  char line[200];
  std::snprintf(line, sizeof line, "threads: %d per run x %d job(s) on %d core(s) (%s)", c.per_run, c.jobs, c.cores,
                c.from_env ? "as OMP_NUM_THREADS or --threads set" : "the default: cores / jobs; OMP_NUM_THREADS sets it");
  return line;
}

std::string threads_warning(const ThreadChoice& c) {
  std::string out;
  char line[300];
  if (c.per_run * c.jobs > c.cores) {
    std::snprintf(line, sizeof line,
                  "warning: %d threads (%d per run x %d jobs) on %d cores: OpenMP's barriers spin against each other and "
                  "every run slows several-fold; set OMP_NUM_THREADS=%d or fewer --jobs\n",
                  c.per_run * c.jobs, c.per_run, c.jobs, c.cores, std::max(1, c.cores / c.jobs));
    out += line;
  }
  // Other processes' threads share the cores the same way; the load average says they were there.
  if (c.load >= 1.0 && c.load + c.per_run * c.jobs > c.cores + 0.5) {
    std::snprintf(line, sizeof line,
                  "warning: the load average was %.1f on %d cores before this started: other work shares the cores, and "
                  "its threads and these slow each other; run concurrent studies with OMP_NUM_THREADS=1 each\n",
                  c.load, c.cores);
    out += line;
  }
  return out;
}

}  // namespace spa::app
