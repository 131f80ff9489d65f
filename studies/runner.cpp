#include "runner.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/mixing.hpp"
#include "analysis/vtk.hpp"
#include "scenario.hpp"
#include "solver/bed.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/io/binary_blocks.hpp"
#include "solver/io/json.hpp"
#include "solver/io/vtk_particles.hpp"

#include "spa_revision.hpp"

namespace spa::studies {

std::atomic<bool> g_stop_requested{false};

namespace {

namespace fs = std::filesystem;
constexpr const char* kMagic = "spa-validate run checkpoint v1";

struct Row {
  double t, u0, dP, H_L, bed_height;
};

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

Row sample(const CfdDem& sim) {
  const Particles& p = sim.dem().particles();
  const double h_l = analysis::lower_half_mean_height(p.y, p.tag);
  const PressureSample& last = sim.pressure_history().back();
  return {last.t, last.u0, last.dp, h_l, measure_bed(sim.dem()).height};
}

// The bed of representative particles, poured dry at the largest stable step and tagged by
// half-set, then re-created at the run's step with its cohesion. The settled bed depends
// only on the inputs that shape it (bed, contact, magnification, rotation, seed), so it is
// cached under a hash of exactly those: runs that differ in gas, inlet or run length share
// one pour.
DemSystem poured_bed(const RunSetup& r, const Settings& s, const fs::path& cache_dir, const RunProgress& progress) {
  std::ostringstream shape;
  for (const KeyDecl& d : scenario_schema())
    if (d.key.starts_with("bed.") || d.key.starts_with("contact.")) shape << d.key << '=' << s.text(d.key) << '\n';
  shape << r.spa.describe() << " seed=" << r.bed.seed << '\n';
  const fs::path cached = cache_dir / ("bed_" + hex(fnv1a(shape.str())) + ".ckpt");
  DemSystem settled = [&] {
    if (fs::exists(cached)) return DemSystem::load_checkpoint(cached.string());
    DemConfig pour = r.dem;
    pour.cohesion = CohesionConfig{};
    pour.dt = kMaxDtOverTc * HookeContact(pour.material).contact_time(0.5 * sphere_mass(r.bed.rho_p, r.bed.d));
    DemSystem bed = pour_bed(pour, r.bed, [&](double t, double) {
      if (progress) progress({.pouring = true, .t = t});
    });
    tag_half_sets(bed);
    fs::create_directories(cache_dir);
    bed.save_checkpoint(cached.string());
    return bed;
  }();
  DemSystem bed(r.dem);
  const Particles& p = settled.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    bed.add_particle({.x = p.x[i], .y = p.y[i], .d = 2.0 * p.radius[i], .mass = p.mass[i], .tag = p.tag[i], .lever = p.lever[i]});
  return bed;
}

}  // namespace

RunReport run_scenario(const RunRequest& q, const RunProgress& progress) {
  Settings s(scenario_schema());
  s.load_file(q.scenario_file);
  if (!q.preset_file.empty())
    s.load_preset(q.preset_file, s.text("scenario.name"), scenario_names(fs::path(q.scenario_file).parent_path().string()));
  for (const std::string& a : q.sets) s.set(a);
  s.validate();
  const RunSetup setup = make_run_setup(s, q.spa, q.seed);
  const std::string inputs = s.write() + "\n# " + q.spa.describe() + " seed=" + std::to_string(q.seed) +
                             " output_interval=" + std::to_string(q.output_interval) + "\n";
  const std::uint64_t hash = fnv1a(inputs);

  const fs::path dir = fs::path(q.out_dir) / s.text("scenario.name") /
                       ((q.spa.mode == SpaMode::spa ? "spa_m" : "naive_m") + std::to_string(q.spa.m) + "_seed" +
                        std::to_string(q.seed));
  fs::create_directories(dir);
  const fs::path meta = dir / "meta.json", ckpt = dir / "state.ckpt", series = dir / "timeseries.csv";
  if (fs::exists(meta)) {
    std::ifstream in(meta);
    std::stringstream text;
    text << in.rdbuf();
    if (text.str().find("\"input_hash\": \"" + hex(hash) + "\"") != std::string::npos)
      return {RunStatus::skipped, dir.string()};
  }

  const auto wall0 = std::chrono::steady_clock::now();
  const std::string started = now_iso();
  std::unique_ptr<CfdDem> sim;
  std::vector<Row> rows;
  double next_output = 0.0;
  std::int64_t next_snapshot = 0, next_particles = 0;
  const double particle_interval = s.real("analysis.particle_interval");
  // Voidage snapshots for the bubble analysis: snapshot_count instants evenly over
  // [snapshot_start, snapshot_start + snapshot_span], on the analysis grid.
  const double snap_start = s.real("analysis.snapshot_start"), snap_span = s.real("analysis.snapshot_span");
  const std::int64_t snap_count = s.integer("analysis.snapshot_count");
  auto snapshot_time = [&](std::int64_t k) {
    return snap_count > 1 ? snap_start + snap_span * static_cast<double>(k) / static_cast<double>(snap_count - 1) : snap_start;
  };
  const double cell = s.real("analysis.cell_over_d") * setup.bed.d;
  const int ax = std::max(1, static_cast<int>(setup.dem.width / cell)), ay = std::max(1, static_cast<int>(setup.dem.height / cell));
  bool resumed = false;
  if (fs::exists(ckpt)) {
    const io::BlockReader r(ckpt.string(), kMagic);
    if (r.get_scalar<std::uint64_t>("runner.input_hash") == hash) {
      sim = CfdDem::from_blocks(r, setup.gas, setup.coupling);
      rows = r.get<Row>("runner.rows");
      next_output = r.get_scalar<double>("runner.next_output");
      next_snapshot = r.get_scalar<std::int64_t>("runner.next_snapshot");
      next_particles = r.get_scalar<std::int64_t>("runner.next_particles");
      resumed = true;
    }
  }
  if (!sim) sim = std::make_unique<CfdDem>(poured_bed(setup, s, fs::path(q.out_dir) / "beds", progress), setup.gas, setup.coupling);

  auto checkpoint = [&] {
    io::BlockWriter w(kMagic);
    sim->write_blocks(w);
    w.add_scalar("runner.input_hash", hash);
    w.add("runner.rows", rows);
    w.add_scalar("runner.next_output", next_output);
    w.add_scalar("runner.next_snapshot", next_snapshot);
    w.add_scalar("runner.next_particles", next_particles);
    w.write_atomically(ckpt.string());
  };
  auto last_checkpoint = std::chrono::steady_clock::now();
  std::int64_t gas_steps = 0;
  // A small tolerance so that t_end is reached despite the round-off of summed steps.
  while (sim->time() < setup.t_end - 1e-9 * setup.t_end) {
    if (g_stop_requested || gas_steps == q.stop_after_gas_steps) {
      checkpoint();
      return {RunStatus::interrupted, dir.string(), resumed};
    }
    sim->step();
    ++gas_steps;
    if (sim->time() >= next_output - 1e-12) {
      rows.push_back(sample(*sim));
      next_output += q.output_interval;
    }
    if (sim->time() >= static_cast<double>(next_particles) * particle_interval - 1e-12) {
      char name[32];
      std::snprintf(name, sizeof name, "particles_%04lld.vtk", static_cast<long long>(next_particles));
      io::write_particles_vtk((dir / name).string(), sim->dem().particles(), q.spa.m, sim->time());
      ++next_particles;
    }
    if (next_snapshot < snap_count && sim->time() >= snapshot_time(next_snapshot) - 1e-12) {
      analysis::ScalarField f;
      f.nx = ax;
      f.ny = ay;
      f.dx = setup.dem.width / ax;
      f.dy = setup.dem.height / ay;
      f.x0 = 0.5 * f.dx;
      f.y0 = 0.5 * f.dy;
      f.name = "voidage";
      f.time = sim->time();
      f.values = voidage_on_grid(sim->dem().particles(), setup.dem.width, setup.dem.height, ax, ay, setup.bed.d);
      char name[32];
      std::snprintf(name, sizeof name, "voidage_%04lld.vtk", static_cast<long long>(next_snapshot));
      analysis::write_vtk_scalar((dir / name).string(), f, true);
      ++next_snapshot;
    }
    if (progress) progress({.t = sim->time(), .t_end = setup.t_end, .dem_steps = sim->dem().steps()});
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count() >= q.checkpoint_wall) {
      checkpoint();
      last_checkpoint = std::chrono::steady_clock::now();
    }
  }

