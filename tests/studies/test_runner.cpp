// The runner: a tiny version of a scenario runs to its outputs; an interrupted run resumes
// from its checkpoint to the same bytes; a finished run is skipped by its input hash.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <chrono>
#include <unistd.h>
#include <utility>

#include "analysis/run_record.hpp"
#include "solver/io/file_lock.hpp"
#include "solver/params.hpp"
#include "studies/runner.hpp"

namespace spa::studies {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// group_d_dry shrunk to 2,700 original particles (75 at m = 6) and 20 ms.
RunRequest tiny(const fs::path& out) {
  RunRequest q;
  q.scenario_file = SPA_SOURCE_DIR "/studies/scenarios/group_d_dry.ini";
  q.sets = {"bed.n_particles=2700", "run.t_end=0.02", "analysis.snapshot_start=0.005", "analysis.snapshot_span=0.01",
            "analysis.snapshot_count=3"};
  q.spa = SpaScaling{.m = 6};
  q.out_dir = out.string();
  q.output_interval = 0.002;
  return q;
}

TEST(Runner, RunsResumesBitwiseAndSkipsFinishedRuns) {
  const fs::path base = fs::temp_directory_path() / ("spa_runner_" + std::to_string(::getpid()));
  fs::remove_all(base);

  const RunReport straight = run_scenario(tiny(base / "straight"));
  ASSERT_EQ(straight.status, RunStatus::completed);
  const fs::path dir = straight.dir;
  const std::string series = read(dir / "timeseries.csv");
  EXPECT_EQ(series.substr(0, series.find('\n')), "t,u0,dP,H_L,bed_height");
  EXPECT_EQ(std::count(series.begin(), series.end(), '\n'), 12) << "header + a row every 2 ms from the first step to 20 ms";
  const std::string meta = read(dir / "meta.json");
  for (const char* key : {"\"input_hash\"", "\"inputs\"", "\"revision\"", "\"host\"", "\"threads\"", "\"wall_s\"", "\"dem_steps\""})
    EXPECT_NE(meta.find(key), std::string::npos) << key;
  EXPECT_FALSE(fs::exists(dir / "state.ckpt")) << "the checkpoint goes once the outputs are written";
  // The settled bed it started from (75 discs of 6 mm on a 0.5 m floor: one sparse layer,
  // so no bulk to take an area fraction of; the smoke matrix below checks a real packing).
  const analysis::RunMeta record = analysis::read_meta((dir / "meta.json").string());
  EXPECT_NEAR(record.packing.voidage, 1.0 - 2.0 / 3.0 * record.packing.area_fraction, 1e-12);
  EXPECT_NEAR(record.packing.height, 6e-3, 1e-3) << "one layer";
  EXPECT_GT(record.dP_weight, 0.0);
  const std::string particles = read(dir / "particles_0000.vtk");
  EXPECT_NE(particles.find("DATASET POLYDATA\n"), std::string::npos);
  EXPECT_NE(particles.find("POINTS 75 double"), std::string::npos) << "2,700 / 6² particles";
  for (const char* field : {"VECTORS velocity", "SCALARS diameter", "SCALARS half_set", "m 1 1 int\n6"})
    EXPECT_NE(particles.find(field), std::string::npos) << field;
  std::vector<std::string> snapshots;
  for (const char* snap : {"voidage_0000.vtk", "voidage_0001.vtk", "voidage_0002.vtk"}) snapshots.push_back(read(dir / snap));

  EXPECT_EQ(run_scenario(tiny(base / "straight")).status, RunStatus::skipped) << "same inputs: nothing to do";
  RunRequest changed = tiny(base / "straight");
  changed.sets.push_back("contact.mu=0.2");
  EXPECT_EQ(run_scenario(changed).status, RunStatus::completed) << "other inputs: run again (replacing the outputs)";

  // Another run length shapes no bed: the cached bed is reused, so the first rows agree.
  RunRequest longer = tiny(base / "straight");
  longer.sets.push_back("run.t_end=0.01");
  const std::size_t beds_before = static_cast<std::size_t>(std::distance(fs::directory_iterator(base / "straight" / "beds"), {}));
  ASSERT_EQ(run_scenario(longer).status, RunStatus::completed);
  EXPECT_EQ(static_cast<std::size_t>(std::distance(fs::directory_iterator(base / "straight" / "beds"), {})), beds_before);
  const std::string shorter = read(dir / "timeseries.csv");
  EXPECT_EQ(shorter.substr(0, shorter.find('\n', shorter.find('\n') + 1)), series.substr(0, series.find('\n', series.find('\n') + 1)));

  RunRequest interrupted = tiny(base / "resumed");
  interrupted.stop_after_gas_steps = 90;
  // The first segment takes at least 2 s of wall time (a pause in its progress callback):
  // meta.json, written at the end of the second, counts both segments.
  bool paused = false;
  const RunReport first = run_scenario(interrupted, [&](const RunState&) {
    if (!std::exchange(paused, true)) std::this_thread::sleep_for(std::chrono::seconds(2));
  });
  ASSERT_EQ(first.status, RunStatus::interrupted);
  EXPECT_TRUE(fs::exists(fs::path(first.dir) / "state.ckpt"));
  EXPECT_FALSE(fs::exists(fs::path(first.dir) / "timeseries.csv"));
  const RunReport second = run_scenario(tiny(base / "resumed"));
  ASSERT_EQ(second.status, RunStatus::completed);
  EXPECT_TRUE(second.resumed);
  EXPECT_EQ(read(fs::path(second.dir) / "timeseries.csv"), series) << "resumed output equals the uninterrupted one";
  const analysis::BedPacking resumed = analysis::read_meta((fs::path(second.dir) / "meta.json").string()).packing;
  EXPECT_EQ(resumed.area_fraction, record.packing.area_fraction) << "the packing travels in the checkpoint";
  EXPECT_EQ(resumed.coordination, record.packing.coordination);
  EXPECT_GE(analysis::read_meta((fs::path(second.dir) / "meta.json").string()).wall_s, 2.0) << "both segments' wall time";
  for (int k = 0; k < 3; ++k)
    EXPECT_TRUE(read(fs::path(second.dir) / ("voidage_000" + std::to_string(k) + ".vtk")) == snapshots[static_cast<std::size_t>(k)])
        << "snapshot " << k << " (written before and after the stop) equals the uninterrupted run's";
  fs::remove_all(base);
}

// A result belongs to the build that made it: the same inputs under another build identity
// (a changed contact law, gas solver, ...) run again, from a bed of their own, and say so.
TEST(Runner, ResultsOfAnotherBuildAreRunAgain) {
  const fs::path base = fs::temp_directory_path() / ("spa_runner_build_" + std::to_string(::getpid()));
  fs::remove_all(base);
  RunRequest today = tiny(base);
  today.sets.push_back("run.t_end=0.004");
  ASSERT_EQ(run_scenario(today).status, RunStatus::completed);
  EXPECT_EQ(run_scenario(today).status, RunStatus::skipped);
  auto beds = [&] {
    int n = 0;
    for (const auto& e : fs::directory_iterator(base / "beds")) n += e.path().extension() == ".ckpt";
    return n;
  };
  EXPECT_EQ(beds(), 1);

  RunRequest tomorrow = today;
  tomorrow.build = std::string(build_identity()) + "+changed";
  const RunReport r = run_scenario(tomorrow);
  EXPECT_EQ(r.status, RunStatus::completed) << "not last night's result for today's code";
  EXPECT_EQ(beds(), 2) << "nor last night's bed";
  EXPECT_EQ(analysis::read_meta(r.dir + "/meta.json").build, tomorrow.build);
  EXPECT_EQ(run_scenario(tomorrow).status, RunStatus::skipped);
  EXPECT_EQ(run_scenario(today).status, RunStatus::completed) << "and back";
  fs::remove_all(base);
}

}  // namespace
}  // namespace spa::studies

