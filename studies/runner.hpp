#pragma once
// One run of the matrix: a scenario at one magnification and seed, from pouring the bed to
// the outputs, resumable. The run folder (names and formats: analysis/run_record.hpp) is
// <out>/<scenario>/<spa mode>_m<m>_seed<seed>/:
//   state.ckpt       particles, gas, coupling and the time series so far (while running)
//   timeseries.csv   t (s), u0 (m/s), dP (Pa), H_L (m), bed_height (m), one row per
//                    output interval (written when the run completes)
//   holds.csv        a stepped defluidization's holds (defluidization.protocol = stepped):
//                    u0, when each ran, its steady part's mean dP, scatter and drift
//   meta.json        every input value, the input hash, revision, host, threads, times
//   voidage_NNNN.vtk voidage snapshots (VTK STRUCTURED_POINTS, scalar "voidage", TIME) on
//                    the analysis grid, for `spa-validate bubbles`
//   particles_NNNN.vtk particle snapshots (VTK PolyData: position, velocity, diameter,
//                    half-set, m) every analysis.particle_interval, for pictures
// Settled beds are cached in <out>/beds/, keyed by a hash of the inputs that shape them.
// A run whose meta.json carries the same input hash is complete and is skipped; a run with
// a state.ckpt of the same hash continues from it, and its outputs equal an uninterrupted
// run's bit for bit (same thread count). All files are written atomically. While a process
// works in a run folder it holds run.lock there (flock): another process asking for the same
// run gets RunStatus::locked, and a cached bed is poured by one writer at a time.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "analysis/run_record.hpp"
#include "solver/coupling/cfd_dem.hpp"
#include "solver/spa/scaling.hpp"
#include "studies/progress.hpp"