  std::ostringstream csv;
  csv.precision(10);
  csv << "t,u0,dP,H_L,bed_height\n";
  for (const Row& r : rows) csv << r.t << ',' << r.u0 << ',' << r.dP << ',' << r.H_L << ',' << r.bed_height << '\n';
  io::write_file_atomically(series.string(), csv.str());

  std::ostringstream js;
  js << "{\n  \"scenario\": \"" << io::json_escape(s.text("scenario.name")) << "\",\n  \"spa\": \"" << q.spa.describe()
     << "\",\n  \"seed\": " << q.seed << ",\n  \"input_hash\": \"" << hex(hash) << "\",\n  \"inputs\": \""
     << io::json_escape(inputs) << "\",\n  \"revision\": \"" << git_revision() << "\",\n  \"host\": \"" << io::json_escape(host_name())
     << "\",\n  \"threads\": " << omp_get_max_threads() << ",\n  \"resumed\": " << (resumed ? "true" : "false")
     << ",\n  \"started\": \"" << started << "\",\n  \"finished\": \"" << now_iso() << "\",\n  \"wall_s\": "
     << std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()
     << ",\n  \"dem_steps\": " << sim->dem().steps() << ",\n  \"particles\": " << sim->dem().particles().size()
     << "\n}\n";
  io::write_file_atomically(meta.string(), js.str());
  fs::remove(ckpt);
  return {RunStatus::completed, dir.string(), resumed};
}

