#include "runner.hpp"

#include <omp.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <unistd.h>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <filesystem>
#include <sstream>

#include "analysis/mixing.hpp"
#include "analysis/run_record.hpp"
#include "analysis/vtk.hpp"
#include "analysis/vtk_particles.hpp"
#include "scenario.hpp"
#include "solver/bed.hpp"
#include "solver/constants.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/io/binary_blocks.hpp"
#include "solver/io/file_lock.hpp"

#include "spa_revision.hpp"

namespace spa::studies {

std::atomic<bool> g_stop_requested{false};

namespace {

namespace fs = std::filesystem;
constexpr const char* kMagic = "spa-validate run checkpoint v1";

using Row = analysis::TimeseriesRow;

// FNV-1a: a stable hash of the run's inputs (std::hash is not stable across builds).
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string hex(std::uint64_t v) {
  std::ostringstream s;
  s << std::hex << v;
  return s.str();
}

// Thrown where a stop request ends a phase that has nothing to checkpoint (waiting for a
// bed another job pours, pouring one); run_scenario reports the run as interrupted.
struct Interrupted {};

// The length the bed's surface and bulk window are measured in (solver/bed.hpp): the
// ladder's largest d' of the run's original d, the same region for every m.
double window_of(const RunSetup& r) { return window_diameter(r.bed.d / r.spa.m); }

Row sample(const CfdDem& sim, double d_window) {
  const Particles& p = sim.dem().particles();
  const double h_l = analysis::lower_half_mean_height(p.y, p.tag);
  const PressureSample& last = sim.pressure_history().back();
  return {last.t, last.u0, last.dp, h_l, measure_bed(sim.dem(), d_window).height};
}

// A settled bed, ready for the run, and how it packed.
struct PouredBed {
  DemSystem bed;
  analysis::BedPacking packing;  // of the settled bed, before fluidization
};

// Area fraction, voidage as the coupling sees it, coordination and height of a settled bed,
// and how long its pour took.
analysis::BedPacking packing_of(DemSystem& settled, double d_window) {
  settled.prepare();  // the contacts of the settled state
  const BedStats st = measure_bed(settled, d_window);
  return {.area_fraction = st.packing_fraction, .voidage = pseudo_2d_voidage(st.packing_fraction),
          .coordination = st.coordination, .height = st.height, .pour_time = settled.time()};
}

// The bed of representative particles, poured dry at the largest stable step and tagged by
// half-set, then continued at the run's step with its cohesion: the same velocities and
// tangential springs, so the bed whose packing is recorded is the bed that runs (it was
// rebuilt from its positions alone before). The settled bed depends
// only on the inputs that shape it (bed, contact, magnification, rotation, seed) and on the
// build that poured it, so it is cached under a hash of exactly those: runs that differ in
// gas, inlet or run length share one pour. Returned with the packing it settled to.
PouredBed poured_bed(const RunSetup& r, const Settings& s, const std::string& build, const fs::path& cache_dir,
                     const RunProgress& progress) {
  std::ostringstream shape;
  for (const KeyDecl& d : scenario_schema())
    if (d.key.starts_with("bed.") || d.key.starts_with("contact.")) shape << d.key << '=' << s.text(d.key) << '\n';
  shape << r.spa.describe() << " seed=" << r.bed.seed << " build=" << build << '\n';
  const fs::path cached = cache_dir / ("bed_" + hex(fnv1a(shape.str())) + ".ckpt");
  fs::create_directories(cache_dir);
  // One writer per cached bed: scenarios that share a bed (Group A's two, Group D's two)
  // start side by side under --jobs 2; the second waits for the first's pour and loads it.
  const std::optional<io::FileLock> lock =
      io::FileLock::wait(cached.string() + ".lock", [] { return g_stop_requested.load(); });
  if (!lock) throw Interrupted{};
  DemSystem settled = [&] {
    if (fs::exists(cached)) return DemSystem::load_checkpoint(cached.string());
    DemConfig pour = r.dem;
    pour.cohesion = CohesionConfig{};
    pour.dt = kMaxDtOverTc * HookeContact(pour.material).contact_time(0.5 * sphere_mass(r.bed.rho_p, r.bed.d));
    // A stop request ends the pour before its next step; the pour is not cached, so the
    // same command pours again.
    DemSystem bed = [&] {
      try {
        return pour_bed(pour, r.bed, [&](double t, double) { if (progress) progress({.pouring = true, .t = t}); },
                        [] { return g_stop_requested.load(); });
      } catch (const PourStopped&) {
        throw Interrupted{};
      }
    }();
    tag_half_sets(bed);
    bed.save_checkpoint(cached.string());
    return bed;
  }();
  analysis::BedPacking packing = packing_of(settled, window_of(r));
  return {settled.continued_with(r.dem), std::move(packing)};
}

}  // namespace

namespace {

// When the voidage and particle snapshots are due, and the analysis grid they use.
struct SnapshotSchedule {
  double start = 0.0, span = 0.0, particle_interval = 0.0;  // s
  std::int64_t count = 0;
  int nx = 1, ny = 1;  // analysis grid cells

