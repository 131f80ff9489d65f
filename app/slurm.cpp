#include "slurm.hpp"

#include "solver/params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace spa::app {

namespace {

namespace fs = std::filesystem;

// Start-up and pour on top of the estimate, s.
constexpr double kTimeAllowance = 600.0;
// A requeued segment checkpoints this often, s: little work is lost at a limit.
constexpr int kCheckpointEvery = 300;

// `spa-validate run …` for one run of the matrix, every input spelled out so that the run
// has the inputs (and so the input hash and folder) `all` would give it.
std::string run_command(const studies::RunRequest& q, const std::string& executable) {
  std::vector<std::string> words = {executable, "run", fs::absolute(q.scenario_file).string(), "--m", std::to_string(q.spa.m),
                                    "--seed", std::to_string(q.seed), "--out", fs::absolute(q.out_dir).string()};
  if (q.spa.mode == SpaMode::naive) words.push_back("--naive");
  if (q.spa.rotation == RotationFrom::representative) words.insert(words.end(), {"--rotation", "representative"});
  if (!q.preset_file.empty()) words.insert(words.end(), {"--preset", fs::absolute(q.preset_file).string()});
  for (const std::string& s : q.sets) words.insert(words.end(), {"--set", s});
  char interval[32];
  std::snprintf(interval, sizeof interval, "%.17g", q.output_interval);
  words.insert(words.end(), {"--output-interval", interval, "--grid-m", std::to_string(q.largest_m), "--checkpoint-every",
                             std::to_string(kCheckpointEvery), "--progress-every", "60"});
  std::string line;
  for (const std::string& w : words) {
    if (!line.empty()) line += ' ';
    line += shell_quote(w);
  }
  return line;
}

// The #SBATCH block: ours, then the site's lines, which sbatch reads last, so that a site's
// --mem or --time overrides ours.
std::string header(const std::string& name, const SlurmOptions& o, const fs::path& log, const std::string& own) {
  std::ostringstream s;
  s << "#!/bin/bash\n# Written by `spa-validate submit`; submit again rather than edit (app/slurm.hpp).\n"
    << "#SBATCH --job-name=spa-" << name << "\n#SBATCH --output=" << log.string() << "\n#SBATCH --open-mode=append\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.account.empty()) s << "#SBATCH --account=" << o.account << "\n";
  s << own;
  for (const std::string& line : o.sbatch_lines) s << "#SBATCH " << line << "\n";
  return s.str();
}

// The site's setup lines, after the script's last #SBATCH line.
std::string setup_block(const SlurmOptions& o) {
  std::string s;
  for (const std::string& line : o.setup) s += line + "\n";
  return s;
}

// The task: its line of the .runs file, run in the background so that the shell can pass
// on Slurm's SIGTERM; a run stopped that way (exit 130, checkpoint written) is requeued.
std::string array_script(const SlurmArray& a, const SlurmOptions& o, const fs::path& slurm_dir) {
  std::ostringstream own, s;
  own << "#SBATCH --array=0-" << a.tasks - 1 << "\n#SBATCH --cpus-per-task=" << a.cpus << "\n#SBATCH --time="
      << slurm_time(a.time_limit_s) << "\n#SBATCH --mem=" << a.memory_mb << "M\n#SBATCH --signal=B:TERM@" << o.signal_margin_s
      << "\n#SBATCH --requeue\n";
  s << header(a.name, o, slurm_dir / (a.name + "_%a.log"), own.str()) << setup_block(o)
    << "set -u\nexport OMP_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n"
    << "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " << shell_quote(a.runs_file) << ")\n"
    << "eval \"set -- $line\"\n"
    << "\"$@\" &\nrun=$!\ntrap 'kill -TERM \"$run\" 2>/dev/null' TERM\n"
    << "# wait returns early when the trap fires: wait until the run itself has ended.\n"
    << "while :; do wait \"$run\"; rc=$?; kill -0 \"$run\" 2>/dev/null || break; done\n"
    << "if [ \"$rc\" -eq 130 ]; then\n"
    << "  echo \"time limit: checkpoint written, requeueing ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\n"
    << "  scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\nfi\nexit \"$rc\"\n";
  return s.str();
}

}  // namespace

std::map<std::string, std::string> slurm_states(const std::string& out_dir, const std::string& squeue_output) {
  const fs::path slurm_dir = fs::path(out_dir) / "slurm";
  std::map<std::string, std::string> job_state;  // "15_0" or "16" -> "RUNNING"
  std::istringstream queue(squeue_output);
  for (std::string line; std::getline(queue, line);) {
    std::istringstream words(line);
    std::string id, state, reason;
    if (!(words >> id >> state)) continue;
    std::getline(words >> std::ws, reason);
    job_state[id] = state == "PENDING" && !reason.empty() && reason != "None" ? state + " (" + reason + ")" : state;
  }
  std::map<std::string, std::string> states;
  std::ifstream jobs(slurm_dir / "jobs");
  for (std::string name, id; jobs >> name >> id;) {
    auto state_of = [&](const std::string& job) {
      const auto it = job_state.find(job);
      return job + " " + (it == job_state.end() ? std::string("not in the queue") : it->second);
    };
    if (name == "report") {
      states["report"] = state_of(id);
      continue;
    }
    std::ifstream runs(slurm_dir / (name + ".runs"));
    int task = 0;
    for (std::string line; std::getline(runs, line); ++task) {
      const std::size_t at = line.rfind("  # ");
      if (at != std::string::npos) states[line.substr(at + 4)] = state_of(id + "_" + std::to_string(task));
    }
  }
  return states;
}