std::vector<std::string> scenario_names(const std::string& scenario_dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(scenario_dir))
    if (e.path().extension() == ".ini") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

const char* git_revision() { return SPA_GIT_REVISION; }

std::string now_iso() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string host_name() {
  char host[256] = "unknown";
  ::gethostname(host, sizeof host - 1);
  return host;
}

std::string run_label(const RunRequest& q) {
  std::string label = fs::path(q.scenario_file).stem().string() + " m=" + std::to_string(q.spa.m);
  if (q.spa.mode == SpaMode::naive) label += " naive";
  if (q.spa.rotation == RotationFrom::representative) label += " rotation=representative";
  return label + " seed " + std::to_string(q.seed);
}

std::vector<RunReport> run_matrix(const MatrixRequest& m, const RunDone& done, const MatrixProgress& progress) {
  std::vector<RunRequest> runs;
  // m = 1 runs first: they cost m^2 times more than the others, and starting the longest
  // first keeps the workers busy to the end.
  for (int mag : {1, 3, 6})
    for (const std::string& name : scenario_names(m.scenario_dir))
      for (int seed = 1; seed <= m.n_seeds; ++seed) {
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
        q.out_dir = m.out_dir;
        q.output_interval = m.output_interval;
        runs.push_back(std::move(q));
      }

  std::vector<RunReport> reports(runs.size());
  std::atomic<std::size_t> next{0};
  std::mutex done_mutex;
  std::exception_ptr failure;
  const int jobs = std::max(1, std::min<int>(m.jobs, static_cast<int>(runs.size())));
  const int threads_each = std::max(1, omp_get_max_threads() / jobs);
  auto worker = [&](int slot) {
    omp_set_num_threads(threads_each);
    for (std::size_t k; (k = next++) < runs.size();) {
      try {
        reports[k] = run_scenario(runs[k], [&](const RunState& st) {
          if (progress) progress(slot, runs[k], st);
        });
      } catch (...) {
        std::lock_guard<std::mutex> lock(done_mutex);
        if (!failure) failure = std::current_exception();
        g_stop_requested = true;  // stop the others at their next step, with checkpoints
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
  if (failure) std::rethrow_exception(failure);
  return reports;
}

}  // namespace spa::studies
