// The Slurm submission (app/slurm.hpp) without a cluster: one array per m and time class
// with its -c, --time and --mem, capped at what the partition's nodes have; a task's line runs the run exactly as `all` would (the plan then finds it
// complete, by its input hash) and complete runs are not submitted again; the batch script
// passes Slurm's SIGTERM to the run, which checkpoints, and requeues its own task (a fake
// scontrol on the PATH records the call). The real cluster is the `slurm` test's.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "app/slurm.hpp"
#include "solver/params.hpp"
#include "spawn.hpp"

namespace spa::app {
namespace {

namespace fs = std::filesystem;
using spa::testing::spawn;
using spa::testing::wait_for;
using spa::testing::read;

// Group D dry of the smoke preset at m = 1, 3 and 6, two seeds.
studies::MatrixRequest smoke_matrix(const fs::path& out) {
  studies::MatrixRequest q;
  q.scenario_dir = SPA_SOURCE_DIR "/studies/scenarios";
  q.preset_file = SPA_SOURCE_DIR "/studies/presets/smoke.ini";
  q.scenarios = {"group_d_dry"};
  q.seeds = {1, 2};
  q.sets = {"run.t_end=0.03", "gas.mu_f=1.8e-5"};  // a --set with a value to quote-proof
  q.out_dir = out.string();
  return q;
}

// Runs line `k` (0-based) of a .runs file as the batch script does.
int run_line(const std::string& runs, int k, const fs::path& log) {
  std::istringstream lines(runs);
  std::string line;
  for (int i = 0; i <= k; ++i) std::getline(lines, line);
  return wait_for(spawn({"/bin/bash", "-c", "eval \"set -- $0\"; \"$@\"", line}, log.string()));
}

TEST(Slurm, OneArrayPerMagnificationEachTaskTheRunAllWouldStart) {
  const fs::path base = fs::temp_directory_path() / ("spa_slurm_" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base);
  const studies::MatrixRequest q = smoke_matrix(base);
  SlurmOptions o;
  o.cpus_per_task = 36;
  o.executable = SPA_CLI_PATH;
  const SlurmSubmission sub = slurm_submission(q, o);
  ASSERT_EQ(sub.arrays.size(), 3u);
  const int cpus[] = {36, 4, 1};  // 36 / m²
  for (std::size_t k = 0; k < 3; ++k) {
    const SlurmArray& a = sub.arrays[k];
    EXPECT_EQ(a.tasks, 2) << a.name;
    EXPECT_EQ(a.cpus, cpus[k]) << a.name;
    EXPECT_GE(a.time_limit_s, 600.0);
    EXPECT_NE(a.script.find("#SBATCH --array=0-1\n"), std::string::npos) << a.script;
    EXPECT_NE(a.script.find("#SBATCH --cpus-per-task=" + std::to_string(cpus[k]) + "\n"), std::string::npos);
    EXPECT_NE(a.script.find("#SBATCH --time=" + slurm_time(a.time_limit_s) + "\n"), std::string::npos);
    EXPECT_GE(a.memory_mb, 2.0 * 32.0) << "twice the estimate: 32 MB and 1 kB a particle";
    EXPECT_NE(a.script.find("#SBATCH --mem=" + std::to_string(static_cast<long>(a.memory_mb)) + "M\n"), std::string::npos);
    EXPECT_NE(a.script.find("#SBATCH --signal=B:TERM@300\n"), std::string::npos);
    EXPECT_EQ(a.script_file, (base / "slurm" / (a.name + ".sbatch")).string());
  }
  EXPECT_EQ(sub.arrays[0].name, "m1_1h");
  EXPECT_EQ(slurm_time(61.0), "00:02:00");
  EXPECT_EQ(slurm_time(3 * 3600.0), "03:00:00");
  o.cpus_per_task = 16;
  o.max_time_s = 600.0;
  const SlurmSubmission capped = slurm_submission(q, o);
  EXPECT_EQ(capped.arrays[1].cpus, 2) << "16 / 9, rounded";
  for (const SlurmArray& a : capped.arrays) EXPECT_EQ(a.time_limit_s, 600.0) << "--max-time caps --time";
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote("run.t_end=0.03"), "run.t_end=0.03");
  EXPECT_NE(sub.report_script.find(" report " + base.string()), std::string::npos) << sub.report_script;

