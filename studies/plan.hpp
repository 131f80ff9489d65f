#pragma once
// The matrix before it runs (`spa-validate plan`): every run `all` would start, in the
// order it would start them (matrix_runs is the one list of `all`, `plan` and `status`),
// with its size, its cost, an estimate of its wall time, and how far its folder in --out is.
//
// Wall time of a run on T threads: particle-steps / (R · S(T)), with R the coupled rate of
// one thread and S(T) = 1 / (f + (1 − f) / T) Amdahl's speed-up for the serial share f of a
// coupled step. R is measured on the complete one-thread runs already in --out when there
// are any (their wall time includes the pour, so R does too), else kDefaultRate.

#include <map>
#include <string>
#include <vector>

#include "analysis/run_record.hpp"
#include "runner.hpp"

namespace spa::studies {

// particle-steps/s on one thread: the 40 complete runs of the three-seed nightly at
// 9b8f757 (issue 30's force pass), two side by side on 2 cores, 21,600 to 600 particles,
// measured 2.69e7 together, pours included (`plan --out` of that folder); the 16 runs at
// 103231e, before it, 0.88e7–1.27e7.
inline constexpr double kDefaultRate = 2.7e7;
// The serial share f of a coupled step, from its measured speed-up S₂ on 2 threads,
// f = 2/S₂ − 1: the 270,000-particle bench bed (the paper preset's m = 1 size, 7 mm gas
// grid) gave S₂ = 1.87 (median of three interleaved 1/2-thread pairs, 0130265), so
// f = 0.07; the 30,000 bed gave 1.77 (f = 0.13). Before the gas phase ran in parallel the
// estimate was its one-thread share, 16%.
inline constexpr double kSerialShare = 0.07;

double amdahl_speedup(int threads);

// A run's resident memory, bytes: 32 MiB + 1 KiB a particle. Measured here (VmHWM of
// `spa-validate run`, one thread): 26.5 MB fluidizing 2,400 particles, 45.9 MB fluidizing
// 21,600, 80.7 MB pouring 270,000 (the nightly's Group D m = 3 and 1, the paper's m = 1):
// about 25 MB of code, libraries and grids, and under 1 kB a particle.
double memory_estimate_bytes(std::int64_t particles);

struct PlannedRun {
  RunOutline outline;
  double particle_steps = 0.0;  // particles × DEM steps of the fluidization
  double wall_estimate_s = 0.0; // estimated, on the plan's threads, from scratch
  double wall_s = 0.0;          // measured (meta.json) when complete; 0 otherwise
  double memory_bytes = 0.0;    // estimated resident memory (memory_estimate_bytes)
};

struct MatrixPlan {
  std::vector<PlannedRun> runs;
  int threads = 1;             // per run
  int jobs = 1;                // runs at a time
  double rate = kDefaultRate;  // R, particle-steps/s on one thread
  int rate_runs = 0;           // complete one-thread runs R was measured on (0: kDefaultRate)
  double wall_left_s = 0.0;    // the estimates of every run not complete, one after another
  // With `jobs` runs at a time: the work over the jobs, or the longest run left where that
  // is longer (a lower bound: the order can leave a job idle at the end).
  double wall_left_jobs_s = 0.0;
};

MatrixPlan plan_matrix(const MatrixRequest& request, int threads, int jobs = 1);

// The matrix a results folder holds, as `all` recorded it in study.json (preset, seeds,
// sets, models, controls, scenarios, magnifications), with its out_dir the folder: the runs
// `status` and the report look for. A record without scenarios or magnifications (written
// before they were recorded) takes the preset's [study] lists.
MatrixRequest matrix_of_study(const std::string& dir, const analysis::StudyRecord& record);

// Every run finished: complete, or a control arm that failed (the matrix records a control
// the solver cannot integrate as that control's result and goes on; SPA's failure is not).
bool all_finished(const MatrixPlan& plan);

// A run's state for a person: "partial (0.12 / 0.4 s)", "failed (a control: its result):
// DEM blow-up …", "complete", … (the plan's table and the report's status both say it so).
std::string state_text(const RunOutline& outline);

// One line per run and a total, for a person; and the same as JSON.
// notes: per run path (RunId::path), text to show after its state (a scheduler's view).
std::string plan_table(const MatrixPlan& plan, const std::map<std::string, std::string>& notes = {});
std::string plan_json(const MatrixPlan& plan);

}  // namespace spa::studies