  // snapshot_count instants evenly over [snapshot_start, snapshot_start + snapshot_span].
  double time(std::int64_t k) const {
    return count > 1 ? start + span * static_cast<double>(k) / static_cast<double>(count - 1) : start;
  }
};

// What a request resolves to before anything runs: the settings, the solver set-up, the
// input text and its hash, and the run folder.
struct RunPlan {
  Settings settings{scenario_schema()};
  RunSetup setup;
  std::string inputs;
  std::uint64_t hash = 0;
  analysis::RunId id;
  fs::path dir;
  SnapshotSchedule snapshots;
};

RunPlan plan_run(const RunRequest& q) {
  RunPlan p;
  Settings& s = p.settings;
  s.load_file(q.scenario_file);
  if (!q.preset_file.empty())
    s.load_preset(q.preset_file, s.text("scenario.name"), scenario_names(fs::path(q.scenario_file).parent_path().string()));
  for (const std::string& a : q.sets) s.set(a);
  s.validate();
  p.setup = make_run_setup(s, q.spa, q.seed, q.largest_m);
  check_coupling_bandwidth(s, p.setup, q.largest_m);
  p.inputs = s.write() + "\n# " + q.spa.describe() + " seed=" + std::to_string(q.seed) +
             " output_interval=" + std::to_string(q.output_interval) + "\n# build " + q.build + "\n";
  p.hash = fnv1a(p.inputs);
  p.id = {.scenario = s.text("scenario.name"), .m = q.spa.m, .mode = q.spa.mode, .rotation = q.spa.rotation, .seed = q.seed};
  p.dir = fs::path(q.out_dir) / p.id.path();
  SnapshotSchedule& sn = p.snapshots;
  sn.start = s.real("analysis.snapshot_start");
  sn.span = s.real("analysis.snapshot_span");
  sn.count = s.integer("analysis.snapshot_count");
  sn.particle_interval = s.real("analysis.particle_interval");
  sn.nx = p.setup.analysis_nx;
  sn.ny = p.setup.analysis_ny;
  return p;
}

// A run in progress: the coupled system, the rows so far and the next outputs due; this is
// what a checkpoint holds besides the solver's state.
struct RunProgressState {
  std::unique_ptr<CfdDem> sim;
  std::vector<Row> rows;
  double next_output = 0.0;
  std::int64_t next_snapshot = 0, next_particles = 0;
  bool resumed = false;
  int checkpoints = 0;  // written by this process
  analysis::BedPacking packing;  // of the settled bed the run started from
  std::optional<SteppedDefluidization> stepped;  // the inlet's controller, for a stepped defluidization
  // Wall time of the segments before this one (a run resumed after a Slurm time limit runs
  // in several), and when this one started: meta.json records their sum.
  double wall_before = 0.0;  // s
  std::chrono::steady_clock::time_point segment_start = std::chrono::steady_clock::now();

