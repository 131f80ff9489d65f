#pragma once
// How many OpenMP threads each run gets. OpenMP's own default is every hardware thread of
// the machine, and every process takes it: two runs side by side on 2 cores then hold 4
// threads whose barriers spin against each other, and each runs 4-10x slower (measured,
// issue 28's note). So the default here is the cores this process may use (its affinity:
// taskset, a Slurm allocation) over the runs it runs side by side, at least 1; OMP_NUM_THREADS,
// or `run --threads`, sets the threads of one run instead.

#include <string>

namespace spa::app {

struct ThreadChoice {
  int per_run = 1;
  int jobs = 1;
  int cores = 1;          // CPUs this process may run on
  bool from_env = false;  // OMP_NUM_THREADS (or --threads) chose per_run
  double load = 0.0;      // the machine's 1-minute load average before this started
};

// The choice for `jobs` runs side by side; `explicit_threads` > 0 (run --threads) wins.
ThreadChoice choose_threads(int jobs, int explicit_threads = 0);

// "threads: 1 per run x 2 jobs on 2 cores (the default: cores / jobs; OMP_NUM_THREADS sets it)"
std::string threads_line(const ThreadChoice& c);
// "" or warnings (each a line): more threads than cores, or a machine already busy.
std::string threads_warning(const ThreadChoice& c);

}  // namespace spa::app