std::string shell_quote(const std::string& w) {
  const bool plain = !w.empty() && std::all_of(w.begin(), w.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("_-./=:,+@%").find(c) != std::string_view::npos;
  });
  if (plain) return w;
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string slurm_time(double seconds) {
  const long minutes = std::max(1L, static_cast<long>(std::ceil(seconds / 60.0)));
  char text[32];
  std::snprintf(text, sizeof text, "%02ld:%02ld:00", minutes / 60, minutes % 60);
  return text;
}

void check_site_lines(const SlurmOptions& o) {
  for (const std::string& line : o.sbatch_lines)
    if (line.empty() || line[0] != '-' || line.find('\n') != std::string::npos)
      throw ParameterError("--sbatch-line '" + line + "': give one sbatch option, such as --qos=long (it becomes #SBATCH --qos=long)");
  for (const std::string& line : o.setup)
    if (line.find('\n') != std::string::npos) throw ParameterError("--setup: one shell line each, without a newline");
}

SlurmNodes parse_sinfo(const std::string& sinfo_output) {
  SlurmNodes largest;
  std::istringstream lines(sinfo_output);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    int cpus = 0;
    double memory_mb = 0.0;
    if (!(words >> cpus >> memory_mb)) continue;
    largest.cpus = std::max(largest.cpus, cpus);
    largest.memory_mb = std::max(largest.memory_mb, memory_mb);
  }
  return largest;
}

namespace {

// Threads of an m = 1 task: cpus_per_task, capped at the largest node's CPUs (said in a
// note), or refused where it was asked for.
int m1_cpus(const SlurmOptions& o, std::vector<std::string>& notes) {
  if (o.nodes.cpus <= 0 || o.cpus_per_task <= o.nodes.cpus) return o.cpus_per_task;
  const std::string node = "the largest node of " + (o.partition.empty() ? std::string("the default partition") : "partition " + o.partition) +
                           " has " + std::to_string(o.nodes.cpus) + " CPUs (sinfo)";
  if (o.cpus_given)
    throw ParameterError("--cpus-per-task " + std::to_string(o.cpus_per_task) + ": " + node +
                         ", so such a task could never start; give at most " + std::to_string(o.nodes.cpus));
  notes.push_back("-c of the m = 1 tasks is " + std::to_string(o.nodes.cpus) + ", not the default " +
                  std::to_string(o.cpus_per_task) + ": " + node);
  return o.nodes.cpus;
}

// The hours of a time limit's class: the smallest power of two at or above it, at least 1.
int class_hours(double time_limit_s) {
  int hours = 1;
  while (hours * 3600.0 < time_limit_s) hours *= 2;
  return hours;
}

}  // namespace

SlurmSubmission slurm_submission(const studies::MatrixRequest& q, const SlurmOptions& o) {
  const studies::MatrixPlan plan = studies::plan_matrix(q, 1);
  const fs::path slurm_dir = fs::absolute(q.out_dir) / "slurm";
  SlurmSubmission out;
  const int cpus_m1 = m1_cpus(o, out.notes);
  const std::vector<studies::RunRequest> runs = studies::matrix_runs(q);  // the plan's order
  std::map<std::pair<int, int>, SlurmArray> by_class;  // (m, hours)
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    const studies::PlannedRun& p = plan.runs[k];
    if (p.outline.state == studies::FolderState::complete) {
      ++out.complete;
      continue;
    }
    const int m = p.outline.id.m;
    const int cpus = std::max(1, (cpus_m1 + m * m / 2) / (m * m));
    const double wall = p.particle_steps / (plan.rate * studies::amdahl_speedup(cpus));
    const double limit = std::min(o.max_time_s, o.time_factor * wall + kTimeAllowance);
    const int hours = class_hours(limit);
    SlurmArray& a = by_class[{m, hours}];
    a.name = "m" + std::to_string(m) + "_" + std::to_string(hours) + "h";
    a.cpus = cpus;
    a.time_limit_s = std::max(a.time_limit_s, limit);
    // MB as Slurm counts them (its M, 2^20 bytes), as sinfo lists a node's memory.
    const double needed_mb = p.memory_bytes / (1 << 20), asked_mb = 64.0 * std::ceil(2.0 * needed_mb / 64.0);
    if (o.nodes.memory_mb > 0.0 && needed_mb > o.nodes.memory_mb)
      throw ParameterError(p.outline.id.path() + " needs about " + std::to_string(std::lround(needed_mb)) +
                           " MB, more than the partition's largest node has (" + std::to_string(std::lround(o.nodes.memory_mb)) +
                           " MB, sinfo)");
    a.memory_mb = std::max(a.memory_mb, o.nodes.memory_mb > 0.0 ? std::min(asked_mb, o.nodes.memory_mb) : asked_mb);
    // The trailing comment names the run for `status` (bash's eval drops it).
    a.runs += run_command(runs[k], o.executable) + "  # " + p.outline.id.path() + "\n";
    ++a.tasks;
  }
  for (auto& [m_hours, a] : by_class) {
    a.script_file = (slurm_dir / (a.name + ".sbatch")).string();
    a.runs_file = (slurm_dir / (a.name + ".runs")).string();
    a.script = array_script(a, o, slurm_dir);
    out.arrays.push_back(a);
  }
  out.report_file = (slurm_dir / "report.sbatch").string();
  out.report_script = header("report", o, slurm_dir / "report.log", "#SBATCH --cpus-per-task=1\n#SBATCH --time=01:00:00\n") +
                      setup_block(o) + shell_quote(o.executable) + " report " + shell_quote(fs::absolute(q.out_dir).string()) +
                      (o.junit.empty() ? "" : " --junit " + shell_quote(fs::absolute(o.junit).string())) + "\n";
  return out;
}

}  // namespace spa::app