  double wall_s() const {
    return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - segment_start).count();
  }
};

void write_checkpoint(const RunPlan& p, const RunRequest& q, RunProgressState& st) {
  io::BlockWriter w(kMagic);
  st.sim->write_blocks(w);
  w.add_scalar("runner.input_hash", p.hash);
  w.add("runner.rows", st.rows);
  w.add_scalar("runner.next_output", st.next_output);
  w.add_scalar("runner.next_snapshot", st.next_snapshot);
  w.add_scalar("runner.next_particles", st.next_particles);
  w.add("runner.packing", std::vector<double>{st.packing.area_fraction, st.packing.voidage, st.packing.coordination,
                                              st.packing.height});
  w.add_scalar("runner.wall_s", st.wall_s());
  if (st.stepped) st.stepped->write_blocks(w);
  if (st.checkpoints == q.kill_after_checkpoints) {
    const std::string bytes = w.bytes();
    std::ofstream(io::temporary_path((p.dir / "state.ckpt").string()), std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
    std::raise(SIGKILL);
  }
  w.write_atomically((p.dir / "state.ckpt").string());
  ++st.checkpoints;
}

// Temporary files (NAME.tmp.HOST.PID) a killed process left in the run folder: never read, so
// removed, and named so the user knows a write was interrupted.
std::vector<std::string> remove_leftovers(const fs::path& dir) {
  std::vector<std::string> removed;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) {
      removed.push_back(e.path().string() + ": removed, the temporary file of an interrupted write");
      fs::remove(e.path());
    }
  std::sort(removed.begin(), removed.end());
  return removed;
}

// The bed's weight less buoyancy per area, Pa: the dP a fluidized bed reads
// (GasPhase::pressure_drop), for the analysis to tell a bed that never fluidized.
double weight_per_area(const RunPlan& p, const CfdDem& sim) {
  double mass = 0.0;
  for (double m_i : sim.dem().particles().mass) mass += m_i;
  const GasConfig& gas = sim.gas().config();
  return mass * kGravity * (1.0 - gas.rho_f / p.setup.bed.rho_p) / (gas.width * gas.depth);
}

// The stepped defluidization's controller, when the run has one, and the inlet it sets.
void start_protocol(const RunPlan& p, RunProgressState& st) {
  if (!p.setup.stepped) return;
  st.stepped.emplace(*p.setup.stepped, p.setup.gas.inlet, weight_per_area(p, *st.sim), st.sim->fluid_dt());
  st.sim->replace_inlet(st.stepped->inlet());
}

// A new run's coupled system at t = 0, on its settled bed (poured, or from the cache), and
// that bed's packing.
std::pair<std::unique_ptr<CfdDem>, analysis::BedPacking> fresh_system(const RunPlan& p, const RunRequest& q,
                                                                      const RunProgress& progress) {
  PouredBed poured = poured_bed(p.setup, p.settings, q.build, fs::path(q.out_dir) / "beds", progress);
  return {std::make_unique<CfdDem>(std::move(poured.bed), p.setup.gas, p.setup.coupling), std::move(poured.packing)};
}

// From the run folder's checkpoint when it has this input hash, else from a poured bed. A
// checkpoint of other inputs (the folder's earlier run) is replaced, and an unreadable one
// removed; either is said in `notices`, never passed over in silence.
RunProgressState resume_or_start(const RunPlan& p, const RunRequest& q, const RunProgress& progress,
                                 std::vector<std::string>& notices) {
  RunProgressState st;
  const fs::path ckpt = p.dir / "state.ckpt";
  if (fs::exists(ckpt)) {
    try {
      const io::BlockReader r(ckpt.string(), kMagic);
      const auto hash = r.get_scalar<std::uint64_t>("runner.input_hash");
      if (hash == p.hash) {
        st.sim = CfdDem::from_blocks(r, p.setup.gas, p.setup.coupling);
        st.rows = r.get<Row>("runner.rows");
        st.next_output = r.get_scalar<double>("runner.next_output");
        st.next_snapshot = r.get_scalar<std::int64_t>("runner.next_snapshot");
        st.next_particles = r.get_scalar<std::int64_t>("runner.next_particles");
        const std::vector<double> packing = r.get<double>("runner.packing");
        if (packing.size() != 4) throw std::runtime_error("runner.packing holds " + std::to_string(packing.size()) + " values, not 4");
        st.packing = {packing[0], packing[1], packing[2], packing[3]};
        // Checkpoints written before the wall time was kept in them count from here.
        if (r.has("runner.wall_s")) st.wall_before = r.get_scalar<double>("runner.wall_s");
        start_protocol(p, st);
        if (st.stepped) {
          st.stepped->read_blocks(r);
          st.sim->replace_inlet(st.stepped->inlet());
        }
        st.resumed = true;
        return st;
      }
      notices.push_back(ckpt.string() + ": a checkpoint of other inputs (input hash " + hex(hash) + ", this run's " +
                        hex(p.hash) + "), replaced by this run");
    } catch (const std::exception& e) {
      fs::remove(ckpt);
      notices.push_back(ckpt.string() + ": unreadable (" + e.what() + "), removed; the run starts afresh");
    }
  }
  auto [sim, packing] = fresh_system(p, q, progress);
  st.sim = std::move(sim);
  st.packing = packing;
  start_protocol(p, st);
  return st;
}

analysis::ScalarField voidage_snapshot(const RunPlan& p, const CfdDem& sim) {
  const SnapshotSchedule& sn = p.snapshots;
  const DemConfig& dem = p.setup.dem;
  analysis::ScalarField f;
  f.nx = sn.nx;
  f.ny = sn.ny;
  f.dx = dem.width / sn.nx;
  f.dy = dem.height / sn.ny;
  f.x0 = 0.5 * f.dx;
  f.y0 = 0.5 * f.dy;
  f.name = "voidage";
  f.time = sim.time();
  f.values = voidage_on_grid(sim.dem().particles(), dem.width, dem.height, sn.nx, sn.ny, p.setup.bed.d);
  return f;
}

// The outputs due after a gas step: a time-series row, a particle snapshot, a voidage snapshot.
void record_due_outputs(const RunPlan& p, const RunRequest& q, RunProgressState& st) {
  const CfdDem& sim = *st.sim;
  if (sim.time() >= st.next_output - 1e-12) {
    st.rows.push_back(sample(sim, window_of(p.setup)));
    st.next_output += q.output_interval;
  }
  const SnapshotSchedule& sn = p.snapshots;
  if (sim.time() >= static_cast<double>(st.next_particles) * sn.particle_interval - 1e-12) {
    analysis::write_particles_vtk((p.dir / analysis::snapshot_file_name("particles", st.next_particles)).string(),
                                  sim.dem().particles(), q.spa.m, sim.time());
    ++st.next_particles;
  }
  if (st.next_snapshot < sn.count && sim.time() >= sn.time(st.next_snapshot) - 1e-12) {
    analysis::write_vtk_scalar((p.dir / analysis::snapshot_file_name("voidage", st.next_snapshot)).string(),
                               voidage_snapshot(p, sim), true);
    ++st.next_snapshot;
  }
}

// timeseries.csv and meta.json of a finished run; the checkpoint is no longer needed.
void record_finished(const RunPlan& p, const RunRequest& q, const RunProgressState& st, const std::string& started,
                     double wall_s) {
  io::write_file_atomically((p.dir / "timeseries.csv").string(), analysis::timeseries_csv(st.rows));
  if (st.stepped) io::write_file_atomically((p.dir / "holds.csv").string(), analysis::holds_csv(st.stepped->holds()));
  const analysis::RunMeta meta{.id = p.id,
                               .spa = q.spa.describe(),
                               .build = q.build,
                               .input_hash = hex(p.hash),
                               .inputs = p.inputs,
                               .revision = git_revision(),
                               .host = analysis::host_name(),
                               .started = started,
                               .finished = analysis::now_iso(),
                               .threads = omp_get_max_threads(),
                               .resumed = st.resumed,
                               .wall_s = wall_s,
                               .dem_steps = st.sim->dem().steps(),
                               .particles = static_cast<long>(st.sim->dem().particles().size()),
                               .dP_weight = weight_per_area(p, *st.sim),
                               .packing = st.packing};
  io::write_file_atomically((p.dir / "meta.json").string(), analysis::meta_json(meta));
  fs::remove(p.dir / "state.ckpt");
}

// The run itself, once its folder is locked and it is not complete.
RunReport run_locked(const RunPlan& p, const RunRequest& q, const RunProgress& progress) {
  const std::string started = analysis::now_iso();
  std::vector<std::string> notices = remove_leftovers(p.dir);
  RunProgressState st = resume_or_start(p, q, progress, notices);
  auto last_checkpoint = std::chrono::steady_clock::now();
  const double t_end = p.setup.t_end;
  std::int64_t gas_steps = 0;
  // A small tolerance so that t_end is reached despite the round-off of summed steps.
  while (st.sim->time() < t_end - 1e-9 * t_end) {
    if (g_stop_requested || gas_steps == q.stop_after_gas_steps) {
      write_checkpoint(p, q, st);
      return {.status = RunStatus::interrupted, .dir = p.dir.string(), .resumed = st.resumed, .notices = notices};
    }
    st.sim->step();
    ++gas_steps;
    record_due_outputs(p, q, st);
    if (st.stepped) {
      st.stepped->after_step(*st.sim);
      if (st.stepped->done()) break;
    }
    if (progress) progress({.t = st.sim->time(), .t_end = t_end, .dem_steps = st.sim->dem().steps()});
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count() >= q.checkpoint_wall) {
      write_checkpoint(p, q, st);
      last_checkpoint = std::chrono::steady_clock::now();
    }
  }
  record_finished(p, q, st, started, st.wall_s());
  return {.status = RunStatus::completed, .dir = p.dir.string(), .resumed = st.resumed, .notices = notices};
}

}  // namespace

