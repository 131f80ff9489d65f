#pragma once
// The matrix on a Slurm cluster (`spa-validate submit --engine slurm`): no scheduler of our
// own, only Slurm's job arrays over the runs of the plan (studies/plan.hpp) that are not
// complete, and one report job after them.
//
// - One array per cost class, the runs of one m whose time limits round up to the same
//   power of two hours: the tasks of an array share -c, --time and --mem, so a 30-min
//   task does not wait with a 24-h one's limit. An m = 1 run costs m² = 9 and 36 times an
//   m = 3 and m = 6 run: the m = 1 classes get cpus_per_task threads, m > 1 cpus_per_task
//   / m² (rounded, at least 1). cpus_per_task is capped at the partition's largest node
//   (sinfo), where a task asking for more would stay PENDING for ever; given explicitly,
//   such a value is refused.
// - Task k of an array runs line k + 1 of its .runs file: one `spa-validate run` command,
//   the run exactly as `all` would start it (same inputs, same input hash, same folder).
// - --mem: twice the largest estimate of the class (studies::memory_estimate_bytes), in
//   steps of 64 MB, at most the largest node's memory.
// - --time: the class's longest estimate on its threads × time_factor + 10 min (the pour
//   and the start-up are in the rate, but a node may be slower than the one measured), at
//   most max_time_s: a run that needs longer continues in requeued segments.
//   Near the limit (--signal=B:TERM@signal_margin_s) the batch shell forwards SIGTERM to
//   the run, which checkpoints and exits 130; the script then requeues its own task, and
//   the next segment resumes bitwise. Submitting again submits only the runs still not
//   complete: the input hash does the rest.
// - The report job waits with afterany on every array: afterok never fires once a task
//   has failed, even after the task is requeued and succeeds; a run still missing then
//   shows as NOT-RUN in the report, and `spa-validate status` says why.

#include <map>
#include <string>
#include <vector>

#include "studies/plan.hpp"

namespace spa::app {

// The partition's largest node, as `sinfo -h -N -o '%c %m'` lists its nodes (CPUs and
// memory in MB, a line each); 0: not known, nothing capped or checked.
struct SlurmNodes {
  int cpus = 0;
  double memory_mb = 0.0;
};
SlurmNodes parse_sinfo(const std::string& sinfo_output);

struct SlurmOptions {
  std::string partition, account;  // "" = the cluster's default
  int cpus_per_task = 16;          // threads of an m = 1 run
  bool cpus_given = false;         // cpus_per_task was asked for: refused, not capped, where no node has them
  SlurmNodes nodes;
  double time_factor = 1.5;        // --time over the longest estimate of the class
  double max_time_s = 24 * 3600.0; // --time at most this: a longer run goes in segments
  int signal_margin_s = 300;       // SIGTERM this long before the time limit
  std::string executable;          // spa-validate, as an absolute path the nodes can run
  std::string preset;              // the preset name or file the matrix was asked with
  // The site's own lines: sbatch options written as #SBATCH lines of every script
  // ("--qos=long"; each must start with '-'), and shell lines run before the command in
  // every script ("module load gcc/12"), after the #SBATCH block, where sbatch stops
  // reading options.
  std::vector<std::string> sbatch_lines, setup;
  std::string junit;               // the report job's --junit file ("" = none)
};

// Throws ParameterError for an sbatch line that is not an option or a line with a newline.
void check_site_lines(const SlurmOptions& options);

struct SlurmArray {
  std::string name;                 // "m1_1h", "m3_1h", "m3_4h": m and the class's hours
  int cpus = 1, tasks = 0;
  double time_limit_s = 0.0;
  double memory_mb = 0.0;           // --mem
  std::string script, runs;         // the batch script and its task list
  std::string script_file, runs_file;  // where they go: OUT/slurm/<name>.sbatch, .runs
};

struct SlurmSubmission {
  std::vector<SlurmArray> arrays;  // only classes with a run to do
  std::string report_script, report_file;
  int complete = 0;                // runs of the plan already complete (not submitted)
  std::vector<std::string> notes;  // what was capped, and why, for the user
};

SlurmSubmission slurm_submission(const studies::MatrixRequest& request, const SlurmOptions& options);

// What Slurm says of the jobs `submit` recorded in OUT/slurm/jobs: run path (RunId::path)
// -> "JOB_TASK STATE" or, pending, "JOB_TASK PENDING (REASON)", and "report" -> the report
// job's; squeue_output is `squeue -h -r -o '%i %T %r'` (one line per array task), a job
// missing there is "not in the queue" (ended, or never submitted).
std::map<std::string, std::string> slurm_states(const std::string& out_dir, const std::string& squeue_output);

// "02:30:00" (Slurm's --time), rounded up to the minute.
std::string slurm_time(double seconds);

// A word for a POSIX shell: as is when it is plain, else in single quotes.
std::string shell_quote(const std::string& word);

}  // namespace spa::app
