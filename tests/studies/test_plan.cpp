// The plan of a matrix (studies/plan.hpp): the runs of matrix_runs in its order, each with
// particles × DEM steps and a wall-time estimate, and its folder's state as the runner would
// find it: not started, partial with its checkpoint's time, complete, failed with the
// diagnosis, stale when the folder holds another input's record. Nothing runs in the plan.

#include <gtest/gtest.h>
#include <omp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <chrono>
#include <fstream>
#include <thread>

#include "analysis/run_record.hpp"
#include "solver/params.hpp"
#include "studies/plan.hpp"

namespace spa::studies {
namespace {

namespace fs = std::filesystem;

// group_d_dry at m = 6 shrunk to 75 representative particles and 20 ms, two seeds.
MatrixRequest tiny_matrix(const fs::path& out) {
  MatrixRequest m;
  m.scenario_dir = SPA_SOURCE_DIR "/studies/scenarios";
  m.scenarios = {"group_d_dry"};
  m.magnifications = {6};
  m.seeds = {1, 2};
  m.sets = {"bed.n_particles=2700", "run.t_end=0.02", "analysis.snapshot_start=0.005", "analysis.snapshot_span=0.01",
            "analysis.snapshot_count=3"};
  m.out_dir = out.string();
  m.output_interval = 0.002;
  return m;
}

TEST(Plan, TheMatrixWithItsCostAndHowFarEachFolderIs) {
  const fs::path base = fs::temp_directory_path() / ("spa_plan_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const MatrixRequest m = tiny_matrix(base);
  const std::vector<RunRequest> runs = matrix_runs(m);

  const MatrixPlan before = plan_matrix(m, 4);
  ASSERT_EQ(before.runs.size(), 2u);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunOutline& o = before.runs[k].outline;
    EXPECT_EQ(o.id.seed, runs[k].seed) << "matrix_runs' order";
    EXPECT_EQ(o.state, FolderState::not_started);
    EXPECT_EQ(o.particles, 75);
    EXPECT_NEAR(static_cast<double>(o.dem_steps), 0.02 / o.dt, 1.0);
    EXPECT_DOUBLE_EQ(before.runs[k].particle_steps, 75.0 * static_cast<double>(o.dem_steps));
    EXPECT_DOUBLE_EQ(before.runs[k].wall_estimate_s, before.runs[k].particle_steps / (kDefaultRate * amdahl_speedup(4)));
    EXPECT_EQ(before.runs[k].wall_s, 0.0) << "nothing measured before it ran";
  }
  EXPECT_EQ(before.rate_runs, 0) << "nothing measured yet: the default rate";
  EXPECT_NEAR(amdahl_speedup(16), 7.8, 0.05) << "issue 14: a 7% serial share gives 16 threads 7.8x";
  EXPECT_FALSE(fs::exists(base / "group_d_dry")) << "the plan runs nothing";

  // Seed 1 complete on one thread, seed 2 stopped after 5 gas steps.
  omp_set_num_threads(1);
  ASSERT_EQ(run_scenario(runs[0]).status, RunStatus::completed);
  RunRequest stopped = runs[1];
  stopped.stop_after_gas_steps = 5;
  ASSERT_EQ(run_scenario(stopped).status, RunStatus::interrupted);
  const MatrixPlan during = plan_matrix(m, 1);
  EXPECT_EQ(during.runs[0].outline.state, FolderState::complete);
  const RunOutline& partial = during.runs[1].outline;
  EXPECT_EQ(partial.state, FolderState::partial);
  EXPECT_GT(partial.t_done, 0.0);
  EXPECT_LT(partial.t_done, partial.t_end);
  const analysis::RunMeta meta = analysis::read_meta(during.runs[0].outline.dir + "/meta.json");
  EXPECT_EQ(during.rate_runs, 1);
  EXPECT_DOUBLE_EQ(during.rate, static_cast<double>(meta.particles) * static_cast<double>(meta.dem_steps) / meta.wall_s);
  EXPECT_NEAR(during.wall_left_s, during.runs[1].wall_estimate_s * (1.0 - partial.t_done / partial.t_end), 1e-12);
  EXPECT_DOUBLE_EQ(during.runs[0].wall_s, meta.wall_s) << "a complete run shows what it took";
  EXPECT_DOUBLE_EQ(plan_matrix(m, 1, 2).wall_left_jobs_s, during.wall_left_s)
      << "one run left: two jobs cannot share it, the wall time is that run's";
  const std::string table = plan_table(during);
  EXPECT_NE(table.find("group_d_dry/spa_m6_seed2"), std::string::npos) << table;
  EXPECT_NE(table.find("partial ("), std::string::npos) << table;
  EXPECT_NE(table.find("2 runs, 1 complete, 0 running"), std::string::npos) << table;
  EXPECT_NE(plan_json(during).find("\"state\": \"complete\""), std::string::npos);

  // A failure of these inputs is named with its diagnosis; one of other inputs is stale.
  fs::remove(partial.dir + "/state.ckpt");
  const std::string failed = partial.dir + "/failed.json";
  std::ofstream(failed) << analysis::failure_json({.build = "b", .input_hash = partial.input_hash, .error = "DEM blow-up", .failed = "now"});
  EXPECT_EQ(plan_matrix(m, 1).runs[1].outline.state, FolderState::failed);
  EXPECT_EQ(plan_matrix(m, 1).runs[1].outline.error, "DEM blow-up");
  std::ofstream(failed) << analysis::failure_json({.build = "b", .input_hash = "other", .error = "DEM blow-up", .failed = "now"});
  EXPECT_EQ(plan_matrix(m, 1).runs[1].outline.state, FolderState::stale);
  MatrixRequest changed = m;
  changed.sets.push_back("run.t_end=0.03");
  EXPECT_EQ(plan_matrix(changed, 1).runs[0].outline.state, FolderState::stale) << "complete for other inputs only";
  fs::remove_all(base);
}

// status and the report find the matrix of a folder in its study.json: what `all` was
// asked, with the preset's [study] lists for a record written before they were recorded.
TEST(Plan, AFoldersMatrixIsTheOneItsStudyRecordNames) {
  analysis::StudyRecord record;
  record.preset = "smoke";
  record.seeds = {1, 2};
  record.controls = {SpaMode::naive};
  record.scenarios = {"group_d_dry"};
  record.magnifications = {1, 3};
  std::vector<std::string> labels;
  for (const RunRequest& q : matrix_runs(matrix_of_study("somewhere", record))) {
    labels.push_back(run_label(q));
    EXPECT_EQ(q.out_dir, "somewhere");
  }
  EXPECT_EQ(labels, (std::vector<std::string>{"group_d_dry m=1 seed 1", "group_d_dry m=1 seed 2", "group_d_dry m=3 seed 1",
                                              "group_d_dry m=3 naive seed 1", "group_d_dry m=3 seed 2",
                                              "group_d_dry m=3 naive seed 2"}));
  analysis::StudyRecord older;  // written before scenarios and magnifications were recorded
  older.preset = "mesh-fine";
  const MatrixRequest mesh = matrix_of_study("x", older);
  EXPECT_EQ(mesh.magnifications, std::vector<int>{1}) << "mesh-fine's [study] magnifications";
  EXPECT_EQ(mesh.scenarios, (std::vector<std::string>{"group_d_dry", "group_a_bubbling"}));
  older.preset = "no_such_preset";
  EXPECT_THROW(matrix_of_study("x", older), ParameterError);
}

// A run in progress shows who holds it (issue 32): the holder its run.lock names while that
// pid is a spa-validate process on this host (here a sleeper named so), not a lock file its
// process left behind, and a holder on another host named unchecked.
TEST(Plan, ARunHeldByALiveProcessIsShownRunning) {
  const fs::path base = fs::temp_directory_path() / ("spa_plan_running_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const MatrixRequest m = tiny_matrix(base);
  const RunRequest run = matrix_runs(m).front();
  const fs::path dir = outline_run(run).dir;
  fs::create_directories(dir);
  EXPECT_EQ(outline_run(run).running, "") << "no lock file";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sleep", "spa-validate", "30", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ASSERT_GT(pid, 0);
  char host[256] = "";
  ::gethostname(host, sizeof host - 1);
  const std::string who = "pid " + std::to_string(pid) + " on " + host;
  std::ofstream(dir / "run.lock") << who << "\n";
  for (int k = 0; k < 100 && outline_run(run).running.empty(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(outline_run(run).running, who);
  EXPECT_NE(plan_table(plan_matrix(m, 1)).find("not started, running (" + who + ")"), std::string::npos) << plan_table(plan_matrix(m, 1));
  EXPECT_NE(plan_table(plan_matrix(m, 1)).find("1 running"), std::string::npos);
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  EXPECT_EQ(outline_run(run).running, "") << "a lock file its process left";
  std::ofstream(dir / "run.lock") << "pid 1 on node-elsewhere\n";
  EXPECT_EQ(outline_run(run).running, "pid 1 on node-elsewhere (another host: not checked)");
  fs::remove_all(base);
}

}  // namespace
}  // namespace spa::studies