std::unique_ptr<CfdDem> starting_system(const RunRequest& q, const RunProgress& progress) {
  return fresh_system(plan_run(q), q, progress).first;
}

RunReport run_scenario(const RunRequest& q, const RunProgress& progress) {
  const RunPlan p = plan_run(q);
  fs::create_directories(p.dir);
  // One process per run folder: a second `spa-validate` on the same --out leaves it alone.
  const std::string lock_path = (p.dir / "run.lock").string();
  const std::optional<io::FileLock> lock = io::FileLock::try_lock(lock_path);
  if (!lock) return {.status = RunStatus::locked, .dir = p.dir.string(), .holder = io::FileLock::holder(lock_path)};
  if (analysis::meta_has_input_hash((p.dir / "meta.json").string(), hex(p.hash))) return {.status = RunStatus::skipped, .dir = p.dir.string()};
  const fs::path failed = p.dir / "failed.json";
  fs::remove(failed);  // a new attempt; it fails again, or it ends in meta.json
  try {
    return run_locked(p, q, progress);
  } catch (const Interrupted&) {
    return {.status = RunStatus::interrupted, .dir = p.dir.string()};
  } catch (const SimulationError& e) {
    io::write_file_atomically(failed.string(), analysis::failure_json({.build = q.build, .input_hash = hex(p.hash),
                                                                        .error = e.what(), .failed = analysis::now_iso()}));
    return {.status = RunStatus::failed, .dir = p.dir.string(), .error = e.what()};
  }
}