namespace spa::studies {

// `git describe --always --dirty` of the source tree at build time.
const char* git_revision();
// The build identity (cmake/revision.cmake): the commit, plus a hash of any difference in
// the sources that shape results. Part of every run's input hash and bed cache key.
const char* build_identity();

struct RunRequest {
  std::string scenario_file;
  std::string preset_file;        // "" = none (the paper's values)
  std::vector<std::string> sets;  // "section.key=value" overrides, in order
  SpaScaling spa;
  std::uint64_t seed = 1;
  // The largest m that shares this run's grids (its study's magnifications): a physical
  // cell must hold that m's footprint (studies/scenario.hpp).
  int largest_m = kPaperMagnifications.back();
  std::string out_dir = "results";
  double output_interval = 0.01;  // simulated time between time-series rows, s
  double checkpoint_wall = 60.0;  // wall time between checkpoints, s
  std::string build = build_identity();  // tests set another to play a later build
  std::int64_t stop_after_gas_steps = -1;  // >= 0: checkpoint and stop there (tests)
  // >= 0: after that many checkpoints, leave half of the next one in its temporary file and
  // die by SIGKILL, as a kill in the middle of writing it would (tests of the resume).
  int kill_after_checkpoints = -1;
};

// failed: the solver could not go on (SimulationError); `error` says why, and the run
// folder holds failed.json instead of meta.json.
enum class RunStatus { completed, skipped, interrupted, locked, failed };

struct RunReport {
  RunStatus status;
  std::string dir;
  bool resumed = false;
  // What the run found and cleaned in its folder (a half-written temporary, a checkpoint of
  // other inputs, an unreadable checkpoint), one line each, for the user.
  std::vector<std::string> notices{};
  std::string holder{};              // locked: who holds the run folder ("pid N on HOST")
  std::string error{};               // failed: the solver's diagnosis
};

// Set (from a signal handler) to stop every running run at its next step with a checkpoint.
extern std::atomic<bool> g_stop_requested;

// Progress: during the pour, then after each gas step.
using RunProgress = std::function<void(const RunState&)>;

RunReport run_scenario(const RunRequest& request, const RunProgress& progress = {});

// The coupled system a new run of the request starts from: its settled bed (poured into,
// or taken from, <out_dir>/beds as run_scenario does) with its gas and coupling, at t = 0,
// under the scenario's inlet table (a stepped defluidization's controller is the run's,
// not here). For the benchmark, which times the nightly's own beds. ParameterError as
// run_scenario.
std::unique_ptr<CfdDem> starting_system(const RunRequest& request, const RunProgress& progress = {});

// The matrix: every scenario file in scenario_dir (or those named in `scenarios`) x m in
// `magnifications` x `seeds` (and its control arms, at `control_seeds`), run by `jobs` workers side by side (the OpenMP threads split among
// them). `drag` and `cohesion` ("" = as in the files) replace the model of every scenario
// (cohesion: of the scenarios that have one). A failed SPA run stops the matrix (every
// other run checkpoints) and throws its SimulationError; a failed control run is reported
// through `done` like any other and the matrix goes on: a coarse bed that cannot even be
// integrated is a result about that control, not an error of the study.
struct MatrixRequest {
  std::string scenario_dir;
  std::string preset_file;
  std::vector<std::string> sets;
  std::string out_dir = "results";
  std::vector<int> seeds{1};
  std::vector<int> control_seeds;  // empty: the control arms run at `seeds`
  int jobs = 1;
  int threads_per_run = 0;  // 0: OpenMP's threads over the jobs
  std::string drag, cohesion;
  double output_interval = 0.01;
  bool strict = false;  // the report: INCONCLUSIVE fails (recorded in study.json)
  // Control arms (solver/spa/scaling.hpp's modes other than spa), each run beside SPA at
  // every m > 1 of the ladder, with the same seed numbers (a control's pour is its own).
  std::vector<SpaMode> controls;
  std::vector<std::string> scenarios;  // empty: every scenario of scenario_dir
  std::vector<int> magnifications{kPaperMagnifications.begin(), kPaperMagnifications.end()};
};

// The runs of the matrix in the order they start: every scenario and seed at m = 1, then at
// each larger m the SPA run followed by its control arms. ParameterError for a scenario
// that scenario_dir does not hold.
std::vector<RunRequest> matrix_runs(const MatrixRequest& request);

// Called as each run ends, from the worker (slot 0..jobs-1) that ran it; serialized.
using RunDone = std::function<void(int slot, const RunRequest&, const RunReport&)>;
// Called by each worker as its run goes; not serialized (calls come from several workers).
using MatrixProgress = std::function<void(int slot, const RunRequest&, const RunState&)>;

std::vector<RunReport> run_matrix(const MatrixRequest& request, const RunDone& done = {},
                                  const MatrixProgress& progress = {});


// A run as the matrix would find it, before anything runs (`plan`, `status`): its folder,
// its size, and how far its folder is. stale: the folder holds a record or a checkpoint of
// other inputs or another build, which the run would replace.
enum class FolderState { complete, partial, failed, stale, not_started };
struct RunOutline {
  analysis::RunId id;
  std::string dir, input_hash;
  long particles = 0;            // representative particles
  double t_end = 0.0, dt = 0.0;  // simulated time and DEM step, s
  std::int64_t dem_steps = 0;    // of the fluidization (the pour comes on top)
  FolderState state = FolderState::not_started;
  double t_done = 0.0;           // partial: simulated time its checkpoint reached, s
  std::string error;             // failed: the solver's diagnosis (failed.json)
  // Who runs it now: the holder its run.lock names ("pid N on HOST") while that process is
  // alive on this host; on another host the lock file is named unchecked ("... (another
  // host: not checked)"); "" when no process holds it.
  std::string running;
};
RunOutline outline_run(const RunRequest& request);
const char* folder_state_name(FolderState state);  // "complete", "partial", ...

// "group_d_dry m=3 seed 1" (with "naive" or the rotation when they are not the default).
std::string run_label(const RunRequest& request);

// Stems of the .ini files of a folder, sorted.
std::vector<std::string> scenario_names(const std::string& scenario_dir);

}  // namespace spa::studies