  // The second task of m = 6, run from its line: complete by the plan's own input hash.
  ASSERT_EQ(run_line(sub.arrays[2].runs, 1, base / "task.log"), 0) << read(base / "task.log");
  const studies::MatrixPlan plan = studies::plan_matrix(q, 1);
  int complete = 0;
  for (const studies::PlannedRun& p : plan.runs) complete += p.outline.state == studies::FolderState::complete;
  EXPECT_EQ(complete, 1);
  EXPECT_EQ(plan.runs.back().outline.state, studies::FolderState::complete) << "group_d_dry m = 6 seed 2, the last run";
  const SlurmSubmission again = slurm_submission(q, o);
  EXPECT_EQ(again.complete, 1);
  EXPECT_EQ(again.arrays[2].tasks, 1) << "a complete run is not submitted again";
  fs::remove_all(base);
}

// The partition's largest node bounds what a task asks for: the default -c is capped at its
// CPUs and said so, an explicit -c it cannot meet is refused (a task asking for more than
// any node has stays PENDING for ever), --mem is at most its memory.
TEST(Slurm, TasksAskForNoMoreThanTheLargestNodeHas) {
  const fs::path base = fs::temp_directory_path() / ("spa_slurm_nodes_" + std::to_string(::getpid()));
  const studies::MatrixRequest q = smoke_matrix(base);
  EXPECT_EQ(parse_sinfo("2 23000\n8 4000\n").cpus, 8);
  EXPECT_EQ(parse_sinfo("2 23000\n8 4000\n").memory_mb, 23000.0);
  EXPECT_EQ(parse_sinfo("sinfo: error: no controller\n").cpus, 0) << "nothing known";
  SlurmOptions o;
  o.executable = SPA_CLI_PATH;
  o.nodes = parse_sinfo("2 100\n");
  const SlurmSubmission capped = slurm_submission(q, o);
  EXPECT_EQ(capped.arrays[0].cpus, 2) << "the default 16, capped";
  ASSERT_EQ(capped.notes.size(), 1u);
  EXPECT_NE(capped.notes[0].find("has 2 CPUs (sinfo)"), std::string::npos) << capped.notes[0];
  for (const SlurmArray& a : capped.arrays) EXPECT_LE(a.memory_mb, 100.0) << a.name;
  o.cpus_given = true;
  try {
    slurm_submission(q, o);
    ADD_FAILURE() << "an explicit --cpus-per-task 16 on 2-CPU nodes must be refused";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("--cpus-per-task 16: the largest node of the default partition has 2 CPUs"),
              std::string::npos)
        << e.what();
  }
  o.cpus_per_task = 2;
  EXPECT_NO_THROW(slurm_submission(q, o));
  o.nodes.memory_mb = 10.0;
  EXPECT_THROW(slurm_submission(q, o), ParameterError) << "a run needs about 33 MB";
  fs::remove_all(base);
}

// Tasks of one m whose limits differ by more than 2x go to separate arrays, each with its
// own --time: a 30-min task does not get the 24-h limit of the longest one.
TEST(Slurm, EachArrayIsOneTimeClass) {
  const fs::path base = fs::temp_directory_path() / ("spa_slurm_classes_" + std::to_string(::getpid()));
  studies::MatrixRequest q = smoke_matrix(base);
  q.scenarios = {"group_a_bubbling", "group_d_dry"};  // 1.55x the particle-steps
  q.magnifications = {1};
  SlurmOptions o;
  o.executable = SPA_CLI_PATH;
  const studies::MatrixPlan plan = studies::plan_matrix(q, 1);
  ASSERT_EQ(plan.runs[0].outline.id.scenario, "group_a_bubbling");
  const double wall_a = plan.runs[0].particle_steps / (plan.rate * studies::amdahl_speedup(16));
  o.time_factor = (1.5 * 3600.0 - 600.0) / wall_a;  // Group A's limit 1.5 h, Group D's 2.2 h
  const SlurmSubmission sub = slurm_submission(q, o);
  ASSERT_EQ(sub.arrays.size(), 2u);
  EXPECT_EQ(sub.arrays[0].name, "m1_2h");
  EXPECT_NEAR(sub.arrays[0].time_limit_s, 1.5 * 3600.0, 1.0);
  EXPECT_NE(sub.arrays[0].runs.find("# group_a_bubbling/"), std::string::npos);
  EXPECT_EQ(sub.arrays[0].runs.find("# group_d_dry/"), std::string::npos);
  EXPECT_EQ(sub.arrays[1].name, "m1_4h");
  EXPECT_GT(sub.arrays[1].time_limit_s, 2.0 * 3600.0);
  EXPECT_NE(sub.arrays[1].runs.find("# group_d_dry/"), std::string::npos);
  fs::remove_all(base);
}

// status reads what Slurm says of each task: the job ids submit recorded, the run named at
// the end of each task's line, one squeue line per array task.
TEST(Slurm, EachRunHasTheStateOfItsTask) {
  const fs::path base = fs::temp_directory_path() / ("spa_slurm_states_" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base / "slurm");
  std::ofstream(base / "slurm/jobs") << "m1 15\nm6 16\nreport 17\n";
  std::ofstream(base / "slurm/m1.runs") << "spa-validate run a  # group_d_dry/spa_m1_seed1\n"
                                           "spa-validate run b  # group_d_dry/spa_m1_seed2\n";
  std::ofstream(base / "slurm/m6.runs") << "spa-validate run c  # group_d_dry/naive_m6_seed1\n";
  const std::map<std::string, std::string> states =
      slurm_states(base.string(), "15_0 RUNNING None\n15_1 PENDING Resources\n17 PENDING Dependency\n");
  EXPECT_EQ(states.at("group_d_dry/spa_m1_seed1"), "15_0 RUNNING");
  EXPECT_EQ(states.at("group_d_dry/spa_m1_seed2"), "15_1 PENDING (Resources)") << "why it waits";
  EXPECT_EQ(states.at("group_d_dry/naive_m6_seed1"), "16_0 not in the queue");
  EXPECT_EQ(states.at("report"), "17 PENDING (Dependency)");
  fs::remove_all(base);
}