namespace {

// The folder's state for plan p: its meta.json, failed.json or state.ckpt of p's inputs.
// Who runs the folder now, by the holder its run.lock names ("pid N on HOST"): on this
// host, while /proc says that pid is a spa-validate process (a lock file outlives its
// process, and pids are reused); on another host unchecked. Reads only: taking the lock to
// test it could refuse a run that starts in that instant. A holder that is this process is
// not running the folder now: a process reads the folders before it starts its runs and
// after they have ended (the report of `all`), when the lock files of its own runs still
// name it (the nightly's page called its four failed control runs "running").
std::string running_holder(const fs::path& lock) {
  if (!fs::exists(lock)) return "";
  const std::string who = io::FileLock::holder(lock.string());
  long pid = 0;
  char host[256] = "";
  if (std::sscanf(who.c_str(), "pid %ld on %255s", &pid, host) != 2) return "";
  char here[256] = "";
  ::gethostname(here, sizeof here - 1);
  if (std::string(host) != here) return who + " (another host: not checked)";
  if (pid == static_cast<long>(::getpid())) return "";
  std::ifstream cmdline("/proc/" + std::to_string(pid) + "/cmdline");
  std::string argv0;
  std::getline(cmdline, argv0, '\0');
  return argv0.find("spa-validate") != std::string::npos ? who : "";
}

void read_folder_state(const RunPlan& p, RunOutline& o) {
  o.running = running_holder(p.dir / "run.lock");
  const fs::path meta = p.dir / "meta.json", failed = p.dir / "failed.json", ckpt = p.dir / "state.ckpt";
  if (analysis::meta_has_input_hash(meta.string(), o.input_hash)) {
    o.state = FolderState::complete;
  } else if (fs::exists(failed) && analysis::read_failure(failed.string()).input_hash == o.input_hash) {
    o.state = FolderState::failed;
    o.error = analysis::read_failure(failed.string()).error;
  } else if (fs::exists(ckpt)) {
    try {
      const io::BlockReader r(ckpt.string(), kMagic);
      const bool ours = r.get_scalar<std::uint64_t>("runner.input_hash") == p.hash;
      o.state = ours ? FolderState::partial : FolderState::stale;
      if (ours) o.t_done = r.get_scalar<double>("time");
    } catch (const std::exception&) {
      o.state = FolderState::stale;  // unreadable: the run removes it and starts afresh
    }
  } else if (fs::exists(meta) || fs::exists(failed)) {
    o.state = FolderState::stale;
  }
}

}  // namespace