#include "analysis/csv.hpp"
#include "analysis/vtk.hpp"
#include "studies/scenario.hpp"
#include "studies/settings.hpp"

namespace spa::studies {
namespace {

const std::string kScenarioDir = SPA_SOURCE_DIR "/studies/scenarios";
const std::string kPresetDir = SPA_SOURCE_DIR "/studies/presets";

TEST(Presets, ScenarioKeysWinOverAllAndUnknownScenariosAreNamed) {
  Settings s(scenario_schema());
  s.load_file(kScenarioDir + "/group_d_dry.ini");
  s.load_preset(kPresetDir + "/smoke.ini", "group_d_dry", scenario_names(kScenarioDir));
  EXPECT_EQ(s.integer("bed.n_particles"), 2700);
  EXPECT_DOUBLE_EQ(s.real("bed.width"), 0.05);
  EXPECT_NE(s.origin("bed.width").find("smoke.ini:"), std::string::npos);

  const fs::path bad = fs::temp_directory_path() / ("spa_preset_" + std::to_string(::getpid()) + ".ini");
  std::ofstream(bad) << "[group_z.bed]\nwidth = 1\n";
  try {
    s.load_preset(bad.string(), "group_d_dry", scenario_names(kScenarioDir));
    ADD_FAILURE() << "expected ParameterError";
  } catch (const ParameterError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(bad.string() + ":2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("group_z.bed.width"), std::string::npos) << msg;
  }
  fs::remove(bad);
}

// The control arms run beside SPA at every m > 1, with the same seeds, right after SPA's
// run at that m; m = 1 is shared (a control at m = 1 is the original bed).
TEST(Matrix, ControlArmsRunBesideSpaAtEveryLargerM) {
  MatrixRequest m;
  m.scenario_dir = kScenarioDir;
  m.seeds = {1, 2};
  m.controls = {SpaMode::naive};
  const std::vector<RunRequest> runs = matrix_runs(m);
  const std::size_t scenarios = scenario_names(kScenarioDir).size();
  ASSERT_EQ(runs.size(), scenarios * 2 * (1 + 2 + 2));
  std::vector<std::string> labels;
  for (const RunRequest& q : runs) labels.push_back(run_label(q));
  const auto at = [&](const std::string& label) { return std::find(labels.begin(), labels.end(), label) - labels.begin(); };
  EXPECT_EQ(at("group_d_dry m=1 naive seed 1"), static_cast<long>(labels.size())) << "no control at m = 1";
  EXPECT_EQ(at("group_d_dry m=3 naive seed 2"), at("group_d_dry m=3 seed 2") + 1);
  EXPECT_EQ(at("group_d_dry m=6 naive seed 1"), at("group_d_dry m=6 seed 1") + 1);
  for (std::size_t k = 0; k < scenarios * 2; ++k) EXPECT_EQ(runs[k].spa.m, 1) << "the longest runs first";
  m.controls.clear();
  EXPECT_EQ(matrix_runs(m).size(), scenarios * 2 * 3);
}

// A study of one confounder narrows the matrix: named scenarios, some magnifications; every
// run knows the largest m that shares its mesh, and a name the folder lacks is refused.
TEST(Matrix, AStudyRunsItsScenariosAndMagnificationsOnly) {
  MatrixRequest m;
  m.scenario_dir = kScenarioDir;
  m.seeds = {1, 2, 3};
  m.scenarios = {"group_d_dry", "group_a_bubbling"};
  m.magnifications = {1};
  std::vector<std::string> labels;
  for (const RunRequest& q : matrix_runs(m)) {
    labels.push_back(run_label(q));
    EXPECT_EQ(q.largest_m, 1) << run_label(q);
  }
  EXPECT_EQ(labels, (std::vector<std::string>{"group_d_dry m=1 seed 1", "group_d_dry m=1 seed 2", "group_d_dry m=1 seed 3",
                                              "group_a_bubbling m=1 seed 1", "group_a_bubbling m=1 seed 2",
                                              "group_a_bubbling m=1 seed 3"}));
  m.magnifications = {3, 6};
  m.seeds = {1};
  EXPECT_EQ(matrix_runs(m).size(), 4u);
  EXPECT_EQ(matrix_runs(m).front().largest_m, 6);
  m.scenarios = {"group_d_dryy"};
  try {
    matrix_runs(m);
    FAIL() << "an unknown scenario was accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("no scenario 'group_d_dryy' in "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("known: group_a_bubbling, group_a_homogeneous, group_d_dry, group_d_wet"),
              std::string::npos)
        << e.what();
  }
}

// A control arm that the solver cannot integrate (the smoke's soft Group A spring under
// the naive m = 6 bed's mass: the overlap runs away in the pour) is a result about that
// control: recorded in failed.json, reported, and the matrix goes on. An SPA run that
// fails stops the matrix with the diagnosis.
TEST(Matrix, AFailedControlIsRecordedAndTheMatrixGoesOn) {
  const fs::path base = fs::temp_directory_path() / ("spa_failed_control_" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base / "scenarios");
  fs::copy_file(kScenarioDir + "/group_a_bubbling.ini", base / "scenarios/group_a_bubbling.ini");
  std::ofstream(base / "smoke_a.ini") << "[all.bed]\nn_particles = 1080\nwidth = 0.005\nheight = 0.015\n"
                                         "[all.contact]\nk_n = 0.05\n[all.run]\nt_end = 0.01\n"
                                         "[all.analysis]\nsnapshot_start = 0.005\nsnapshot_span = 0.005\nsnapshot_count = 2\n";
  MatrixRequest m;
  m.scenario_dir = (base / "scenarios").string();
  m.preset_file = (base / "smoke_a.ini").string();
  m.out_dir = (base / "out").string();
  m.controls = {SpaMode::naive};
  std::vector<std::string> done;
  const std::vector<RunReport> reports =
      run_matrix(m, [&](int, const RunRequest& q, const RunReport&) { done.push_back(run_label(q)); });
  ASSERT_EQ(reports.size(), 5u);
  EXPECT_EQ(done.size(), 5u) << "every run reported, the failed one too";
  const RunReport& failed = reports[4];
  EXPECT_EQ(failed.status, RunStatus::failed) << failed.dir;
  EXPECT_NE(failed.error.find("DEM blow-up"), std::string::npos) << failed.error;
  const analysis::RunFailure record = analysis::read_failure(failed.dir + "/failed.json");
  EXPECT_EQ(record.error, failed.error);
  EXPECT_FALSE(fs::exists(failed.dir + "/meta.json"));
  for (std::size_t k : {0, 1, 3}) EXPECT_EQ(reports[k].status, RunStatus::completed) << "SPA " << reports[k].dir;

  // The same bed as SPA's own m = 6: the matrix stops, naming the run and its diagnosis.
  m.controls.clear();
  m.sets = {"contact.k_n=0.002"};
  m.out_dir = (base / "out_spa").string();
  try {
    run_matrix(m);
    FAIL() << "expected SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("failed.json"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(g_stop_requested) << "the stop the failure asked of the other runs is lifted: the next matrix runs";
  fs::remove_all(base);
}

// The CI smoke matrix, end to end: 4 scenarios x m = 1, 3, 6, every output present and
// parseable, and a second pass skips everything.
TEST(Matrix, SmokePresetRunsEndToEnd) {
  const fs::path out = fs::temp_directory_path() / ("spa_smoke_" + std::to_string(::getpid()));
  fs::remove_all(out);
  MatrixRequest m;
  m.scenario_dir = kScenarioDir;
  m.preset_file = kPresetDir + "/smoke.ini";
  m.out_dir = out.string();
  m.jobs = 2;
  const std::vector<RunReport> reports = run_matrix(m);
  ASSERT_EQ(reports.size(), 12u);
  for (const RunReport& r : reports) {
    EXPECT_EQ(r.status, RunStatus::completed) << r.dir;
    const analysis::CsvColumns c = analysis::read_csv_columns(r.dir + "/timeseries.csv", {"t", "u0", "dP", "H_L", "bed_height"});
    EXPECT_GE(c.rows, 5u) << r.dir;
    for (double h : c.values.at("H_L")) EXPECT_GT(h, 0.0) << r.dir;
    const std::string meta = read(fs::path(r.dir) / "meta.json");
    EXPECT_EQ(meta.front(), '{');
    EXPECT_NE(meta.find("\"input_hash\""), std::string::npos);
    // A dense random disc packing resting on its contacts. The bulk window keeps 18 d from
    // walls, floor and surface at every m, which leaves the 50 d wide smoke bed 14 d across:
    // a bulk at m = 1, under 5 d' at m = 3 (too few discs for a packing fraction), none at 6.
    const analysis::RunMeta record = analysis::read_meta((fs::path(r.dir) / "meta.json").string());
    if (r.dir.find("_m1_") != std::string::npos) {
      EXPECT_GT(record.packing.area_fraction, 0.78) << r.dir;
      EXPECT_LT(record.packing.area_fraction, 0.907) << r.dir;
      EXPECT_GT(record.packing.coordination, 2.5) << r.dir;
    }
    for (int k = 0; k < 5; ++k) {
      const analysis::ScalarField f = analysis::read_vtk_scalar(r.dir + "/voidage_000" + std::to_string(k) + ".vtk");
      EXPECT_TRUE(f.time.has_value());
      for (double e : f.values) EXPECT_TRUE(e > 0.0 && e <= 1.0) << r.dir;
    }
  }
  for (const RunReport& r : run_matrix(m)) EXPECT_EQ(r.status, RunStatus::skipped) << r.dir;
  fs::remove_all(out);
}

// What a run finds in its folder is said, never passed over: a checkpoint of other inputs
// is replaced, an unreadable one removed, and the run goes on from a fresh bed.
TEST(Runner, ForeignAndDamagedCheckpointsAreReported) {
  const fs::path base = fs::temp_directory_path() / ("spa_runner_ckpt_" + std::to_string(::getpid()));
  fs::remove_all(base);
  RunRequest q = tiny(base);
  q.sets.push_back("run.t_end=0.004");
  RunRequest stopped = q;
  stopped.sets.push_back("contact.mu=0.2");  // other inputs, same folder
  stopped.stop_after_gas_steps = 5;
  const RunReport first = run_scenario(stopped);
  ASSERT_EQ(first.status, RunStatus::interrupted);
  const RunReport other = run_scenario(q);
  ASSERT_EQ(other.status, RunStatus::completed);
  EXPECT_FALSE(other.resumed);
  ASSERT_EQ(other.notices.size(), 1u);
  EXPECT_NE(other.notices[0].find("state.ckpt: a checkpoint of other inputs"), std::string::npos) << other.notices[0];

  stopped.sets.pop_back();  // the inputs of q again, stopped early
  stopped.sets.push_back("run.t_end=0.006");
  ASSERT_EQ(run_scenario(stopped).status, RunStatus::interrupted);
  std::ofstream(fs::path(first.dir) / "state.ckpt", std::ios::trunc) << "not a checkpoint";
  stopped.stop_after_gas_steps = -1;
  const RunReport damaged = run_scenario(stopped);
  ASSERT_EQ(damaged.status, RunStatus::completed);
  ASSERT_EQ(damaged.notices.size(), 1u);
  EXPECT_NE(damaged.notices[0].find("state.ckpt: unreadable ("), std::string::npos) << damaged.notices[0];
  EXPECT_NE(damaged.notices[0].find("removed; the run starts afresh"), std::string::npos);
  fs::remove_all(base);
}

// One process per run folder, one writer per cached bed: a held run.lock makes the run
// report who holds it; a held bed lock makes the run wait, and a stop request ends the
// wait as an interruption; released, the run goes on.
TEST(Runner, LockedRunFoldersAndBedsAreLeftAlone) {
  const fs::path base = fs::temp_directory_path() / ("spa_runner_lock_" + std::to_string(::getpid()));
  fs::remove_all(base);
  RunRequest q = tiny(base);
  q.sets.push_back("run.t_end=0.004");
  const fs::path dir = base / "group_d_dry/spa_m6_seed1";
  fs::create_directories(dir);
  {
    const std::optional<io::FileLock> held = io::FileLock::try_lock((dir / "run.lock").string());
    ASSERT_TRUE(held);
    const RunReport r = run_scenario(q);
    EXPECT_EQ(r.status, RunStatus::locked);
    EXPECT_NE(r.holder.find("pid " + std::to_string(::getpid()) + " on "), std::string::npos) << r.holder;
    EXPECT_FALSE(fs::exists(dir / "meta.json"));
  }
  ASSERT_EQ(run_scenario(q).status, RunStatus::completed);

  // The bed again, while "another job" pours it: wait, then stop.
  std::vector<fs::path> beds;
  for (const auto& e : fs::directory_iterator(base / "beds"))
    if (e.path().extension() == ".ckpt") beds.push_back(e.path());
  ASSERT_EQ(beds.size(), 1u);
  fs::remove(beds[0]);
  q.sets.push_back("run.t_end=0.006");  // another run of the same bed
  std::optional<io::FileLock> pouring = io::FileLock::try_lock(beds[0].string() + ".lock");
  ASSERT_TRUE(pouring);
  RunReport waited{};
  std::thread job([&] { waited = run_scenario(q); });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  g_stop_requested = true;
  job.join();
  g_stop_requested = false;
  EXPECT_EQ(waited.status, RunStatus::interrupted) << "a stop ends the wait";
  EXPECT_FALSE(fs::exists(beds[0])) << "nothing poured while the lock was held";
  pouring.reset();
  EXPECT_EQ(run_scenario(q).status, RunStatus::completed);
  EXPECT_TRUE(fs::exists(beds[0]));
  fs::remove_all(base);
}

}  // namespace
}  // namespace spa::studies