TEST(Slurm, TheBatchScriptStopsTheRunAtTheLimitAndRequeuesItsTask) {
  const fs::path base = fs::temp_directory_path() / ("spa_slurm_term_" + std::to_string(::getpid()));
  fs::remove_all(base);
  studies::MatrixRequest q = smoke_matrix(base);
  q.seeds = {1};
  q.sets = {"run.t_end=0.3"};  // long enough to be stopped in flight
  SlurmOptions o;
  o.cpus_per_task = 1;
  o.executable = SPA_CLI_PATH;
  const SlurmSubmission sub = slurm_submission(q, o);
  const SlurmArray& m1 = sub.arrays[0];
  fs::create_directories(base / "slurm");
  fs::create_directories(base / "bin");
  std::ofstream(m1.runs_file) << m1.runs;
  std::ofstream(m1.script_file) << m1.script;
  std::ofstream(base / "bin/scontrol") << "#!/bin/sh\necho \"$@\" >> " << (base / "scontrol.log").string() << "\n";
  fs::permissions(base / "bin/scontrol", fs::perms::owner_all);
  const pid_t task = spawn({"/bin/bash", "-c",
                            "export SLURM_ARRAY_JOB_ID=77 SLURM_ARRAY_TASK_ID=0 SLURM_CPUS_PER_TASK=1 PATH=" +
                                (base / "bin").string() + ":$PATH; exec bash " + m1.script_file},
                           (base / "task.log").string());
  // Past the pour (its bed is cached once settled; a pour stopped early is not kept).
  auto poured = [&] {
    if (!fs::exists(base / "beds")) return false;
    for (const auto& e : fs::directory_iterator(base / "beds"))
      if (e.path().extension() == ".ckpt") return true;
    return false;
  };
  for (int k = 0; k < 1200 && !poured(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(poured()) << read(base / "task.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::kill(task, SIGTERM);  // as Slurm's --signal=B:TERM, to the batch shell only
  EXPECT_EQ(wait_for(task), 130) << read(base / "task.log");
  EXPECT_EQ(read(base / "scontrol.log"), "requeue 77_0\n") << read(base / "task.log");
  EXPECT_NE(read(base / "task.log").find("interrupted; checkpoint written"), std::string::npos) << read(base / "task.log");
  EXPECT_EQ(studies::plan_matrix(q, 1).runs[0].outline.state, studies::FolderState::partial)
      << "the checkpoint the requeued task resumes from";
  fs::remove_all(base);
}

// A site's own lines (issue 32): sbatch options as #SBATCH lines of every script, setup
// lines after the last #SBATCH line (sbatch reads none after the first command) and before
// the run; the report job passes --junit; a line that is not an option is refused.
TEST(Slurm, TheSitesLinesGoWhereSbatchReadsThem) {
  const fs::path base = fs::temp_directory_path() / ("spa_slurm_site_" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base);
  SlurmOptions o;
  o.executable = SPA_CLI_PATH;
  o.sbatch_lines = {"--qos=long", "--mem=4G"};
  o.setup = {"module load gcc/12"};
  o.junit = (base / "junit.xml").string();
  const SlurmSubmission sub = slurm_submission(smoke_matrix(base), o);
  ASSERT_FALSE(sub.arrays.empty());
  for (const std::string* script : {&sub.arrays.front().script, &sub.report_script}) {
    const std::size_t qos = script->find("#SBATCH --qos=long\n#SBATCH --mem=4G\n"), setup = script->find("\nmodule load gcc/12\n");
    ASSERT_NE(qos, std::string::npos) << *script;
    ASSERT_NE(setup, std::string::npos) << *script;
    EXPECT_GT(setup, script->rfind("#SBATCH")) << "after every #SBATCH line\n" << *script;
    EXPECT_LT(setup, script->find(SPA_CLI_PATH)) << "before the run\n" << *script;
  }
  EXPECT_NE(sub.report_script.find(" --junit " + (base / "junit.xml").string()), std::string::npos) << sub.report_script;
  o.sbatch_lines = {"qos=long"};
  EXPECT_THROW(check_site_lines(o), ParameterError);
  o.sbatch_lines = {};
  o.setup = {"a\nb"};
  EXPECT_THROW(check_site_lines(o), ParameterError);
  fs::remove_all(base);
}

}  // namespace
}  // namespace spa::app