RunOutline outline_run(const RunRequest& q) {
  const RunPlan p = plan_run(q);
  RunOutline o{.id = p.id,
               .dir = p.dir.string(),
               .input_hash = hex(p.hash),
               .particles = p.setup.bed.n,
               .t_end = p.setup.t_end,
               .dt = p.setup.dem.dt,
               .dem_steps = static_cast<std::int64_t>(std::ceil(p.setup.t_end / p.setup.dem.dt)),
               .state = FolderState::not_started,
               .t_done = 0.0,
               .error = {}};
  read_folder_state(p, o);
  return o;
}

const char* folder_state_name(FolderState state) {
  switch (state) {
    case FolderState::complete: return "complete";
    case FolderState::partial: return "partial";
    case FolderState::failed: return "failed";
    case FolderState::stale: return "stale";
    case FolderState::not_started: return "not started";
  }
  return "?";
}

std::vector<std::string> scenario_names(const std::string& scenario_dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(scenario_dir))
    if (e.path().extension() == ".ini") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

const char* git_revision() { return SPA_GIT_REVISION; }
const char* build_identity() { return SPA_BUILD_IDENTITY; }

std::string run_label(const RunRequest& q) {
  std::string label = fs::path(q.scenario_file).stem().string() + " m=" + std::to_string(q.spa.m);
  if (q.spa.mode == SpaMode::naive) label += " naive";
  if (q.spa.rotation == RotationFrom::representative) label += " rotation=representative";
  return label + " seed " + std::to_string(q.seed);
}

std::vector<RunRequest> matrix_runs(const MatrixRequest& m) {
  std::vector<RunRequest> runs;
  // m = 1 runs first: they cost m^2 times more than the others, and starting the longest
  // first keeps the workers busy to the end.
  const std::vector<std::string> known = scenario_names(m.scenario_dir);
  for (const std::string& name : m.scenarios)
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw ParameterError("no scenario '" + name + "' in " + m.scenario_dir + "; known: " + list);
    }
  const std::vector<std::string>& names = m.scenarios.empty() ? known : m.scenarios;
  const int largest_m = *std::max_element(m.magnifications.begin(), m.magnifications.end());
  for (int mag : m.magnifications)
    for (const std::string& name : names)
      for (int seed : m.seeds) {
        RunRequest q;
        q.scenario_file = (fs::path(m.scenario_dir) / (name + ".ini")).string();
        q.preset_file = m.preset_file;
        q.sets = m.sets;
        if (!m.drag.empty()) q.sets.push_back("coupling.drag=" + m.drag);
        if (!m.cohesion.empty()) {
          Settings probe(scenario_schema());
          probe.load_file(q.scenario_file);
          if (probe.text("cohesion.model") != "none") q.sets.push_back("cohesion.model=" + m.cohesion);
        }
        q.spa = SpaScaling{.m = mag};
        q.seed = static_cast<std::uint64_t>(seed);
        q.largest_m = largest_m;
        q.out_dir = m.out_dir;
        q.output_interval = m.output_interval;
        runs.push_back(q);
        if (mag == 1) continue;  // a control at m = 1 is the original bed itself
        const std::vector<int>& control_seeds = m.control_seeds.empty() ? m.seeds : m.control_seeds;
        if (std::find(control_seeds.begin(), control_seeds.end(), seed) == control_seeds.end()) continue;
        for (SpaMode control : m.controls) {
          q.spa.mode = control;
          runs.push_back(q);
        }
      }
  return runs;
}

std::vector<RunReport> run_matrix(const MatrixRequest& m, const RunDone& done, const MatrixProgress& progress) {
  const std::vector<RunRequest> runs = matrix_runs(m);
  std::vector<RunReport> reports(runs.size());
  std::atomic<std::size_t> next{0};
  std::mutex done_mutex;
  std::exception_ptr failure;
  bool stopped_for_failure = false;
  const int jobs = std::max(1, std::min<int>(m.jobs, static_cast<int>(runs.size())));
  const int threads_each = m.threads_per_run > 0 ? m.threads_per_run : std::max(1, omp_get_max_threads() / jobs);
  auto worker = [&](int slot) {
    omp_set_num_threads(threads_each);
    for (std::size_t k; (k = next++) < runs.size();) {
      try {
        reports[k] = run_scenario(runs[k], [&](const RunState& st) {
          if (progress) progress(slot, runs[k], st);
        });
        if (reports[k].status == RunStatus::failed && runs[k].spa.mode == SpaMode::spa)
          throw SimulationError(run_label(runs[k]) + ": " + reports[k].error + " (" + reports[k].dir + "/failed.json)");
      } catch (...) {
        std::lock_guard<std::mutex> lock(done_mutex);
        if (!failure) failure = std::current_exception();
        // Stop the others at their next step, with checkpoints; a stop that was not asked
        // for by a signal is lifted again once they have (below).
        stopped_for_failure = stopped_for_failure || !g_stop_requested.exchange(true);
        return;
      }
      std::lock_guard<std::mutex> lock(done_mutex);
      if (done) done(slot, runs[k], reports[k]);
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker, j);
  worker(0);
  for (std::thread& t : pool) t.join();
  if (stopped_for_failure) g_stop_requested = false;
  if (failure) std::rethrow_exception(failure);
  return reports;
}

}  // namespace spa::studies
